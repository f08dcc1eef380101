// One test per kind of description the blind set 1 showed the interpreter missing (issue 14),
// each with sentences of its own (not the blind set's), checked with the blind-suite predicates
// under seeds 0-4; and the "impossible request" reports.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "interacttraj/text/blind_suite.h"
#include "interacttraj/text/interpreter.h"
#include "phrasing_check.h"

using namespace itraj;
using itraj::test::expect_all;
using itraj::test::Want;

namespace {

bool has_rule(const text::InterpretResult& r, const std::string& rule) {
  for (const auto& v : r.impossible) {
    if (v.rule == rule) return true;
  }
  return false;
}

}  // namespace

TEST(Categories, LaneChangesStatedOutright) {
  expect_all({
      {"We shift one lane over to the left.", {R"({"ego": {"type": 4}})"}},
      {"The ego changes one lane to the right on a road with three lanes in our direction.",
       {R"({"ego": {"type": 5}})", R"({"map": {"same_direction_lanes": 3}})"}},
      {"I steer right into the exit lane.", {R"({"ego": {"type": 5}})"}},
      {"The ego makes a late lane change to the left.", {R"({"ego": {"type": 4}})"}},
      {"We pull out into the left-hand lane.", {R"({"ego": {"type": 4}})"}},
      {"A van on our left moves into our lane.", {R"({"exists": {"type": 5, "final_region": [0, 4, 5]}})"}},
      {"The ego moves from lane 1 to lane 2 on a three-lane one-way road.",
       {R"({"ego": {"type": 4}})", R"({"map": {"ego_lane_from_right": 1}})"}},
  });
}

TEST(Categories, RampMerges) {
  expect_all({
      {"A lorry coming down the slip road merges into our lane in front of us.",
       {R"({"exists": {"type": 4, "direction": 0, "final_region": [0, 1]}})"}},
      {"We join the freeway from the on-ramp.", {R"({"ego": {"type": 4}})"}},
      {"A van from the left lane merges into the gap behind us.",
       {R"({"exists": {"type": 5, "start_region": [3, 4], "final_region": [3, 4]}})"}},
  });
}

TEST(Categories, CountsStatedUpFrontWithAndWithoutTheEgo) {
  expect_all({
      {"Five cars, including ours, wait at the light.", {R"({"num_vehicles": 5})"}},
      {"There are two other vehicles near us.", {R"({"num_vehicles": 3})"}},
      {"Three vehicles: the ego, a van and a truck.", {R"({"num_vehicles": 3})"}},
      {"Apart from us there are two buses and a van.", {R"({"num_vehicles": 4})"}},
      {"Four cars besides ours drive along the road.", {R"({"num_vehicles": 5})"}},
      {"The scenario contains four vehicles.", {R"({"num_vehicles": 4})"}},
      {"We brake. There are no other cars on the road.", {R"({"num_vehicles": 1})"}},
  });
}

TEST(Categories, Groups) {
  expect_all({
      {"Two vans and a bus ahead of us all slow down.",
       {R"({"count": {"where": {"start_region": [0, 1, 5], "speed_trend": "decreasing"}, "min": 3}})"}},
      {"A queue of four cars waits ahead of us.",
       {R"({"count": {"where": {"type": 0, "start_region": [0, 1, 5]}, "min": 4}})"}},
      {"Two trucks cross the junction ahead, one from each side.",
       {R"({"exists": {"direction": 2}})", R"({"exists": {"direction": 3}})"}},
      {"The van on our left and the bus behind us both stop.", {R"({"count": {"where": {"type": 0}, "min": 2}})"}},
      {"We are flanked by two vans, one on each side.",
       {R"({"exists": {"start_region": [1, 2]}})", R"({"exists": {"start_region": [4, 5]}})"}},
  });
}

TEST(Categories, CrossingVehiclesDirection) {
  expect_all({
      {"We yield to a truck coming from the left at the crossroads.",
       {R"({"exists": {"direction": 3, "start_region": [0, 5]}})"}},
      {"A bus approaching from the right enters the intersection ahead of us.", {R"({"exists": {"direction": 2}})"}},
      {"A taxi cuts across our path from the left.", {R"({"exists": {"direction": 3}})"}},
      {"A car in the side road on the left waits.", {R"({"exists": {"direction": 3, "type": 0}})"}},
      {"From the right, a van turns right in front of us.", {R"({"exists": {"direction": 2, "type": 3}})"}},
  });
}

TEST(Categories, StartsFromAStandstill) {
  expect_all({
      {"The ego sets off from a standstill.", {R"({"ego": {"initial_speed_bin": 0, "speed_trend": "increasing"}})"}},
      {"The truck ahead of us pulls away.", {R"({"exists": {"initial_speed_bin": 0, "speed_trend": "increasing"}})"}},
      {"We wait at the junction, then turn left.", {R"({"ego": {"type": 2, "initial_speed_bin": 0}})"}},
      {"The bus in front pulls away and we follow it.",
       {R"({"ego": {"initial_speed_bin": 0, "speed_trend": "increasing"}})"}},
  });
}

