#include "io/h5.h"

#include <cctype>
#include <vector>

#include "interacttraj/core/error.h"

namespace itraj::io::h5 {

QuietErrors::QuietErrors() {
  H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietErrors::~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

namespace {
struct WalkState {
  std::string outer;
  std::string inner;
};
herr_t walk_cb(unsigned n, const H5E_error2_t* err, void* data) {
  auto* s = static_cast<WalkState*>(data);
  const std::string desc = err->desc != nullptr ? err->desc : "";
  if (n == 0) s->outer = desc;  // walked downward: entry 0 is the API call
  s->inner = desc;              // ... and the last one the most specific cause
  return 0;
}
}  // namespace

std::string last_error() {
  WalkState s;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walk_cb, &s);
  if (s.outer.empty()) return s.inner;
  if (s.inner.empty() || s.inner == s.outer) return s.outer;
  return s.outer + ": " + s.inner;
}

hid_t check(hid_t status, const std::string& where, const char* what) {
  if (status < 0) {
    const std::string cause = last_error();
    std::string lower = cause;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower.find("fletcher32") != std::string::npos) {
      ITRAJ_FAIL(
          "%s: checksum mismatch: a chunk's stored Fletcher-32 checksum does not match its "
          "bytes, so the file is damaged on disk (%s failed; HDF5: %s). HINT: write the "
          "shard again (preprocess) or restore it from a copy.",
          where.c_str(), what, cause.c_str());
    }
    ITRAJ_FAIL("%s: %s failed (HDF5: %s)", where.c_str(), what, cause.empty() ? "no detail" : cause.c_str());
  }
  return status;
}

Datatype vlen_string_type() {
  Datatype t(Hid(H5Tcopy(H5T_C_S1)));
  ITRAJ_ASSERT(t != nullptr);
  ITRAJ_ASSERT(H5Tset_size(id(t), H5T_VARIABLE) >= 0);
  ITRAJ_ASSERT(H5Tset_cset(id(t), H5T_CSET_UTF8) >= 0);
  return t;
}

namespace {
void write_scalar_attr(hid_t obj, const char* name, hid_t file_type, hid_t mem_type, const void* value,
                       const std::string& where) {
  const std::string w = where + ": attribute '" + name + "'";
  if (H5Aexists(obj, name) > 0) check(H5Adelete(obj, name), w, "H5Adelete");
  Dataspace space(Hid(check(H5Screate(H5S_SCALAR), w, "H5Screate")));
  Attribute attr(Hid(check(H5Acreate2(obj, name, file_type, id(space), H5P_DEFAULT, H5P_DEFAULT), w, "H5Acreate2")));
  check(H5Awrite(id(attr), mem_type, value), w, "H5Awrite");
}

Attribute open_attr(hid_t obj, const char* name, const std::string& where) {
  ITRAJ_CHECK(H5Aexists(obj, name) > 0, "%s: attribute '%s' is missing", where.c_str(), name);
  return Attribute(Hid(check(H5Aopen(obj, name, H5P_DEFAULT), where, "H5Aopen")));
}
}  // namespace

void write_attr_string(hid_t obj, const char* name, const std::string& value, const std::string& where) {
  Datatype t = vlen_string_type();
  const char* p = value.c_str();
  write_scalar_attr(obj, name, id(t), id(t), &p, where);
}

void write_attr_i64(hid_t obj, const char* name, int64_t value, const std::string& where) {
  write_scalar_attr(obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value, where);
}

void write_attr_f64(hid_t obj, const char* name, double value, const std::string& where) {
  write_scalar_attr(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, where);
}

bool has_attr(hid_t obj, const char* name) { return H5Aexists(obj, name) > 0; }

std::string read_attr_string(hid_t obj, const char* name, const std::string& where) {
  const std::string w = where + ": attribute '" + name + "'";
  Attribute attr = open_attr(obj, name, where);
  Datatype ft(Hid(check(H5Aget_type(id(attr)), w, "H5Aget_type")));
  ITRAJ_CHECK(H5Tget_class(id(ft)) == H5T_STRING, "%s: expected a string, found another type", w.c_str());
  Dataspace space(Hid(check(H5Aget_space(id(attr)), w, "H5Aget_space")));
  ITRAJ_CHECK(H5Sget_simple_extent_npoints(id(space)) == 1, "%s: expected a scalar string, found %lld elements",
              w.c_str(), static_cast<long long>(H5Sget_simple_extent_npoints(id(space))));
  if (H5Tis_variable_str(id(ft)) > 0) {
    Datatype mt = vlen_string_type();
    char* p = nullptr;
    check(H5Aread(id(attr), id(mt), &p), w, "H5Aread");
    std::string s = p != nullptr ? p : "";
    if (p != nullptr) H5free_memory(p);
    return s;
  }
  // Fixed-length (e.g. written by another tool): read the raw bytes, stop at the first NUL.
  const size_t n = H5Tget_size(id(ft));
  Datatype mt(Hid(check(H5Tcopy(id(ft)), w, "H5Tcopy")));
  std::vector<char> buf(n + 1, '\0');
  check(H5Aread(id(attr), id(mt), buf.data()), w, "H5Aread");
  return std::string(buf.data());
}

namespace {
// A scalar numeric attribute of HDF5 class `cls` ("an integer", "a float"), read as `mem_type`.
template <typename T>
T read_numeric_attr(hid_t obj, const char* name, const std::string& where, H5T_class_t cls, hid_t mem_type,
                    const char* expected) {
  const std::string w = where + ": attribute '" + name + "'";
  Attribute attr = open_attr(obj, name, where);
  Datatype ft(Hid(check(H5Aget_type(id(attr)), w, "H5Aget_type")));
  ITRAJ_CHECK(H5Tget_class(id(ft)) == cls, "%s: expected %s, found another type", w.c_str(), expected);
  T v{};
  check(H5Aread(id(attr), mem_type, &v), w, "H5Aread");
  return v;
}
}  // namespace

int64_t read_attr_i64(hid_t obj, const char* name, const std::string& where) {
  return read_numeric_attr<int64_t>(obj, name, where, H5T_INTEGER, H5T_NATIVE_INT64, "an integer");
}

double read_attr_f64(hid_t obj, const char* name, const std::string& where) {
  return read_numeric_attr<double>(obj, name, where, H5T_FLOAT, H5T_NATIVE_DOUBLE, "a float");
}

}  // namespace itraj::io::h5
