// The codes as JSON, both ways. The reader is a small strict scanner for exactly this schema so
// that every error names its line and column (docs/codes.md, "Text formats").
#include <cctype>
#include <string>
#include <vector>

#include "interacttraj/codes/text_format.h"
#include "interacttraj/core/error.h"
#include "range_check.h"

namespace itraj::codes {

namespace {

template <size_t N>
std::string list(const std::array<int, N>& a) {
  std::string s = "[";
  for (size_t k = 0; k < N; ++k) {
    if (k) s += ", ";
    s += std::to_string(a[k]);
  }
  return s + "]";
}

template <typename Row>
std::string rows(const std::vector<Row>& v, bool compact) {
  if (v.empty()) return "[]";
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) s += ",";
    s += compact ? (i ? " " : "") : "\n    ";
    s += list(v[i].to_array());
  }
  s += compact ? "]" : "\n  ]";
  return s;
}

}  // namespace

std::string to_json(const SceneCodes& codes, bool compact) {
  const char* nl = compact ? " " : "\n  ";
  std::string s = compact ? "{" : "{\n  ";
  s += "\"map_code\": " + list(codes.map.to_array()) + "," + nl;
  s += "\"vehicle_codes\": " + rows(codes.vehicles, compact) + "," + nl;
  s += "\"interaction_codes\": " + rows(codes.interactions, compact);
  s += compact ? "}" : "\n}";
  return s;
}

namespace {

class JsonScanner {
 public:
  explicit JsonScanner(const std::string& s) : s_(s) {}

  [[noreturn]] void fail(const std::string& expected) const {
    std::string found;
    if (i_ >= s_.size()) {
      found = "end of input";
    } else {
      found = "'";
      for (size_t k = i_; k < s_.size() && k < i_ + 20 && s_[k] != '\n'; ++k) {
        found.push_back(std::isprint(static_cast<unsigned char>(s_[k])) ? s_[k] : '?');
      }
      found += "'";
    }
    ITRAJ_FAIL("codes JSON line %d, column %d: expected %s, found %s", line(), column(), expected.c_str(),
               found.c_str());
  }
  [[noreturn]] void fail_at(size_t at, const std::string& message) {
    i_ = at;
    ITRAJ_FAIL("codes JSON line %d, column %d: %s", line(), column(), message.c_str());
  }
  int line() const {
    int l = 1;
    for (size_t k = 0; k < i_ && k < s_.size(); ++k) l += s_[k] == '\n';
    return l;
  }
  int column() const {
    size_t k = i_;
    while (k > 0 && s_[k - 1] != '\n') --k;
    return static_cast<int>(i_ - k) + 1;
  }
  size_t pos() const { return i_; }

  void skip_ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }
  bool accept(char c) {
    skip_ws();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void expect(char c, const std::string& what) {
    if (!accept(c)) fail(what);
  }
  // Text before the first '{' is ignored.
  void seek_object() {
    const size_t k = s_.find('{');
    if (k == std::string::npos) {
      i_ = s_.size();
      fail("a JSON object '{'");
    }
    i_ = k;
  }
  std::string key() {
    skip_ws();
    if (i_ >= s_.size() || s_[i_] != '"') fail("a quoted key");
    const size_t start = ++i_;
    while (i_ < s_.size() && s_[i_] != '"') {
      const unsigned char c = static_cast<unsigned char>(s_[i_]);
      if (c == '\\' || c < 0x20 || c >= 0x7f) fail("a plain key (letters, digits, '_')");
      ++i_;
    }
    if (i_ >= s_.size()) fail("'\"' closing the key");
    std::string k = s_.substr(start, i_ - start);
    ++i_;
    return k;
  }
  int integer(const std::string& where) {
    skip_ws();
    const size_t start = i_;
    if (i_ < s_.size() && s_[i_] == '-') ++i_;
    const size_t digits = i_;
    while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    if (i_ == digits) {
      i_ = start;
      fail("an integer in " + where);
    }
    if ((s_[digits] == '0' && i_ - digits > 1) || i_ - digits > 6) {
      i_ = start;
      fail("an integer of at most 6 digits without leading zeros in " + where);
    }
    if (i_ < s_.size() && (s_[i_] == '.' || s_[i_] == 'e' || s_[i_] == 'E')) {
      i_ = start;
      fail("an integer (no fraction or exponent) in " + where);
    }
    return std::stoi(s_.substr(start, i_ - start));
  }
  std::vector<int> int_list(const std::string& where, size_t n) {
    const size_t start = (skip_ws(), i_);
    expect('[', "'[' opening " + where);
    std::vector<int> v;
    if (!accept(']')) {
      for (;;) {
        v.push_back(integer(where));
        if (accept(']')) break;
        if (!accept(',')) fail("',' or ']' in " + where);
      }
    }
    if (v.size() != n) {
      fail_at(start, format("%s: expected %zu integers, found %zu", where.c_str(), n, v.size()));
    }
    return v;
  }

 private:
  const std::string& s_;
  size_t i_ = 0;
};

}  // namespace

