// docs/codes.md states CodeOptions' defaults in prose and tables; they must be the code's.
// Every "`option` [value unit]", "`option` = value unit" and table row "| `option` | value unit |"
// in the file is checked, and an option name the test does not know fails (add it below).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "interacttraj/codes/code_book.h"
#include "test_util/paths.h"

namespace itraj::codes {
namespace {

constexpr double kPi = 3.14159265358979323846;

// name -> default value in the unit the docs use (m, m/s, s; angles in degrees).
std::map<std::string, double> defaults_in_doc_units() {
  const CodeOptions o;
  const double deg = 180.0 / kPi;
  return {
      {"vehicle_distance_gap_m", o.vehicle_distance_gap_m},
      {"interaction_distance_gap_m", o.interaction_distance_gap_m},
      {"intersection_distance_gap_m", o.intersection_distance_gap_m},
      {"distance_range_m", o.distance_range_m},
      {"speed_gap_mps", o.speed_gap_mps},
      {"speed_range_mps", o.speed_range_mps},
      {"sample_interval_s", o.sample_interval_s},
      {"num_regions", static_cast<double>(o.num_regions)},
      {"max_vehicles", static_cast<double>(o.max_vehicles)},
      {"max_lane_count", static_cast<double>(o.max_lane_count)},
      {"stop_max_displacement_m", o.stop_max_displacement_m},
      {"stop_max_speed_change_mps", o.stop_max_speed_change_mps},
      {"lane_width_m", o.lane_width_m},
      {"turn_min_heading_change_rad", o.turn_min_heading_change_rad * deg},
      {"turn_min_lateral_lane_widths", o.turn_min_lateral_lane_widths},
      {"lane_change_max_heading_change_rad", o.lane_change_max_heading_change_rad * deg},
      {"lane_change_min_lateral_lane_widths", o.lane_change_min_lateral_lane_widths},
      {"lane_match_max_distance_m", o.lane_match_max_distance_m},
      {"lane_match_max_heading_rad", o.lane_match_max_heading_rad * deg},
      {"section_half_width_m", o.section_half_width_m},
      {"lane_dedupe_m", o.lane_dedupe_m},
      {"max_lane_gap_m", o.max_lane_gap_m},
      {"max_median_width_m", o.max_median_width_m},
      {"junction_link_m", o.junction_link_m},
      {"arm_touch_m", o.arm_touch_m},
      {"corridor_half_width_m", o.corridor_half_width_m},
  };
}

}  // namespace

TEST(DocsDefaults, CodesMdStatesTheCodeOptionsDefaults) {
  std::ifstream in(test::source_dir() + "/docs/codes.md");
  ASSERT_TRUE(in) << "docs/codes.md";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const auto known = defaults_in_doc_units();
  // `name` [3 m] | `name` [45°] | `name` = 3.5 m | `name` | 15 m |  (a number right after the name)
  const std::regex pattern(R"(`([a-z_]+)`(?: \[| = | \| )([0-9]+(?:\.[0-9]+)?) ?(m/s|m|s|°)?)");
  int checked = 0;
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), pattern); it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1];
    if (name.find('_') == std::string::npos || (*it)[3].length() == 0) continue;  // not an option
    const auto k = known.find(name);
    if (k == known.end()) {
      // Rule names and figures in tables ("| `rule` | 3,009 |") have no unit; options do.
      ADD_FAILURE() << "docs/codes.md names `" << name << "` with a value, but this test does not know it";
      continue;
    }
    const double stated = std::stod((*it)[2]);
    EXPECT_NEAR(stated, k->second, 1e-9 + 1e-6 * std::fabs(k->second))
        << "docs/codes.md: `" << name << "` is stated as " << (*it)[0] << ", the code's default is " << k->second;
    ++checked;
  }
  // The bins table, the map-code parameters and l_w at least (12 places today).
  EXPECT_GE(checked, 12);
}

}  // namespace itraj::codes