TEST(Categories, SpeedsInUnitsAndWords) {
  expect_all({
      {"We're doing 36 km/h.", {R"({"ego": {"initial_speed_bin": 4}})"}},
      {"I'm driving at 20 mph behind a bus.", {R"({"ego": {"initial_speed_bin": 3}})"}},
      {"A truck ahead moves at a walking pace.", {R"({"exists": {"initial_speed_bin": 0}})"}},
      {"We cruise at motorway speed.", {R"({"ego": {"initial_speed_bin": 8}})"}},
      {"The van ahead is doing 9 m/s and we match its speed.", {R"({"ego": {"initial_speed_bin": 3}})"}},
      {"The car in front of us barely moves.", {R"({"exists": {"initial_speed_bin": 0}})"}},
  });
}

TEST(Categories, NumbersInWords) {
  expect_all({
      {"Our car drives at fifty km/h.", {R"({"ego": {"initial_speed_bin": 5}})"}},
      {"Three cars wait ahead of us.", {R"({"num_vehicles": 4})"}},
      {"We're in lane two counting from the left on a road with four lanes in our direction.",
       {R"({"map": {"same_direction_lanes": 4, "ego_lane_from_right": 3}})"}},
  });
}

TEST(Categories, PronounsAcrossSentences) {
  expect_all({
      {"We drive behind a van. It slows down. So do we.",
       {R"({"exists": {"start_region": 0, "speed_trend": "decreasing"}})",
        R"({"ego": {"speed_trend": "decreasing"}})"}},
      {"There's a truck to our left. It moves into our lane ahead of us.",
       {R"({"exists": {"type": 5, "final_region": [0, 5]}})"}},
      {"Following a truck along the road, we drive straight.", {R"({"exists": {"start_region": 0}})"}},
      {"I'm behind a bus. It turns right at the junction.", {R"({"exists": {"type": 3, "start_region": 0}})"}},
  });
}

TEST(Categories, PassiveVoiceWithTheEgoActedUpon) {
  expect_all({
      {"We get overtaken on the right by a van.", {R"({"exists": {"start_region": [2, 3], "final_region": [0, 1]}})"}},
      {"The ego is passed on the left by a bus.", {R"({"exists": {"start_region": [3, 4], "final_region": [0, 5]}})"}},
      {"Our car is followed by a truck.", {R"({"exists": {"start_region": 3}})"}},
  });
}

TEST(Categories, BritishAndAmericanSpelling) {
  expect_all({
      {"We manoeuvre into the left-hand lane.", {R"({"ego": {"type": 4}})"}},
      {"We maneuver into the right lane.", {R"({"ego": {"type": 5}})"}},
      {"A lorry pulls over to the kerb ahead of us and stops.", {R"({"exists": {"stopped_at_end": true}})"}},
      {"A minibus is travelling ahead of us.", {R"({"num_vehicles": 2})"}},
  });
}

TEST(Categories, LaneNumberingFromTheLeft) {
  expect_all({
      {"We drive in lane 1 from the left of a road with three lanes in our direction.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 3}})"}},
      {"On an eight-lane divided road, four lanes each way, we are in the second lane from the left.",
       {R"({"map": {"same_direction_lanes": 4, "opposite_lanes": 4, "ego_lane_from_right": 3}})"}},
      {"Three lanes go our way and we're in the right one.", {R"({"map": {"ego_lane_from_right": 1}})"}},
  });
}

// ---- Blind set 2's misses (issue 14, second round) ----

TEST(Categories, MisspeltWordsAreCorrectedAndReported) {
  expect_all({
      {"The ego vehicel makes a rigth turn at the junktion.",
       {R"({"ego": {"type": 3}})", R"({"map": {"has_intersection": true}})"}},
      {"A lorry overtaeks us on the left.", {R"({"exists": {"start_region": [3, 4], "final_region": [0, 5]}})"}},
      {"The motorcyle ahaed of us brakes.", {R"({"exists": {"start_region": 0}})"}},
  });
  const auto r = text::interpret_offline("The ego vehicel makes a rigth turn at the junktion.", {}, {});
  const std::vector<std::string> want = {"'vehicel' read as 'vehicle'", "'rigth' read as 'right'",
                                         "'junktion' read as 'junction'"};
  EXPECT_EQ(r.corrected, want);
  EXPECT_TRUE(r.not_understood.empty());
  EXPECT_NE(text::report_text(r).find("Corrected spelling:"), std::string::npos);
  EXPECT_NE(text::report_json(r).find("\"corrected\": [\"'vehicel' read as 'vehicle'\""), std::string::npos);
  // A clean sentence corrects nothing; a word near nothing known stays not understood.
  EXPECT_TRUE(text::interpret_offline("The ego turns right at the junction.", {}, {}).corrected.empty());
  const auto z = text::interpret_offline("The ego waits for a zebra.", {}, {});
  EXPECT_TRUE(z.corrected.empty());
  EXPECT_FALSE(z.not_understood.empty());
}

