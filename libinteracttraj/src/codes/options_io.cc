// CodeOptions by name: the one table of its fields and their text forms.
#include "interacttraj/codes/options_io.h"

#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "interacttraj/core/error.h"

namespace itraj::codes {

namespace {

using O = CodeOptions;

constexpr CodeOptionField d(const char* name, double O::*m, bool map_code) {
  return {name, CodeOptionType::kDouble, map_code, m, nullptr, nullptr};
}
constexpr CodeOptionField i(const char* name, int O::*m, bool map_code) {
  return {name, CodeOptionType::kInt, map_code, nullptr, m, nullptr};
}
constexpr CodeOptionField b(const char* name, bool O::*m, bool map_code) {
  return {name, CodeOptionType::kBool, map_code, nullptr, nullptr, m};
}

constexpr bool kMap = true;  // read by the map code (extract_map_code)
constexpr bool kRest = false;

std::string joined_names() {
  std::string s;
  for (const CodeOptionField& f : code_option_fields()) {
    if (!s.empty()) s += ", ";
    s += f.name;
  }
  return s;
}

const CodeOptionField& known(const std::string& name, const std::string& where) {
  const CodeOptionField* f = find_code_option(name);
  if (f == nullptr) {
    ITRAJ_FAIL("%s: unknown code option '%s'; the code options are: %s", where.c_str(), name.c_str(),
               joined_names().c_str());
  }
  return *f;
}

}  // namespace

const std::vector<CodeOptionField>& code_option_fields() {
  // In CodeOptions' order (code_book.h). map_code: the fields extract_map_code reads, which the
  // map library's index.json records (lane_width_m and distance_range_m included).
  static const std::vector<CodeOptionField> kFields = {
      d("vehicle_distance_gap_m", &O::vehicle_distance_gap_m, kRest),
      d("interaction_distance_gap_m", &O::interaction_distance_gap_m, kRest),
      d("intersection_distance_gap_m", &O::intersection_distance_gap_m, kMap),
      d("distance_range_m", &O::distance_range_m, kMap),
      i("num_regions", &O::num_regions, kRest),
      d("speed_gap_mps", &O::speed_gap_mps, kRest),
      d("speed_range_mps", &O::speed_range_mps, kRest),
      d("sample_interval_s", &O::sample_interval_s, kRest),
      i("max_vehicles", &O::max_vehicles, kRest),
      i("max_lane_count", &O::max_lane_count, kMap),
      d("stop_max_displacement_m", &O::stop_max_displacement_m, kRest),
      d("stop_max_speed_change_mps", &O::stop_max_speed_change_mps, kRest),
      d("lane_width_m", &O::lane_width_m, kMap),
      d("turn_min_heading_change_rad", &O::turn_min_heading_change_rad, kRest),
      d("turn_min_lateral_lane_widths", &O::turn_min_lateral_lane_widths, kRest),
      d("lane_change_max_heading_change_rad", &O::lane_change_max_heading_change_rad, kRest),
      d("lane_change_min_lateral_lane_widths", &O::lane_change_min_lateral_lane_widths, kRest),
      b("speed_from_positions", &O::speed_from_positions, kRest),
      d("lane_match_max_distance_m", &O::lane_match_max_distance_m, kMap),
      d("lane_match_max_heading_rad", &O::lane_match_max_heading_rad, kMap),
      d("section_half_width_m", &O::section_half_width_m, kMap),
      d("lane_dedupe_m", &O::lane_dedupe_m, kMap),
      d("max_lane_gap_m", &O::max_lane_gap_m, kMap),
      d("max_median_width_m", &O::max_median_width_m, kMap),
      d("junction_link_m", &O::junction_link_m, kMap),
      d("arm_touch_m", &O::arm_touch_m, kMap),
      d("corridor_half_width_m", &O::corridor_half_width_m, kMap),
  };
  return kFields;
}

const CodeOptionField* find_code_option(const std::string& name) {
  for (const CodeOptionField& f : code_option_fields()) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

std::vector<std::string> code_option_names() {
  std::vector<std::string> names;
  for (const CodeOptionField& f : code_option_fields()) names.emplace_back(f.name);
  return names;
}

const char* expected_text(CodeOptionType type) {
  switch (type) {
    case CodeOptionType::kDouble:
      return "a number";
    case CodeOptionType::kInt:
      return "an integer";
    case CodeOptionType::kBool:
      return "a boolean (true/false)";
  }
  return "?";
}

std::string code_option_value(const CodeOptions& options, const std::string& name) {
  const CodeOptionField& f = known(name, "code_option_value");
  switch (f.type) {
    case CodeOptionType::kDouble:
      return double_text(options.*(f.double_member));
    case CodeOptionType::kInt:
      return std::to_string(options.*(f.int_member));
    case CodeOptionType::kBool:
      return options.*(f.bool_member) ? "true" : "false";
  }
  return "";
}

bool try_set_code_option(CodeOptions* options, const CodeOptionField& f, const std::string& text) {
  switch (f.type) {
    case CodeOptionType::kDouble:
      return parse_double_text(text, &(options->*(f.double_member)));
    case CodeOptionType::kInt:
      return parse_int_text(text, &(options->*(f.int_member)));
    case CodeOptionType::kBool:
      return parse_bool_text(text, &(options->*(f.bool_member)));
  }
  return false;
}

void set_code_option(CodeOptions* options, const std::string& name, const std::string& text, const std::string& where) {
  const CodeOptionField& f = known(name, where);
  ITRAJ_CHECK(try_set_code_option(options, f, text), "%s: %s: expected %s, found '%s'", where.c_str(), name.c_str(),
              expected_text(f.type), text.c_str());
}

std::vector<std::string> differing_code_options(const CodeOptions& a, const CodeOptions& b) {
  std::vector<std::string> out;
  for (const CodeOptionField& f : code_option_fields()) {
    bool same = false;
    switch (f.type) {
      case CodeOptionType::kDouble:
        same = a.*(f.double_member) == b.*(f.double_member);
        break;
      case CodeOptionType::kInt:
        same = a.*(f.int_member) == b.*(f.int_member);
        break;
      case CodeOptionType::kBool:
        same = a.*(f.bool_member) == b.*(f.bool_member);
        break;
    }
    if (!same) out.emplace_back(f.name);
  }
  return out;
}

bool same_code_options(const CodeOptions& a, const CodeOptions& b) { return differing_code_options(a, b).empty(); }

// ---- Scalar text forms ----------------------------------------------------------------------

bool parse_double_text(const std::string& text, double* out) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return false;
  // strtod also reads hex floats; a config value is a decimal number.
  if (text.find_first_of("xX") != std::string::npos) return false;
  const char* s = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  // Overflow gives +-HUGE_VAL (infinite); underflow to a denormal or zero is fine.
  if (end != s + text.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool parse_int_text(const std::string& text, int* out) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return false;
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (end != s + text.size() || errno == ERANGE || v < INT_MIN || v > INT_MAX) return false;
  *out = static_cast<int>(v);
  return true;
}

bool parse_bool_text(const std::string& text, bool* out) {
  // YAML's spellings in lower, Capitalised or UPPER case ("true", "True", "TRUE").
  static const char* const kTrue[] = {"true", "True", "TRUE", "yes", "Yes", "YES", "on", "On", "ON"};
  static const char* const kFalse[] = {"false", "False", "FALSE", "no", "No", "NO", "off", "Off", "OFF"};
  for (const char* t : kTrue) {
    if (text == t) {
      *out = true;
      return true;
    }
  }
  for (const char* f : kFalse) {
    if (text == f) {
      *out = false;
      return true;
    }
  }
  return false;
}

std::string double_text(double value) {
  char buf[40];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  // Always a '.' in the mantissa ("15.0", "1.0e-08"), so that YAML 1.1 readers (PyYAML) read a
  // float, not an integer or a string.
  std::string s = buf;
  if (s.find('.') == std::string::npos && std::isfinite(value)) {
    const size_t e = s.find('e');
    s.insert(e == std::string::npos ? s.size() : e, ".0");
  }
  return s;
}

}  // namespace itraj::codes
