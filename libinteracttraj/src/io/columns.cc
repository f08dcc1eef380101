#include "io/columns.h"

#include <algorithm>

#include "interacttraj/io/shard.h"

namespace itraj::io {

using schema::Dtype;

namespace {

hid_t file_type(Dtype d) {
  switch (d) {
    case Dtype::kI8:
      return H5T_STD_I8LE;
    case Dtype::kU8:
      return H5T_STD_U8LE;
    case Dtype::kI32:
      return H5T_STD_I32LE;
    case Dtype::kI64:
      return H5T_STD_I64LE;
    case Dtype::kF64:
      return H5T_IEEE_F64LE;
    case Dtype::kStr:
      break;
  }
  ITRAJ_ASSERT(false);
  return -1;
}

hid_t mem_type(Dtype d) {
  switch (d) {
    case Dtype::kI8:
      return H5T_NATIVE_INT8;
    case Dtype::kU8:
      return H5T_NATIVE_UINT8;
    case Dtype::kI32:
      return H5T_NATIVE_INT32;
    case Dtype::kI64:
      return H5T_NATIVE_INT64;
    case Dtype::kF64:
      return H5T_NATIVE_DOUBLE;
    case Dtype::kStr:
      break;
  }
  ITRAJ_ASSERT(false);
  return -1;
}

size_t elem_size(Dtype d) {
  switch (d) {
    case Dtype::kI8:
    case Dtype::kU8:
      return 1;
    case Dtype::kI32:
      return 4;
    case Dtype::kI64:
    case Dtype::kF64:
      return 8;
    case Dtype::kStr:
      return sizeof(hvl_t);  // the size of a heap reference in a chunk
  }
  return 1;
}

H5T_class_t type_class(Dtype d) {
  switch (d) {
    case Dtype::kI8:
    case Dtype::kU8:
    case Dtype::kI32:
    case Dtype::kI64:
      return H5T_INTEGER;
    case Dtype::kF64:
      return H5T_FLOAT;
    case Dtype::kStr:
      return H5T_STRING;
  }
  return H5T_NO_CLASS;
}

const char* dtype_name(Dtype d) {
  switch (d) {
    case Dtype::kI8:
      return "int8";
    case Dtype::kU8:
      return "uint8";
    case Dtype::kI32:
      return "int32";
    case Dtype::kI64:
      return "int64";
    case Dtype::kF64:
      return "float64";
    case Dtype::kStr:
      return "variable-length string";
  }
  return "?";
}

/// Selects rows [begin, begin + count) of a [rows, width] (or [rows]) dataset.
h5::Dataspace select_rows(hid_t ds, int width, int64_t begin, int64_t count, const std::string& where) {
  h5::Dataspace fs(h5::Hid(h5::check(H5Dget_space(ds), where, "H5Dget_space")));
  const hsize_t start[2] = {static_cast<hsize_t>(begin), 0};
  const hsize_t cnt[2] = {static_cast<hsize_t>(count), static_cast<hsize_t>(width)};
  h5::check(H5Sselect_hyperslab(h5::id(fs), H5S_SELECT_SET, start, nullptr, cnt, nullptr), where,
            "H5Sselect_hyperslab");
  return fs;
}

h5::Dataspace mem_space(int rank, int width, int64_t count, const std::string& where) {
  const hsize_t dims[2] = {static_cast<hsize_t>(count), static_cast<hsize_t>(width)};
  return h5::Dataspace(h5::Hid(h5::check(H5Screate_simple(rank, dims, nullptr), where, "H5Screate_simple")));
}

}  // namespace

// ---- ColumnWriter -------------------------------------------------------------------------------

ColumnWriter::ColumnWriter(hid_t group, const schema::ColumnSpec& spec, int compression_level, std::string where)
    : spec_(spec), where_(std::move(where)) {
  const int rank = spec_.width > 1 ? 2 : 1;
  const int64_t row_bytes = static_cast<int64_t>(elem_size(spec_.dtype)) * spec_.width;
  chunk_rows_ = std::max<int64_t>(1, schema::kChunkBytes / row_bytes);

  const hsize_t dims[2] = {0, static_cast<hsize_t>(spec_.width)};
  const hsize_t maxdims[2] = {H5S_UNLIMITED, static_cast<hsize_t>(spec_.width)};
  const hsize_t chunk[2] = {static_cast<hsize_t>(chunk_rows_), static_cast<hsize_t>(spec_.width)};
  h5::Dataspace space(h5::Hid(h5::check(H5Screate_simple(rank, dims, maxdims), where_, "H5Screate_simple")));
  h5::Plist dcpl(h5::Hid(h5::check(H5Pcreate(H5P_DATASET_CREATE), where_, "H5Pcreate")));
  h5::check(H5Pset_chunk(h5::id(dcpl), rank, chunk), where_, "H5Pset_chunk");
  if (compression_level > 0) {
    h5::check(H5Pset_shuffle(h5::id(dcpl)), where_, "H5Pset_shuffle");
    h5::check(H5Pset_deflate(h5::id(dcpl), static_cast<unsigned>(compression_level)), where_, "H5Pset_deflate");
  }
  // Last in the pipeline, so the checksum covers the bytes on disk (compressed or not): a chunk
  // damaged on disk fails its read instead of decoding to wrong values. HDF5 refuses the filter
  // on variable-length strings ("not suitable for filters"); those hold heap references only.
  if (spec_.dtype != Dtype::kStr) h5::check(H5Pset_fletcher32(h5::id(dcpl)), where_, "H5Pset_fletcher32");
  hid_t ftype = -1;
  if (spec_.dtype == Dtype::kStr) {
    str_type_ = h5::vlen_string_type();
    ftype = h5::id(str_type_);
  } else {
    ftype = file_type(spec_.dtype);
  }
  ds_ = h5::Dataset(
      h5::Hid(h5::check(H5Dcreate2(group, spec_.name, ftype, h5::id(space), H5P_DEFAULT, h5::id(dcpl), H5P_DEFAULT),
                        where_, "H5Dcreate2")));
  if (spec_.columns != nullptr) {
    h5::write_attr_string(h5::id(ds_), schema::kAttrColumns, spec_.columns, where_);
  }
}

void ColumnWriter::append(const std::vector<std::string>& values) {
  ITRAJ_ASSERT(spec_.dtype == Dtype::kStr);
  pending_str_.insert(pending_str_.end(), values.begin(), values.end());
  added(static_cast<int64_t>(values.size()));
}

void ColumnWriter::added(int64_t rows) {
  pending_rows_ += rows;
  if (pending_rows_ >= chunk_rows_) flush(false);
}

void ColumnWriter::flush(bool all) {
  const int64_t n = all ? pending_rows_ : (pending_rows_ / chunk_rows_) * chunk_rows_;
  if (n == 0) return;
  const int rank = spec_.width > 1 ? 2 : 1;
  const hsize_t new_dims[2] = {static_cast<hsize_t>(disk_rows_ + n), static_cast<hsize_t>(spec_.width)};
  h5::check(H5Dset_extent(h5::id(ds_), new_dims), where_, "H5Dset_extent");
  h5::Dataspace fs = select_rows(h5::id(ds_), spec_.width, disk_rows_, n, where_);
  h5::Dataspace ms = mem_space(rank, spec_.width, n, where_);
  if (spec_.dtype == Dtype::kStr) {
    std::vector<const char*> ptrs(static_cast<size_t>(n));
    for (int64_t r = 0; r < n; ++r) ptrs[static_cast<size_t>(r)] = pending_str_[r].c_str();
    h5::check(H5Dwrite(h5::id(ds_), h5::id(str_type_), h5::id(ms), h5::id(fs), H5P_DEFAULT, ptrs.data()), where_,
              "H5Dwrite");
    pending_str_.erase(pending_str_.begin(), pending_str_.begin() + n);
  } else {
    h5::check(H5Dwrite(h5::id(ds_), mem_type(spec_.dtype), h5::id(ms), h5::id(fs), H5P_DEFAULT, pending_.data()),
              where_, "H5Dwrite");
    const size_t bytes = static_cast<size_t>(n) * elem_size(spec_.dtype) * spec_.width;
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(bytes));
  }
  disk_rows_ += n;
  pending_rows_ -= n;
}

