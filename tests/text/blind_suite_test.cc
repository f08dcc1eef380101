// The blind-suite checker (text/blind_suite.h): for each predicate kind and value form, one
// predicate that must pass and one that must fail on hand-made codes; malformed predicates throw;
// the suite file loads and its runner reports.
#include "interacttraj/text/blind_suite.h"

#include <gtest/gtest.h>

#include "interacttraj/core/error.h"
#include "test_util/paths.h"

using namespace itraj;

namespace {

/// The ego (straight, 4 -> 4) and V2: front left (5), opposite (1), left lane change (4), speeds 2
/// -> 0, ending back (3). Map [2, 1, 1, 0, 2, 1].
codes::SceneCodes sample() {
  codes::SceneCodes c;
  c.map.same_direction_lanes = 2;
  c.map.opposite_lanes = 1;
  c.map.perpendicular_up_lanes = 1;
  c.map.perpendicular_down_lanes = 0;
  c.map.intersection_distance = 2;
  c.map.ego_lane = 1;
  codes::VehicleCode ego;
  ego.region = -1;
  ego.speed = {4, 4, 4, 4, 4, 4};
  ego.type = 1;
  codes::VehicleCode v;
  v.region = 5;
  v.distance = 1;
  v.direction = 1;
  v.speed = {2, 2, 1, 1, 0, 0};
  v.type = 4;
  c.vehicles = {ego, v};
  codes::InteractionCode i0, i1;
  i1.distance = {1, 1, 0, 0, 0};
  i1.region = {5, 5, 4, 3, 3};
  c.interactions = {i0, i1};
  return c;
}

bool passes(const std::string& p) { return text::check_predicate(p, sample()).pass; }

}  // namespace

TEST(BlindChecker, NumVehicles) {
  EXPECT_TRUE(passes(R"({"num_vehicles": 2})"));
  EXPECT_FALSE(passes(R"({"num_vehicles": 3})"));
  EXPECT_TRUE(passes(R"({"num_vehicles": {"min": 2, "max": 32}})"));
  EXPECT_FALSE(passes(R"({"num_vehicles": {"min": 3}})"));
  EXPECT_TRUE(passes(R"({"num_vehicles": [1, 2]})"));
  EXPECT_FALSE(passes(R"({"num_vehicles": [1, 3]})"));
}

TEST(BlindChecker, Ego) {
  EXPECT_TRUE(passes(R"({"ego": {"type": 1, "initial_speed_bin": 4, "speed_trend": "constant"}})"));
  EXPECT_FALSE(passes(R"({"ego": {"type": 4}})"));
  EXPECT_FALSE(passes(R"({"ego": {"stopped_at_end": true}})"));
  const auto r = text::check_predicate(R"({"ego": {"type": [2, 3]}})", sample());
  EXPECT_FALSE(r.pass);
  EXPECT_NE(r.detail.find("type 1"), std::string::npos) << r.detail;
}

TEST(BlindChecker, ExistsLooksAtOtherRowsOnly) {
  EXPECT_TRUE(passes(R"({"exists": {"type": 4, "direction": 1, "start_region": [4, 5], "final_region": 3}})"));
  EXPECT_TRUE(
      passes(R"({"exists": {"speed_trend": "decreasing", "stopped_at_end": true, "final_speed_bin": {"max": 0}}})"));
  EXPECT_FALSE(passes(R"({"exists": {"type": 1}})"));  // only the ego is straight
  const auto r = text::check_predicate(R"({"exists": {"type": 4, "direction": 0}})", sample());
  EXPECT_FALSE(r.pass);
  EXPECT_NE(r.detail.find("closest V2: direction 1"), std::string::npos) << r.detail;
}

TEST(BlindChecker, Count) {
  EXPECT_TRUE(passes(R"({"count": {"where": {"direction": 1}, "min": 1, "max": 1}})"));
  EXPECT_FALSE(passes(R"({"count": {"where": {"direction": 1}, "min": 2}})"));
  EXPECT_TRUE(passes(R"({"count": {"where": {"direction": 0}, "max": 0}})"));
  EXPECT_FALSE(passes(R"({"count": {"where": {"initial_speed_bin": 2}, "max": 0}})"));
}

