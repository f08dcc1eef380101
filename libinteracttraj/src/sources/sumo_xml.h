// Internal: streamed reading of SUMO's XML files (plain or gzip) with expat, and the small
// attribute helpers the SUMO readers share. Not installed.
//
// A file is read in 256 KiB chunks through zlib's gzread (which passes plain files through
// unchanged), so a file of any size is parsed in constant memory. Every error names the file,
// the line and column, the element and the attribute.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace itraj::sources::sumo_detail {

/// The attributes of one element, as expat hands them over (name, value, name, value, ..., null).
class Attrs {
 public:
  explicit Attrs(const char** raw) : raw_(raw) {}
  /// The value of `name`, or nullptr when absent.
  [[nodiscard]] const char* find(std::string_view name) const;
  [[nodiscard]] bool has(std::string_view name) const { return find(name) != nullptr; }

 private:
  const char** raw_;
};

/// The parser of one file; handlers are called for every element (name without namespace).
class XmlFile {
 public:
  using StartFn = std::function<void(std::string_view element, const Attrs& attrs)>;
  using EndFn = std::function<void(std::string_view element)>;

  /// Throws itraj::Error when the file does not exist or cannot be opened.
  explicit XmlFile(std::string path);
  ~XmlFile();
  XmlFile(const XmlFile&) = delete;
  XmlFile& operator=(const XmlFile&) = delete;

  /// Parses the whole file (or until stop()); malformed XML throws itraj::Error with the expat
  /// message, file, line and column. Exceptions thrown by the handlers propagate unchanged.
  void parse(const StartFn& on_start, const EndFn& on_end = nullptr);
  /// Stops parsing after the current element (callable from a handler).
  void stop();

  /// "FILE:LINE:COL" of the element being handled (for error messages).
  [[nodiscard]] std::string where() const;
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] int64_t line() const;

  // ---- attribute helpers; errors name where(), the element and the attribute ----
  [[nodiscard]] std::string str(std::string_view element, const Attrs& a, std::string_view name) const;
  [[nodiscard]] std::string str_or(const Attrs& a, std::string_view name, std::string fallback) const;
  [[nodiscard]] double num(std::string_view element, const Attrs& a, std::string_view name) const;
  [[nodiscard]] double num_or(std::string_view element, const Attrs& a, std::string_view name, double fallback) const;
  /// Parses a number; nullopt-like: returns false for SUMO's "NA"/"None"/"" (value untouched).
  [[nodiscard]] bool num_opt(std::string_view element, const Attrs& a, std::string_view name, double* value) const;

 private:
  struct Impl;
  Impl* impl_;
  std::string path_;
};

/// Parses a decimal number from the whole of `s`; false when it is not one.
[[nodiscard]] bool parse_double(std::string_view s, double* out);

}  // namespace itraj::sources::sumo_detail