// ---- ColumnReader -------------------------------------------------------------------------------

ColumnReader::ColumnReader(hid_t group, const schema::ColumnSpec& spec, std::string where)
    : spec_(spec), where_(std::move(where)) {
  ITRAJ_CHECK(H5Lexists(group, spec_.name, H5P_DEFAULT) > 0, "%s: dataset is missing", where_.c_str());
  // A small chunk cache per dataset: one scene touches at most a few chunks of each, and a
  // reader holds ~90 datasets open (HDF5's default would allow 1 MiB each).
  h5::Plist dapl(h5::Hid(h5::check(H5Pcreate(H5P_DATASET_ACCESS), where_, "H5Pcreate")));
  h5::check(H5Pset_chunk_cache(h5::id(dapl), H5D_CHUNK_CACHE_NSLOTS_DEFAULT,
                               static_cast<size_t>(4 * schema::kChunkBytes), H5D_CHUNK_CACHE_W0_DEFAULT),
            where_, "H5Pset_chunk_cache");
  ds_ = h5::Dataset(h5::Hid(h5::check(H5Dopen2(group, spec_.name, h5::id(dapl)), where_, "H5Dopen2")));
  h5::Datatype t(h5::Hid(h5::check(H5Dget_type(h5::id(ds_)), where_, "H5Dget_type")));
  const H5T_class_t cls = H5Tget_class(h5::id(t));
  const bool ok_type =
      cls == type_class(spec_.dtype) && (spec_.dtype != Dtype::kStr || H5Tis_variable_str(h5::id(t)) > 0);
  ITRAJ_CHECK(ok_type, "%s: expected %s elements, found HDF5 type class %d", where_.c_str(), dtype_name(spec_.dtype),
              static_cast<int>(cls));
  h5::Dataspace fs(h5::Hid(h5::check(H5Dget_space(h5::id(ds_)), where_, "H5Dget_space")));
  const int rank = H5Sget_simple_extent_ndims(h5::id(fs));
  const int want_rank = spec_.width > 1 ? 2 : 1;
  hsize_t dims[2] = {0, 0};
  ITRAJ_CHECK(rank == want_rank, "%s: expected rank %d, found rank %d", where_.c_str(), want_rank, rank);
  H5Sget_simple_extent_dims(h5::id(fs), dims, nullptr);
  if (want_rank == 2) {
    ITRAJ_CHECK(dims[1] == static_cast<hsize_t>(spec_.width), "%s: expected shape [rows, %d], found [%llu, %llu]",
                where_.c_str(), spec_.width, static_cast<unsigned long long>(dims[0]),
                static_cast<unsigned long long>(dims[1]));
  }
  rows_ = static_cast<int64_t>(dims[0]);
}

