// The validator: every violation of the prompt's rules, each with its row/dim and rule id.
#include "interacttraj/codes/validate.h"

#include <gtest/gtest.h>

#include <algorithm>

using namespace itraj;
using namespace itraj::codes;

namespace {

SceneCodes valid_codes() {
  // Ego in lane 1 of 2, an intersection 15-30 m ahead with 1 + 1 crossing lanes; the ego turns
  // right, V2 (front left, same direction) changes lanes to the right, V3 stops.
  SceneCodes c;
  c.map = MapCode::from_array({2, 1, 1, 1, 1, 1});
  c.vehicles.push_back(VehicleCode::from_array({-1, 0, 0, 4, 3, 2, 2, 3, 3, 3}));
  c.vehicles.push_back(VehicleCode::from_array({5, 0, 0, 4, 4, 4, 4, 4, 4, 5}));
  c.vehicles.push_back(VehicleCode::from_array({0, 1, 1, 0, 0, 0, 0, 0, 0, 0}));
  c.interactions.push_back(InteractionCode{});
  c.interactions.push_back(InteractionCode::from_array({0, 0, 0, 0, 0, 5, 5, 0, 0, 0}));
  c.interactions.push_back(InteractionCode::from_array({1, 1, 0, 0, 0, 0, 0, 0, 5, 4}));
  return c;
}

std::vector<std::string> rules_of(const std::vector<Violation>& v) {
  std::vector<std::string> r;
  for (const auto& x : v) r.push_back(x.where + " " + x.rule);
  return r;
}

}  // namespace

TEST(Validate, CleanCodesHaveNoViolations) { EXPECT_TRUE(validate_codes(valid_codes()).empty()); }

TEST(Validate, ReportsEveryViolationNotJustTheFirst) {
  SceneCodes c = valid_codes();
  c.map.intersection_distance = -1;  // no intersection: the ego's right turn is now illegal
  c.map.perpendicular_up_lanes = c.map.perpendicular_down_lanes = 0;
  c.vehicles[0].type = static_cast<int>(TrajectoryType::kLeftLaneChange);  // replaced: ego LC left...
  c.map.ego_lane = 2;                                                      // ...from the leftmost lane
  c.vehicles[1].type = static_cast<int>(TrajectoryType::kLeftTurn);        // V2 turns without intersection
  c.vehicles[2].speed[4] = 3;                                              // V3 stops at speed bin 3
  c.vehicles[2].direction = 2;                                             // V3 perpendicular, no intersection
  c.interactions[0].distance[2] = 1;                                       // I1 not all zero
  c.interactions.pop_back();                                               // one row short
  c.interactions.push_back(InteractionCode::from_array({1, 1, 0, 0, 0, 0, 0, 0, 5, 4}));
  c.interactions.push_back(InteractionCode{});  // one row too many
  const auto v = validate_codes(c);
  const std::vector<std::string> expected = {
      "codes interaction_count", "V1[9] lane_change_left_from_leftmost_lane", "V2[9] turn_needs_intersection",
      "V3[7] stop_speed",        "V3[2] perpendicular_needs_intersection",    "I1[2] interaction_ego_row",
  };
  EXPECT_EQ(rules_of(v), expected);
  for (const auto& x : v) EXPECT_FALSE(x.message.empty());
}

TEST(Validate, InteractionStartMustMatchTheVehicleRow) {
  // I3 starts in V3's region (0) at V3's distance (1) in valid_codes(); move each in turn.
  SceneCodes c = valid_codes();
  c.interactions[2].region[0] = 3;
  EXPECT_EQ(rules_of(validate_codes(c)), (std::vector<std::string>{"I3[5] interaction_start_matches_vehicle"}));
  c = valid_codes();
  c.interactions[2].distance[0] = 2;
  EXPECT_EQ(rules_of(validate_codes(c)), (std::vector<std::string>{"I3[0] interaction_start_matches_vehicle"}));
  // With unequal bin widths the distance bins are not comparable: only the region is checked.
  CodeOptions other;
  other.interaction_distance_gap_m = 10.0;
  EXPECT_TRUE(validate_codes(c, other).empty());
  c.interactions[2].region[0] = 4;
  EXPECT_EQ(rules_of(validate_codes(c, other)), (std::vector<std::string>{"I3[5] interaction_start_matches_vehicle"}));
  // A missing start sample (both halves) is not compared.
  c = valid_codes();
  c.interactions[2].region[0] = kMissing;
  c.interactions[2].distance[0] = kMissing;
  EXPECT_TRUE(validate_codes(c).empty());
}

