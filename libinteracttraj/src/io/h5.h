// Small RAII layer over the HDF5 C API, private to io/. Handles are std::unique_ptr with a
// deleter whose `pointer` is a nullable wrapper around hid_t (the ggml-cpp.h pattern), so every
// identifier is closed exactly once, also when an itraj::Error unwinds.
//
// Every helper that calls HDF5 checks the return value and throws itraj::Error whose message
// starts with `where` (the shard path and the object) and ends with HDF5's own innermost
// error description.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace itraj::io::h5 {

/// hid_t as a NullablePointer (-1 is "null"), so that unique_ptr can own it.
struct Hid {
  hid_t id = -1;
  Hid() = default;
  Hid(std::nullptr_t) {}  // NOLINT: required by NullablePointer
  explicit Hid(hid_t i) : id(i) {}
  explicit operator bool() const { return id >= 0; }
  friend bool operator==(Hid a, Hid b) { return a.id == b.id; }
  friend bool operator!=(Hid a, Hid b) { return a.id != b.id; }
  friend bool operator==(Hid a, std::nullptr_t) { return a.id < 0; }
  friend bool operator!=(Hid a, std::nullptr_t) { return a.id >= 0; }
};

template <herr_t (*Close)(hid_t)>
struct HidCloser {
  using pointer = Hid;
  void operator()(Hid h) const {
    if (h.id >= 0) Close(h.id);
  }
};

struct Object;  // tag type; never dereferenced
using File = std::unique_ptr<Object, HidCloser<H5Fclose>>;
using Group = std::unique_ptr<Object, HidCloser<H5Gclose>>;
using Dataset = std::unique_ptr<Object, HidCloser<H5Dclose>>;
using Dataspace = std::unique_ptr<Object, HidCloser<H5Sclose>>;
using Datatype = std::unique_ptr<Object, HidCloser<H5Tclose>>;
using Plist = std::unique_ptr<Object, HidCloser<H5Pclose>>;
using Attribute = std::unique_ptr<Object, HidCloser<H5Aclose>>;

[[nodiscard]] inline hid_t id(const File& h) { return h.get().id; }
[[nodiscard]] inline hid_t id(const Group& h) { return h.get().id; }
[[nodiscard]] inline hid_t id(const Dataset& h) { return h.get().id; }
[[nodiscard]] inline hid_t id(const Dataspace& h) { return h.get().id; }
[[nodiscard]] inline hid_t id(const Datatype& h) { return h.get().id; }
[[nodiscard]] inline hid_t id(const Plist& h) { return h.get().id; }
[[nodiscard]] inline hid_t id(const Attribute& h) { return h.get().id; }

/// Turns HDF5's automatic error printing off for the lifetime of the guard (our messages say
/// what went wrong) and restores the previous handler afterwards.
class QuietErrors {
 public:
  QuietErrors();
  ~QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

/// The innermost description on HDF5's current error stack ("" when empty).
[[nodiscard]] std::string last_error();

/// Throws itraj::Error "<where>: <what> (HDF5: <last_error>)" when `status` < 0; returns status.
hid_t check(hid_t status, const std::string& where, const char* what);

/// Variable-length UTF-8 C string type (memory and file use the same type).
[[nodiscard]] Datatype vlen_string_type();

// ---- attributes ------------------------------------------------------------------------------
void write_attr_string(hid_t obj, const char* name, const std::string& value, const std::string& where);
void write_attr_i64(hid_t obj, const char* name, int64_t value, const std::string& where);
void write_attr_f64(hid_t obj, const char* name, double value, const std::string& where);
[[nodiscard]] bool has_attr(hid_t obj, const char* name);
/// Reads a scalar string attribute (fixed or variable length).
[[nodiscard]] std::string read_attr_string(hid_t obj, const char* name, const std::string& where);
[[nodiscard]] int64_t read_attr_i64(hid_t obj, const char* name, const std::string& where);
[[nodiscard]] double read_attr_f64(hid_t obj, const char* name, const std::string& where);

}  // namespace itraj::io::h5
