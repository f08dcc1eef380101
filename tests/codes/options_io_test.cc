// The CodeOptions table (codes/options_io.h): it covers every field, every field round-trips
// through its text exactly, and bad text or an unknown name is an error that says what and where.
#include "interacttraj/codes/options_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <set>
#include <utility>

#include "interacttraj/core/error.h"

namespace itraj::codes {
namespace {

// The number of fields of an aggregate: the most initialisers T{...} accepts from a value that
// converts to anything.
struct AnyField {
  template <class T>
  operator T() const;  // never defined: only used in unevaluated contexts
};
template <class T, class... A>
constexpr auto braces_ok(int) -> decltype(T{std::declval<A>()...}, true) {
  return true;
}
template <class T, class... A>
constexpr bool braces_ok(...) {
  return false;
}
template <class T, class... A>
constexpr size_t field_count() {
  if constexpr (braces_ok<T, A..., AnyField>(0)) {
    return field_count<T, A..., AnyField>();
  } else {
    return sizeof...(A);
  }
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// A value of the field's type that differs from the default and passes validate().
std::string other_value(const CodeOptionField& f, const CodeOptions& o) {
  switch (f.type) {
    case CodeOptionType::kDouble:
      return double_text(o.*(f.double_member) * 1.1 + 0.123456789012345);
    case CodeOptionType::kInt:
      return std::to_string(o.*(f.int_member) + 2);
    case CodeOptionType::kBool:
      return o.*(f.bool_member) ? "false" : "true";
  }
  return "";
}

}  // namespace

TEST(CodeOptionsTable, CoversEveryFieldOfTheStructOnce) {
  // A field added to CodeOptions must be added to the table in options_io.cc.
  EXPECT_EQ(code_option_fields().size(), field_count<CodeOptions>());
  std::set<std::string> names;
  std::set<const void*> members;
  CodeOptions o;
  for (const CodeOptionField& f : code_option_fields()) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name;
    const int set_members = (f.double_member != nullptr) + (f.int_member != nullptr) + (f.bool_member != nullptr);
    EXPECT_EQ(set_members, 1) << f.name;
    const void* addr = f.type == CodeOptionType::kDouble ? static_cast<const void*>(&(o.*(f.double_member)))
                       : f.type == CodeOptionType::kInt  ? static_cast<const void*>(&(o.*(f.int_member)))
                                                         : static_cast<const void*>(&(o.*(f.bool_member)));
    EXPECT_TRUE(members.insert(addr).second) << f.name << " points at a field another entry points at";
    EXPECT_EQ(find_code_option(f.name), &f);
  }
  EXPECT_EQ(find_code_option("nope"), nullptr);
  EXPECT_EQ(code_option_names().size(), code_option_fields().size());
  EXPECT_EQ(code_option_names().front(), "vehicle_distance_gap_m");
  EXPECT_EQ(find_code_option("speed_from_positions")->type, CodeOptionType::kBool);
  EXPECT_EQ(find_code_option("num_regions")->type, CodeOptionType::kInt);
}

TEST(CodeOptionsTable, MapCodeFieldsAreTheOnesTheMapLibraryIndexRecords) {
  // mapgen/library.cc writes exactly these keys into index.json (docs/maps.md); changing the set
  // changes the library format.
  const std::set<std::string> expected = {"lane_width_m",
                                          "intersection_distance_gap_m",
                                          "distance_range_m",
                                          "lane_match_max_distance_m",
                                          "lane_match_max_heading_rad",
                                          "section_half_width_m",
                                          "lane_dedupe_m",
                                          "max_lane_gap_m",
                                          "max_median_width_m",
                                          "junction_link_m",
                                          "arm_touch_m",
                                          "corridor_half_width_m",
                                          "max_lane_count"};
  std::set<std::string> got;
  for (const CodeOptionField& f : code_option_fields())
    if (f.map_code) got.insert(f.name);
  EXPECT_EQ(got, expected);
}

TEST(CodeOptionsTable, EveryFieldRoundTripsThroughItsTextExactly) {
  const CodeOptions defaults;
  CodeOptions changed;
  for (const CodeOptionField& f : code_option_fields()) {
    set_code_option(&changed, f.name, other_value(f, defaults), "test");
  }
  changed.validate();
  EXPECT_EQ(differing_code_options(defaults, changed).size(), code_option_fields().size());
  EXPECT_FALSE(same_code_options(defaults, changed));

  const std::pair<CodeOptions, CodeOptions> cases[] = {{defaults, changed}, {changed, defaults}};
  for (const auto& [source, start] : cases) {
    CodeOptions copy = start;  // every field differs from source's
    for (const std::string& name : code_option_names())
      set_code_option(&copy, name, code_option_value(source, name), "test");
    EXPECT_TRUE(same_code_options(copy, source)) << ::testing::PrintToString(differing_code_options(copy, source));
    for (const CodeOptionField& f : code_option_fields()) {
      if (f.type == CodeOptionType::kDouble) {  // bit for bit, pi/6 included
        const double a = copy.*(f.double_member), b = source.*(f.double_member);
        EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << f.name;
      }
    }
  }
  EXPECT_EQ(code_option_value(defaults, "vehicle_distance_gap_m"), "15.0");
  EXPECT_EQ(code_option_value(defaults, "num_regions"), "6");
  EXPECT_EQ(code_option_value(defaults, "speed_from_positions"), "false");
  EXPECT_EQ(code_option_value(defaults, "turn_min_heading_change_rad"), double_text(geometry::kPi / 6.0));
  EXPECT_EQ(std::strtod(code_option_value(defaults, "turn_min_heading_change_rad").c_str(), nullptr),
            geometry::kPi / 6.0);
}

TEST(CodeOptionsTable, WrongTypeNamesWhereNameExpectedAndFound) {
  CodeOptions o;
  const std::string e1 = error_of([&] { set_code_option(&o, "num_regions", "6.5", "cfg.yaml:7"); });
  EXPECT_EQ(e1, "cfg.yaml:7: num_regions: expected an integer, found '6.5'");
  const std::string e2 = error_of([&] { set_code_option(&o, "speed_gap_mps", "fast", "cfg.yaml:8"); });
  EXPECT_EQ(e2, "cfg.yaml:8: speed_gap_mps: expected a number, found 'fast'");
  const std::string e3 = error_of([&] { set_code_option(&o, "speed_from_positions", "maybe", "x"); });
  EXPECT_NE(e3.find("expected a boolean"), std::string::npos) << e3;
  EXPECT_NE(e3.find("'maybe'"), std::string::npos) << e3;
  EXPECT_TRUE(same_code_options(o, CodeOptions{}));  // nothing was changed by the failed calls
}

TEST(CodeOptionsTable, UnknownNameListsTheKnownOnes) {
  CodeOptions o;
  const std::string e = error_of([&] { set_code_option(&o, "speed_gap", "2", "cfg.yaml:3"); });
  EXPECT_NE(e.find("cfg.yaml:3: unknown code option 'speed_gap'"), std::string::npos) << e;
  for (const std::string& n : code_option_names()) EXPECT_NE(e.find(n), std::string::npos) << n;
  EXPECT_NE(error_of([&] { (void)code_option_value(o, "nope"); }).find("unknown code option 'nope'"),
            std::string::npos);
}

TEST(CodeOptionsTable, ScalarTextFormsAreStrict) {
  double d = 0;
  EXPECT_TRUE(parse_double_text("1e-3", &d));
  EXPECT_EQ(d, 1e-3);
  EXPECT_TRUE(parse_double_text("-2.5", &d));
  EXPECT_EQ(d, -2.5);
  EXPECT_TRUE(parse_double_text("15", &d));
  for (const char* bad : {"", " 1", "1 ", "fast", "1.5m", "0x10", "inf", "nan", ".inf", "1e999"})
    EXPECT_FALSE(parse_double_text(bad, &d)) << bad;
  int i = 0;
  EXPECT_TRUE(parse_int_text("-1", &i));
  EXPECT_EQ(i, -1);
  for (const char* bad : {"", "1.0", "1e3", "99999999999", "6 ", "six"}) EXPECT_FALSE(parse_int_text(bad, &i)) << bad;
  bool b = false;
  EXPECT_TRUE(parse_bool_text("true", &b));
  EXPECT_TRUE(b);
  EXPECT_TRUE(parse_bool_text("Off", &b));
  EXPECT_FALSE(b);
  for (const char* bad : {"", "1", "tRUE", "maybe"}) EXPECT_FALSE(parse_bool_text(bad, &b)) << bad;

  EXPECT_EQ(double_text(15.0), "15.0");
  EXPECT_EQ(double_text(0.1), "0.1");
  EXPECT_EQ(double_text(3e-4), "0.0003");
  EXPECT_EQ(double_text(1e-8), "1.0e-08");
  EXPECT_EQ(double_text(-2e30), "-2.0e+30");
  EXPECT_EQ(double_text(geometry::kPi / 6.0), "0.5235987755982988");
  for (double v : {0.1 + 0.2, geometry::kPi / 12.0, 1e-300, -123456.789, 5e-324}) {
    double back = 0;
    ASSERT_TRUE(parse_double_text(double_text(v), &back)) << double_text(v);
    EXPECT_EQ(back, v) << double_text(v);
  }
}

}  // namespace itraj::codes
