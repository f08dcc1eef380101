#include "sources/sumo_xml.h"

#include <expat.h>
#include <zlib.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <exception>
#include <filesystem>
#include <vector>

#include "interacttraj/core/error.h"

namespace itraj::sources::sumo_detail {

const char* Attrs::find(std::string_view name) const {
  for (const char** p = raw_; p != nullptr && *p != nullptr; p += 2) {
    if (name == p[0]) return p[1];
  }
  return nullptr;
}

bool parse_double(std::string_view s, double* out) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return false;
  *out = v;
  return true;
}

struct XmlFile::Impl {
  gzFile gz = nullptr;
  XML_Parser parser = nullptr;
  const StartFn* on_start = nullptr;
  const EndFn* on_end = nullptr;
  std::exception_ptr error;
  bool stopped = false;

  static std::string_view local_name(const char* name) {
    // expat without namespace processing hands over "prefix:name" verbatim; SUMO uses none.
    return std::string_view(name);
  }
  static void XMLCALL start(void* self, const XML_Char* name, const XML_Char** attrs) {
    auto* d = static_cast<Impl*>(self);
    if (d->error) return;
    try {
      (*d->on_start)(local_name(name), Attrs(attrs));
    } catch (...) {
      d->error = std::current_exception();
      XML_StopParser(d->parser, XML_FALSE);
    }
  }
  static void XMLCALL end(void* self, const XML_Char* name) {
    auto* d = static_cast<Impl*>(self);
    if (d->error || d->on_end == nullptr || !*d->on_end) return;
    try {
      (*d->on_end)(local_name(name));
    } catch (...) {
      d->error = std::current_exception();
      XML_StopParser(d->parser, XML_FALSE);
    }
  }
};

XmlFile::XmlFile(std::string path) : impl_(new Impl), path_(std::move(path)) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path_, ec)) {
    delete impl_;
    impl_ = nullptr;
    ITRAJ_FAIL("%s: no such file (expected a SUMO XML file, plain or .gz)", path_.c_str());
  }
  impl_->gz = gzopen(path_.c_str(), "rb");
  if (impl_->gz == nullptr) {
    delete impl_;
    impl_ = nullptr;
    ITRAJ_FAIL("%s: cannot open: %s", path_.c_str(), std::strerror(errno));
  }
  gzbuffer(impl_->gz, 1 << 18);
  impl_->parser = XML_ParserCreate(nullptr);
  ITRAJ_ASSERT(impl_->parser != nullptr);
  XML_SetUserData(impl_->parser, impl_);
  XML_SetElementHandler(impl_->parser, &Impl::start, &Impl::end);
}

XmlFile::~XmlFile() {
  if (impl_ == nullptr) return;
  if (impl_->parser != nullptr) XML_ParserFree(impl_->parser);
  if (impl_->gz != nullptr) gzclose(impl_->gz);
  delete impl_;
}

void XmlFile::stop() {
  impl_->stopped = true;
  XML_StopParser(impl_->parser, XML_FALSE);
}

int64_t XmlFile::line() const { return static_cast<int64_t>(XML_GetCurrentLineNumber(impl_->parser)); }

std::string XmlFile::where() const {
  return format("%s:%lld:%lld", path_.c_str(), static_cast<long long>(XML_GetCurrentLineNumber(impl_->parser)),
                static_cast<long long>(XML_GetCurrentColumnNumber(impl_->parser)) + 1);
}

void XmlFile::parse(const StartFn& on_start, const EndFn& on_end) {
  impl_->on_start = &on_start;
  impl_->on_end = &on_end;
  std::vector<char> buf(1 << 18);
  bool saw_any = false;
  for (;;) {
    const int n = gzread(impl_->gz, buf.data(), static_cast<unsigned>(buf.size()));
    if (n < 0) {
      int errnum = 0;
      const char* msg = gzerror(impl_->gz, &errnum);
      ITRAJ_FAIL("%s: read error (truncated or corrupt gzip?): %s", path_.c_str(), msg);
    }
    saw_any = saw_any || n > 0;
    const bool last = n == 0;
    const XML_Status st = XML_Parse(impl_->parser, buf.data(), n, last ? XML_TRUE : XML_FALSE);
    if (impl_->error) std::rethrow_exception(impl_->error);
    if (st == XML_STATUS_SUSPENDED || impl_->stopped) return;
    if (st == XML_STATUS_ERROR) {
      if (XML_GetErrorCode(impl_->parser) == XML_ERROR_ABORTED && impl_->stopped) return;
      ITRAJ_FAIL("%s: malformed XML: %s (expected a well-formed SUMO XML file)", where().c_str(),
                 XML_ErrorString(XML_GetErrorCode(impl_->parser)));
    }
    if (last) break;
  }
  ITRAJ_CHECK(saw_any, "%s: the file is empty (expected a SUMO XML file)", path_.c_str());
}

std::string XmlFile::str(std::string_view element, const Attrs& a, std::string_view name) const {
  const char* v = a.find(name);
  ITRAJ_CHECK(v != nullptr, "%s: <%.*s> has no '%.*s' attribute", where().c_str(), static_cast<int>(element.size()),
              element.data(), static_cast<int>(name.size()), name.data());
  return v;
}

std::string XmlFile::str_or(const Attrs& a, std::string_view name, std::string fallback) const {
  const char* v = a.find(name);
  return v != nullptr ? std::string(v) : std::move(fallback);
}

double XmlFile::num(std::string_view element, const Attrs& a, std::string_view name) const {
  const char* v = a.find(name);
  ITRAJ_CHECK(v != nullptr, "%s: <%.*s> has no '%.*s' attribute", where().c_str(), static_cast<int>(element.size()),
              element.data(), static_cast<int>(name.size()), name.data());
  double out = 0.0;
  ITRAJ_CHECK(parse_double(v, &out), "%s: <%.*s %.*s=\"%s\">: expected a number", where().c_str(),
              static_cast<int>(element.size()), element.data(), static_cast<int>(name.size()), name.data(), v);
  return out;
}

double XmlFile::num_or(std::string_view element, const Attrs& a, std::string_view name, double fallback) const {
  return a.has(name) ? num(element, a, name) : fallback;
}

bool XmlFile::num_opt(std::string_view element, const Attrs& a, std::string_view name, double* value) const {
  const char* v = a.find(name);
  if (v == nullptr) return false;
  const std::string_view s(v);
  if (s.empty() || s == "NA" || s == "None" || s == "nan") return false;
  ITRAJ_CHECK(parse_double(s, value), "%s: <%.*s %.*s=\"%s\">: expected a number or NA", where().c_str(),
              static_cast<int>(element.size()), element.data(), static_cast<int>(name.size()), name.data(), v);
  return true;
}

}  // namespace itraj::sources::sumo_detail