TEST(Validate, LaneChangeRules) {
  SceneCodes c = valid_codes();
  c.vehicles[0].type = static_cast<int>(TrajectoryType::kRightLaneChange);  // ego in lane 1: rightmost
  EXPECT_EQ(rules_of(validate_codes(c)), (std::vector<std::string>{"V1[9] lane_change_right_from_rightmost_lane"}));
  c.map.same_direction_lanes = 1;  // one lane: no lane change at all for same-direction vehicles
  c.map.ego_lane = 1;
  EXPECT_EQ(rules_of(validate_codes(c)),
            (std::vector<std::string>{"V1[9] lane_change_right_from_rightmost_lane", "V1[9] lane_change_single_lane",
                                      "V2[9] lane_change_single_lane"}));
}

TEST(Validate, EgoRowAndMapConventions) {
  SceneCodes c = valid_codes();
  c.vehicles[0].region = 2;
  c.vehicles[0].distance = 1;
  c.vehicles[1].region = -1;  // (I2's start is then not compared: V2 has no region)
  c.map.ego_lane = 3;         // only 2 same-direction lanes
  c.map.opposite_lanes = 0;
  c.vehicles[2].direction = 1;  // opposite needs an opposite lane
  const auto v = validate_codes(c);
  EXPECT_EQ(rules_of(v), (std::vector<std::string>{"Map[5] map_ego_lane", "V1[0] ego_row", "V1[1] ego_row",
                                                   "V2[0] other_row_region", "V3[2] opposite_needs_opposite_lane"}));
}

TEST(Validate, NoIntersectionMeansNoCrossingLanes) {
  // Map[4] = -1 (no intersection ahead) with 1 + 1 crossing lanes left in dims 2, 3: the
  // sentinel table says those are 0 then. The ego's right turn (V1[9] = 3) and nothing else
  // breaks the intersection rules, so it is the only other violation.
  SceneCodes c = valid_codes();
  c.map.intersection_distance = -1;
  EXPECT_EQ(rules_of(validate_codes(c)),
            (std::vector<std::string>{"Map[2] map_no_intersection_lanes", "V1[9] turn_needs_intersection"}));
  c.map.perpendicular_up_lanes = 0;  // only the down lanes left: named at Map[3]
  EXPECT_EQ(rules_of(validate_codes(c)),
            (std::vector<std::string>{"Map[3] map_no_intersection_lanes", "V1[9] turn_needs_intersection"}));
}

TEST(Validate, RangesAndMissingSamples) {
  SceneCodes c = valid_codes();
  c.vehicles[1].speed[2] = 12;
  c.vehicles[1].speed[3] = -1;
  c.interactions[1].distance[3] = -1;  // missing in one half only
  c.map.same_direction_lanes = 0;
  c.map.ego_lane = 1;
  EXPECT_EQ(rules_of(validate_codes(c)),
            (std::vector<std::string>{"Map[0] map_same_direction_lane", "Map[5] map_ego_lane", "V2[5] value_range",
                                      "I2[3] interaction_missing_pair"}));
  // With missing samples forbidden, the -1s are range violations too.
  const auto strict = rules_of(validate_codes(c, CodeOptions{}, false));
  EXPECT_NE(std::find(strict.begin(), strict.end(), "V2[6] value_range"), strict.end());
  EXPECT_NE(std::find(strict.begin(), strict.end(), "I2[3] value_range"), strict.end());
}

TEST(Validate, EmptyAndOversizedAnswers) {
  SceneCodes c;
  EXPECT_EQ(rules_of(validate_codes(c)), (std::vector<std::string>{"codes vehicle_count"}));
  CodeOptions o;
  o.max_vehicles = 2;
  EXPECT_EQ(rules_of(validate_codes(valid_codes(), o)), (std::vector<std::string>{"codes vehicle_count"}));
  EXPECT_EQ(validation_rules().size(), 19u);
}
