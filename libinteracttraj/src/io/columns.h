// Buffered, chunk-aligned appends to the columns of a shard table, and hyperslab reads of a row
// range. Private to io/; the layout itself is in shard_schema.h.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "interacttraj/core/error.h"
#include "io/h5.h"
#include "io/shard_schema.h"

namespace itraj::io {

template <class T>
constexpr schema::Dtype dtype_of() {
  if constexpr (std::is_same_v<T, int8_t>)
    return schema::Dtype::kI8;
  else if constexpr (std::is_same_v<T, uint8_t>)
    return schema::Dtype::kU8;
  else if constexpr (std::is_same_v<T, int32_t>)
    return schema::Dtype::kI32;
  else if constexpr (std::is_same_v<T, int64_t>)
    return schema::Dtype::kI64;
  else if constexpr (std::is_same_v<T, double>)
    return schema::Dtype::kF64;
  else
    static_assert(std::is_same_v<T, void>, "unsupported column element type");
}

/// Rows appended to a column are buffered and written in whole chunks (the remainder on
/// flush(true)), so every chunk is compressed once.
class ColumnWriter {
 public:
  ColumnWriter(hid_t group, const schema::ColumnSpec& spec, int compression_level, std::string where);

  /// values: [rows * width], row-major.
  template <class T>
  void append(const std::vector<T>& values) {
    ITRAJ_ASSERT(dtype_of<T>() == spec_.dtype);
    ITRAJ_ASSERT(values.size() % static_cast<size_t>(spec_.width) == 0);
    const auto* p = reinterpret_cast<const unsigned char*>(values.data());
    pending_.insert(pending_.end(), p, p + values.size() * sizeof(T));
    added(static_cast<int64_t>(values.size()) / spec_.width);
  }
  void append(const std::vector<std::string>& values);

  /// Writes the buffered whole chunks (all buffered rows when `all`).
  void flush(bool all);
  [[nodiscard]] int64_t total_rows() const { return disk_rows_ + pending_rows_; }
  [[nodiscard]] const schema::ColumnSpec& spec() const { return spec_; }

 private:
  void added(int64_t rows);
  schema::ColumnSpec spec_;
  std::string where_;
  h5::Dataset ds_;
  h5::Datatype str_type_;  // for kStr
  int64_t chunk_rows_ = 1;
  int64_t disk_rows_ = 0;
  int64_t pending_rows_ = 0;
  std::vector<unsigned char> pending_;
  std::vector<std::string> pending_str_;
};

class ColumnReader {
 public:
  /// Opens group/<spec.name>; throws when it is missing or its type or shape is not the spec's.
  ColumnReader(hid_t group, const schema::ColumnSpec& spec, std::string where);

  [[nodiscard]] int64_t rows() const { return rows_; }
  /// Rows [begin, begin + count) as [count * width] values.
  template <class T>
  [[nodiscard]] std::vector<T> read(int64_t begin, int64_t count) const {
    ITRAJ_ASSERT(dtype_of<T>() == spec_.dtype);
    std::vector<T> out(static_cast<size_t>(count * spec_.width));
    read_raw(begin, count, out.data());
    return out;
  }
  [[nodiscard]] std::vector<std::string> read_strings(int64_t begin, int64_t count) const;

 private:
  void check_range(int64_t begin, int64_t count) const;
  void read_raw(int64_t begin, int64_t count, void* out) const;
  schema::ColumnSpec spec_;
  std::string where_;
  h5::Dataset ds_;
  int64_t rows_ = 0;
};

/// One table being written: its group, its columns and the running scene_offset.
class TableWriter {
 public:
  TableWriter(hid_t file, const schema::TableSpec& spec, int compression_level, const std::string& shard);
  [[nodiscard]] ColumnWriter& col(const char* name);
  /// Closes the current scene's rows: every column must have received the same number of rows;
  /// appends the new end row to scene_offset.
  void end_scene();
  void flush(bool all);

 private:
  const schema::TableSpec* spec_;
  std::string where_;
  h5::Group group_;
  std::vector<ColumnWriter> columns_;
  std::vector<ColumnWriter> offset_;  // empty or one column
};

class TableReader {
 public:
  /// Opens and checks the table: every column has the same number of rows; scene_offset has
  /// num_scenes + 1 rows (the `scenes` table: num_scenes rows).
  TableReader(hid_t file, const schema::TableSpec& spec, const std::string& shard, int64_t num_scenes);
  [[nodiscard]] const ColumnReader& col(const char* name) const;
  /// {first row, row count} of scene i (checked against the column lengths).
  [[nodiscard]] std::pair<int64_t, int64_t> scene_rows(int64_t i) const;
  [[nodiscard]] const std::string& where() const { return where_; }

 private:
  const schema::TableSpec* spec_;
  std::string where_;
  h5::Group group_;
  std::vector<ColumnReader> columns_;
  std::vector<ColumnReader> offset_;
  int64_t rows_ = 0;
};

}  // namespace itraj::io