TEST(BlindChecker, Map) {
  EXPECT_TRUE(passes(R"({"map": {"same_direction_lanes": 2, "opposite_lanes": {"min": 1}, "ego_lane_from_right": 1,
                                 "has_intersection": true, "intersection_distance": [2, 3],
                                 "perpendicular_up_lanes": 1, "perpendicular_down_lanes": 0}})"));
  EXPECT_FALSE(passes(R"({"map": {"has_intersection": false}})"));
  const auto r = text::check_predicate(R"({"map": {"ego_lane_from_right": 2, "same_direction_lanes": 2}})", sample());
  EXPECT_FALSE(r.pass);
  EXPECT_EQ(r.detail, "Map: ego_lane_from_right 1");
}

TEST(BlindChecker, MalformedPredicatesThrow) {
  EXPECT_THROW(passes(R"({"exists": {"colour": 1}})"), Error);
  EXPECT_THROW(passes(R"({"map": {"lanes": 2}})"), Error);
  EXPECT_THROW(passes(R"({"vehicles": 2})"), Error);
  EXPECT_THROW(passes(R"({"count": {"min": 1}})"), Error);
  EXPECT_THROW(passes(R"({"ego": {"type": "straight"}})"), Error);
  EXPECT_THROW(passes("not json"), Error);
}

TEST(BlindSuite, TheLaterSetsLoadWithTheirSizes) {
  // Every predicate of sets 2 to 12 passes the loader's checks (keys, value ranges), so a typo in
  // a set cannot silently turn a predicate off; the issue asks for at least 100 cases each.
  const auto two = text::load_blind_suite(test::source_dir() + "/tests/text/blind/set2.json");
  const auto three = text::load_blind_suite(test::source_dir() + "/tests/text/blind/set3.json");
  const auto four = text::load_blind_suite(test::source_dir() + "/tests/text/blind/set4.json");
  const auto five = text::load_blind_suite(test::source_dir() + "/tests/text/blind/set5.json");
  const auto six = text::load_blind_suite(test::source_dir() + "/tests/text/blind/set6.json");
  const auto seven = text::load_blind_suite(test::source_dir() + "/tests/text/blind/set7.json");
  const auto eight = text::load_blind_suite(test::source_dir() + "/tests/text/blind/set8.json");
  const auto nine = text::load_blind_suite(test::source_dir() + "/tests/text/blind/set9.json");
  const auto ten = text::load_blind_suite(test::source_dir() + "/tests/text/blind/set10.json");
  const auto eleven = text::load_blind_suite(test::source_dir() + "/tests/text/blind/set11.json");
  const auto twelve = text::load_blind_suite(test::source_dir() + "/tests/text/blind/set12.json");
  EXPECT_EQ(two.size(), 137u);
  EXPECT_EQ(three.size(), 119u);
  EXPECT_EQ(four.size(), 135u);
  EXPECT_EQ(five.size(), 136u);
  EXPECT_EQ(six.size(), 135u);
  EXPECT_EQ(seven.size(), 135u);
  EXPECT_EQ(eight.size(), 135u);
  EXPECT_EQ(nine.size(), 150u);
  EXPECT_EQ(ten.size(), 150u);
  EXPECT_EQ(eleven.size(), 150u);
  EXPECT_EQ(twelve.size(), 150u);
}

TEST(BlindSuite, SetOneLoadsAndTheRunnerReports) {
  const auto cases = text::load_blind_suite(test::source_dir() + "/tests/text/blind/set1.json");
  ASSERT_GE(cases.size(), 150u);
  const std::vector<text::BlindCase> two(cases.begin(), cases.begin() + 2);
  const auto results = text::run_blind_suite(two, 1);
  ASSERT_EQ(results.size(), 2u);
  const std::string report = text::blind_report(results, 1);
  EXPECT_NE(report.find("| lane_change |"), std::string::npos) << report;
  EXPECT_NE(report.find("cases pass"), std::string::npos) << report;
}