void ColumnReader::check_range(int64_t begin, int64_t count) const {
  ITRAJ_CHECK(begin >= 0 && count >= 0 && begin + count <= rows_,
              "%s: rows [%lld, %lld) requested, the dataset has %lld rows (corrupt index)", where_.c_str(),
              static_cast<long long>(begin), static_cast<long long>(begin + count), static_cast<long long>(rows_));
}

void ColumnReader::read_raw(int64_t begin, int64_t count, void* out) const {
  check_range(begin, count);
  if (count == 0) return;
  const int rank = spec_.width > 1 ? 2 : 1;
  h5::Dataspace fs = select_rows(h5::id(ds_), spec_.width, begin, count, where_);
  h5::Dataspace ms = mem_space(rank, spec_.width, count, where_);
  h5::check(H5Dread(h5::id(ds_), mem_type(spec_.dtype), h5::id(ms), h5::id(fs), H5P_DEFAULT, out), where_, "H5Dread");
}

std::vector<std::string> ColumnReader::read_strings(int64_t begin, int64_t count) const {
  ITRAJ_ASSERT(spec_.dtype == Dtype::kStr);
  check_range(begin, count);
  std::vector<std::string> out;
  if (count == 0) return out;
  h5::Dataspace fs = select_rows(h5::id(ds_), 1, begin, count, where_);
  h5::Dataspace ms = mem_space(1, 1, count, where_);
  h5::Datatype t = h5::vlen_string_type();
  std::vector<char*> ptrs(static_cast<size_t>(count), nullptr);
  h5::check(H5Dread(h5::id(ds_), h5::id(t), h5::id(ms), h5::id(fs), H5P_DEFAULT, ptrs.data()), where_, "H5Dread");
  out.reserve(ptrs.size());
  for (char* p : ptrs) out.emplace_back(p != nullptr ? p : "");
  H5Dvlen_reclaim(h5::id(t), h5::id(ms), H5P_DEFAULT, ptrs.data());
  return out;
}

// ---- TableWriter / TableReader ------------------------------------------------------------------