SceneCodes parse_json(const std::string& text, const CodeOptions& options, const ParseOptions& po) {
  options.validate();
  JsonScanner j(text);
  j.seek_object();
  j.expect('{', "'{'");
  SceneCodes out;
  bool seen_map = false, seen_veh = false, seen_int = false;
  size_t veh_at = 0, int_at = 0;  // where the vehicle_codes / interaction_codes arrays open
  if (!j.accept('}')) {
    for (;;) {
      const size_t key_pos = (j.skip_ws(), j.pos());
      const std::string k = j.key();
      j.expect(':', "':' after the key \"" + k + "\"");
      if (k == "map_code") {
        if (seen_map) j.fail_at(key_pos, "a second \"map_code\" key");
        seen_map = true;
        const size_t at = (j.skip_ws(), j.pos());
        const std::vector<int> v = j.int_list("map_code", kMapCodeLength);
        std::array<int, kMapCodeLength> a{};
        std::copy(v.begin(), v.end(), a.begin());
        out.map = MapCode::from_array(a);
        const std::string err = detail::map_range_error(out.map, options);
        if (!err.empty()) j.fail_at(at, "map_code: " + err);
      } else if (k == "vehicle_codes" || k == "interaction_codes") {
        const bool veh = k == "vehicle_codes";
        if (veh ? seen_veh : seen_int) j.fail_at(key_pos, "a second \"" + k + "\" key");
        (veh ? seen_veh : seen_int) = true;
        (veh ? veh_at : int_at) = (j.skip_ws(), j.pos());
        j.expect('[', "'[' opening " + k);
        if (!j.accept(']')) {
          for (size_t row = 0;; ++row) {
            const std::string where = format("%s[%zu]", k.c_str(), row);
            const size_t at = (j.skip_ws(), j.pos());
            if (static_cast<int>(row) >= options.max_vehicles) {
              j.fail_at(at, format("%s: more than max_vehicles = %d rows", k.c_str(), options.max_vehicles));
            }
            const std::vector<int> v = j.int_list(where, veh ? kVehicleCodeLength : kInteractionCodeLength);
            std::string err;
            if (veh) {
              std::array<int, kVehicleCodeLength> a{};
              std::copy(v.begin(), v.end(), a.begin());
              out.vehicles.push_back(VehicleCode::from_array(a));
              err = detail::vehicle_range_error(out.vehicles.back(), options, po.allow_missing_samples);
            } else {
              std::array<int, kInteractionCodeLength> a{};
              std::copy(v.begin(), v.end(), a.begin());
              out.interactions.push_back(InteractionCode::from_array(a));
              err = detail::interaction_range_error(out.interactions.back(), options, po.allow_missing_samples);
            }
            if (!err.empty()) j.fail_at(at, where + ": " + err);
            if (j.accept(']')) break;
            if (!j.accept(',')) j.fail("',' or ']' in " + k);
          }
        }
      } else {
        j.fail_at(key_pos, "unknown key \"" + k + "\" (expected map_code, vehicle_codes or interaction_codes)");
      }
      if (j.accept('}')) break;
      if (!j.accept(',')) j.fail("',' or '}' after the value of \"" + k + "\"");
    }
  }
  const size_t end = j.pos();
  if (!seen_map) j.fail_at(end - 1, "the object has no \"map_code\" key");
  if (!seen_veh) j.fail_at(end - 1, "the object has no \"vehicle_codes\" key");
  if (!seen_int) j.fail_at(end - 1, "the object has no \"interaction_codes\" key");
  // As in the text format, where a block without rows is an error: the ego's rows are required
  // (Psi always emits them), so every value parse_json returns also prints as parseable text.
  if (out.vehicles.empty()) j.fail_at(veh_at, "vehicle_codes: expected at least the ego row 'V1', found 0 rows");
  if (out.interactions.empty())
    j.fail_at(int_at, "interaction_codes: expected at least the ego row 'I1', found 0 rows");
  return out;
}

}  // namespace itraj::codes