TEST(Categories, EgoLaneChangesOnRoadsGivenByTheirLaneCount) {
  expect_all({
      // "a two-lane road" with the ego changing lanes: both lanes are in its direction.
      {"We are in the right lane of a two-lane road and move over into the left lane.",
       {R"({"ego": {"type": 4}})", R"({"map": {"same_direction_lanes": 2, "ego_lane_from_right": 1}})"}},
      {"The ego swings out into the right lane.", {R"({"ego": {"type": 5}})"}},
      {"Our car moves one lane right on the six lane freeway.",
       {R"({"ego": {"type": 5}})", R"({"map": {"same_direction_lanes": 6}})"}},
      {"On a three-lane one-way street we shift from the rightmost lane one lane over to the left.",
       {R"({"ego": {"type": 4}})", R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 1}})"}},
  });
  // A four-lane highway with no lane change keeps two lanes each way (the description suite's case).
  const auto r = text::interpret_offline("We cruise in the left lane of a four-lane highway.", {}, {});
  EXPECT_EQ(r.codes.map.same_direction_lanes, 2);
  EXPECT_EQ(r.codes.map.opposite_lanes, 2);
}

TEST(Categories, RampSideFromWhereTheSlipRoadIs) {
  expect_all({
      {"A van on the slip road to our left merges into our lane.", {R"({"exists": {"type": 5}})"}},
      {"Two lorries down the on-ramp on the left merge into our lane one after the other.",
       {R"({"count": {"min": 2, "where": {"type": 5}}})"}},
  });
}

TEST(Categories, QueuesAtSignalsStand) {
  expect_all({
      {"I am fourth in line at the traffic lights.",
       {R"({"ego": {"type": 0}})", R"({"count": {"min": 3, "where": {"start_region": 0, "type": 0}}})"}},
      {"We are stuck at the signal behind a van.",
       {R"({"ego": {"type": 0}})", R"({"exists": {"start_region": 0, "type": 0}})"}},
  });
}

TEST(Impossible, ALaneChangeOffTheRoadIsReportedWithItsRule) {
  const auto r = text::interpret_offline(
      "The ego is in the leftmost lane of a two-lane one-way road and changes lanes to the left.");
  EXPECT_TRUE(has_rule(r, "lane_change_left_from_leftmost_lane")) << text::report_text(r);
  EXPECT_TRUE(r.findings.empty());  // the codes themselves obey the rule (repaired, noted)
  EXPECT_EQ(r.codes.vehicles[0].type, static_cast<int>(codes::TrajectoryType::kStraight));
  const auto right =
      text::interpret_offline("In the rightmost lane of a two-lane one-way road we change lanes to the right.");
  EXPECT_TRUE(has_rule(right, "lane_change_right_from_rightmost_lane")) << text::report_text(right);
  const auto single = text::interpret_offline("On a single-lane one-way road the ego changes lanes to the left.");
  EXPECT_TRUE(has_rule(single, "lane_change_single_lane")) << text::report_text(single);
  // A consistent text has none.
  EXPECT_TRUE(text::interpret_offline("The ego changes lanes to the left.").impossible.empty());
}

TEST(Impossible, ATurnWithNoIntersectionIsReportedWithItsRule) {
  const auto r = text::interpret_offline("On a straight road with no intersection the ego turns left.");
  EXPECT_TRUE(has_rule(r, "turn_needs_intersection")) << text::report_text(r);
  EXPECT_TRUE(r.codes.map.has_intersection());
  const auto o = text::interpret_offline("On a one-way road an oncoming car approaches.");
  EXPECT_TRUE(has_rule(o, "opposite_needs_opposite_lane")) << text::report_text(o);
  // Both reports list it.
  EXPECT_NE(text::report_text(r).find("Impossible:\n  * Map[4]: "), std::string::npos);
  EXPECT_NE(text::report_json(r).find("\"rule\": \"turn_needs_intersection\""), std::string::npos);
}

TEST(NotUnderstood, WhatWasReadButIgnoredIsListed) {
  // A lane number for another vehicle is read but not placed: listed as not understood.
  const auto r = text::interpret_offline("A truck ahead of us is in lane 2.");
  bool listed = false;
  for (const auto& s : r.not_understood) listed = listed || s.find("ignored") != std::string::npos;
  EXPECT_TRUE(listed) << text::report_text(r);
}