TableWriter::TableWriter(hid_t file, const schema::TableSpec& spec, int compression_level, const std::string& shard)
    : spec_(&spec), where_("shard '" + shard + "': table '" + spec.name + "'") {
  h5::Plist lcpl(h5::Hid(h5::check(H5Pcreate(H5P_LINK_CREATE), where_, "H5Pcreate")));
  h5::check(H5Pset_create_intermediate_group(h5::id(lcpl), 1), where_, "H5Pset_create_intermediate_group");
  group_ = h5::Group(
      h5::Hid(h5::check(H5Gcreate2(file, spec.name, h5::id(lcpl), H5P_DEFAULT, H5P_DEFAULT), where_, "H5Gcreate2")));
  columns_.reserve(spec.columns.size());
  for (const auto& c : spec.columns) {
    columns_.emplace_back(h5::id(group_), c, compression_level,
                          "shard '" + shard + "': dataset '" + spec.name + "/" + c.name + "'");
  }
  if (spec.has_scene_offset) {
    const schema::ColumnSpec off{schema::kSceneOffset, Dtype::kI64, 1, nullptr};
    offset_.emplace_back(h5::id(group_), off, compression_level,
                         "shard '" + shard + "': dataset '" + spec.name + "/" + schema::kSceneOffset + "'");
    offset_[0].append(std::vector<int64_t>{0});
  }
}

ColumnWriter& TableWriter::col(const char* name) {
  for (auto& c : columns_) {
    if (std::strcmp(c.spec().name, name) == 0) return c;
  }
  ITRAJ_ASSERT(false && "unknown column");
  return columns_.front();
}

void TableWriter::end_scene() {
  const int64_t rows = columns_.front().total_rows();
  for (const auto& c : columns_) ITRAJ_ASSERT(c.total_rows() == rows);
  if (!offset_.empty()) offset_[0].append(std::vector<int64_t>{rows});
}

void TableWriter::flush(bool all) {
  for (auto& c : columns_) c.flush(all);
  for (auto& c : offset_) c.flush(all);
}

TableReader::TableReader(hid_t file, const schema::TableSpec& spec, const std::string& shard, int64_t num_scenes)
    : spec_(&spec), where_("shard '" + shard + "': table '" + spec.name + "'") {
  const hid_t g = H5Gopen2(file, spec.name, H5P_DEFAULT);
  ITRAJ_CHECK(g >= 0, "%s: group is missing (expected by schema_version %d)", where_.c_str(), kShardSchemaVersion);
  group_ = h5::Group(h5::Hid(g));
  columns_.reserve(spec.columns.size());
  for (const auto& c : spec.columns) {
    columns_.emplace_back(h5::id(group_), c, "shard '" + shard + "': dataset '" + spec.name + "/" + c.name + "'");
  }
  rows_ = columns_.front().rows();
  for (const auto& c : columns_) {
    ITRAJ_CHECK(c.rows() == rows_, "%s: column '%s' has %lld rows, column '%s' has %lld", where_.c_str(),
                spec.columns.front().name, static_cast<long long>(rows_),
                spec.columns[static_cast<size_t>(&c - columns_.data())].name, static_cast<long long>(c.rows()));
  }
  if (spec.has_scene_offset) {
    const schema::ColumnSpec off{schema::kSceneOffset, Dtype::kI64, 1, nullptr};
    offset_.emplace_back(h5::id(group_), off,
                         "shard '" + shard + "': dataset '" + spec.name + "/" + schema::kSceneOffset + "'");
    ITRAJ_CHECK(offset_[0].rows() == num_scenes + 1, "%s: scene_offset has %lld rows, expected num_scenes + 1 = %lld",
                where_.c_str(), static_cast<long long>(offset_[0].rows()), static_cast<long long>(num_scenes + 1));
  } else {
    ITRAJ_CHECK(rows_ == num_scenes, "%s: %lld rows, expected num_scenes = %lld", where_.c_str(),
                static_cast<long long>(rows_), static_cast<long long>(num_scenes));
  }
}

const ColumnReader& TableReader::col(const char* name) const {
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (std::strcmp(spec_->columns[i].name, name) == 0) return columns_[i];
  }
  ITRAJ_ASSERT(false && "unknown column");
  return columns_.front();
}

std::pair<int64_t, int64_t> TableReader::scene_rows(int64_t i) const {
  if (offset_.empty()) return {i, 1};
  const std::vector<int64_t> o = offset_[0].read<int64_t>(i, 2);
  ITRAJ_CHECK(o[0] >= 0 && o[1] >= o[0] && o[1] <= rows_,
              "%s: scene %lld has rows [%lld, %lld), the table has %lld rows (corrupt index)", where_.c_str(),
              static_cast<long long>(i), static_cast<long long>(o[0]), static_cast<long long>(o[1]),
              static_cast<long long>(rows_));
  return {o[0], o[1] - o[0]};
}

}  // namespace itraj::io
