// The offline interpreter's contract: determinism, the prompt's rules, reports, limits.
#include "interacttraj/text/interpreter.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "interacttraj/codes/text_format.h"
#include "interacttraj/core/error.h"

using namespace itraj;
using codes::TrajectoryType;

namespace {

text::InterpretResult run(const std::string& s, uint64_t seed = 0, codes::CodeOptions o = {}) {
  text::InterpretOptions io;
  io.seed = seed;
  return text::interpret_offline(s, o, io);
}

bool any_contains(const std::vector<std::string>& v, const std::string& w) {
  for (const auto& s : v) {
    if (s.find(w) != std::string::npos) return true;
  }
  return false;
}

int type(const text::InterpretResult& r, int row) { return r.codes.vehicles[static_cast<size_t>(row)].type; }

}  // namespace

TEST(Interpreter, SameSeedSameCodesOtherSeedsVaryOnlyTheOpenValues) {
  const std::string s = "A truck follows the ego.";
  EXPECT_EQ(run(s, 7).codes, run(s, 7).codes);
  EXPECT_EQ(run(s, 7).notes, run(s, 7).notes);
  // Across seeds the determined fields stay (the truck behind, same direction) while speeds or
  // lanes may change.
  bool some_difference = false;
  for (uint64_t seed = 0; seed < 8; ++seed) {
    const auto r = run(s, seed);
    ASSERT_EQ(r.codes.num_vehicles(), 2);
    EXPECT_EQ(r.codes.vehicles[1].region, 3);
    EXPECT_EQ(r.codes.vehicles[1].direction, 0);
    some_difference = some_difference || r.codes != run(s, 0).codes;
  }
  EXPECT_TRUE(some_difference) << "the seed should fill the values the text leaves open";
}

TEST(Interpreter, RuleTurnNeedsAnIntersection) {
  codes::CodeOptions o;
  text::InterpretOptions io;
  io.random_intersection_probability = 0;
  const auto r = text::interpret_offline("The ego turns left.", o, io);
  EXPECT_EQ(type(r, 0), static_cast<int>(TrajectoryType::kLeftTurn));
  EXPECT_TRUE(r.codes.map.has_intersection());
  EXPECT_GE(r.codes.map.perpendicular_up_lanes + r.codes.map.perpendicular_down_lanes, 1);
  EXPECT_TRUE(any_contains(r.notes, "rule: a turn needs an intersection ahead; added one")) << text::report_text(r);
  // And it slows down for the turn: some speed sample below the first.
  const auto& v = r.codes.vehicles[0].speed;
  EXPECT_LT(*std::min_element(v.begin() + 1, v.begin() + 5), v[0]);
}

TEST(Interpreter, RuleNoLaneChangeOffTheRoad) {
  // A single-lane one-way road has no lane to change into: the lane change is dropped, noted.
  const auto r = run("On a single-lane one-way road the ego changes lanes to the left.");
  EXPECT_EQ(r.codes.map.same_direction_lanes, 1);
  EXPECT_EQ(type(r, 0), static_cast<int>(TrajectoryType::kStraight));
  EXPECT_TRUE(any_contains(r.notes, "rule: no lane change off the road")) << text::report_text(r);
  // With the road left open, the map gets the lane instead.
  const auto open = run("The ego changes lanes to the left.");
  EXPECT_EQ(type(open, 0), static_cast<int>(TrajectoryType::kLeftLaneChange));
  EXPECT_LT(open.codes.map.ego_lane, open.codes.map.same_direction_lanes);
}

TEST(Interpreter, RuleCrossingVehicleOnlyAtAnIntersection) {
  const auto r = run("On a straight road, a truck crosses from the right.");
  EXPECT_EQ(r.codes.vehicles[1].direction, static_cast<int>(codes::Direction::kPerpendicularUp));
  EXPECT_TRUE(r.codes.map.has_intersection());
  EXPECT_TRUE(any_contains(r.notes, "crossing vehicle needs an intersection")) << text::report_text(r);
  // The crossing vehicle passes in front of the ego, so the ego stops and waits.
  EXPECT_TRUE(any_contains(r.notes, "the ego stops and waits"));
  EXPECT_EQ(r.codes.vehicles[0].speed[5], 0);
}

TEST(Interpreter, RuleOncomingVehicleNeedsAnOppositeLane) {
  const auto r = run("On a one-way road an oncoming car approaches.");
  EXPECT_EQ(r.codes.vehicles[1].direction, static_cast<int>(codes::Direction::kParallelOpposite));
  EXPECT_GE(r.codes.map.opposite_lanes, 1);
  EXPECT_TRUE(any_contains(r.notes, "an oncoming vehicle needs an opposite lane"));
}

TEST(Interpreter, RuleOneLaneMeansNobodyBeside) {
  const auto r = run("On a single-lane one-way road, a car drives on the left of the ego.");
  EXPECT_EQ(r.codes.map.same_direction_lanes, 1);
  EXPECT_TRUE(any_contains(r.notes, "cannot be 1 lane(s) to the left")) << text::report_text(r);
  const int region = r.codes.vehicles[1].region;
  EXPECT_TRUE(region == 0 || region == 3) << region;  // moved into the ego's lane: front or back
}

TEST(Interpreter, StopsHaveZeroSpeedsAndRandomIntersectionIsOptional) {
  codes::CodeOptions o;
  text::InterpretOptions io;
  io.random_intersection_probability = 0;
  for (uint64_t s = 0; s < 5; ++s) {
    io.seed = s;
    const auto r = text::interpret_offline("A parked van is ahead.", o, io);
    EXPECT_EQ(type(r, 1), static_cast<int>(TrajectoryType::kStop));
    for (int x : r.codes.vehicles[1].speed) EXPECT_EQ(x, 0);
    EXPECT_FALSE(r.codes.map.has_intersection());
  }
  io.random_intersection_probability = 1;
  EXPECT_TRUE(text::interpret_offline("A parked van is ahead.", o, io).codes.map.has_intersection());
}

TEST(Interpreter, ReportsWhatItDidNotUnderstand) {
  const auto r = run("The ego honks loudly at a cyclist.");
  EXPECT_TRUE(any_contains(r.not_understood, "honks loudly")) << text::report_text(r);
  EXPECT_TRUE(any_contains(r.not_understood, "cyclist (not a vehicle"));
  EXPECT_EQ(r.codes.num_vehicles(), 1);
}

TEST(Interpreter, CoreferenceOfItTheTruckAndNumbers) {
  // "it" = the truck (the previous subject); "the truck" again; the red car is a third vehicle.
  const auto r = run("A truck drives ahead of the ego. It slows down. A red car follows the truck.");
  ASSERT_EQ(r.codes.num_vehicles(), 3) << text::report_text(r);
  EXPECT_EQ(r.codes.vehicles[1].region, 0);
  EXPECT_LT(r.codes.vehicles[1].speed[5], r.codes.vehicles[1].speed[0]);  // the truck slows down
  EXPECT_EQ(r.labels[1], "a truck");                                      // as written, lower case
  EXPECT_EQ(r.labels[2], "a red car");
  // Numbered vehicles keep their numbers as rows, whatever order the text names them in:
  // vehicle 2 is 30 m ahead (bin 2 of 15 m); vehicle 3 follows 10-18 m behind it, still ahead (12-20 m).
  const auto n = run("Vehicle 3 follows vehicle 2. Vehicle 2 is 30 m ahead of vehicle 1.");
  ASSERT_EQ(n.codes.num_vehicles(), 3) << text::report_text(n);
  EXPECT_EQ(n.labels[1], "vehicle 2");
  EXPECT_EQ(n.labels[2], "vehicle 3");
  EXPECT_EQ(n.codes.vehicles[1].distance, 2);
  EXPECT_EQ(n.codes.vehicles[1].region, 0);
  EXPECT_EQ(n.codes.vehicles[2].region, 0);
  EXPECT_LE(n.codes.vehicles[2].distance, 1);  // 30 - (10..18) = 12..20 m
}

TEST(Interpreter, NegationKeepsTheLane) {
  const auto r = run("The ego does not change lanes.");
  EXPECT_EQ(type(r, 0), static_cast<int>(TrajectoryType::kStraight));
}

TEST(Interpreter, CapsTheVehicleCount) {
  codes::CodeOptions o;
  o.max_vehicles = 4;
  const auto r = run("Ten cars are behind the ego.", 0, o);
  EXPECT_EQ(r.codes.num_vehicles(), 4);
  EXPECT_TRUE(any_contains(r.notes, "max_vehicles = 4"));
}

TEST(Interpreter, EmptyDescriptionAndBadOptionsThrow) {
  EXPECT_THROW(run("   "), Error);
  codes::CodeOptions bad;
  bad.num_regions = 0;
  EXPECT_THROW(run("The ego stops.", 0, bad), Error);
  text::InterpretOptions io;
  io.window_s = -1;
  EXPECT_THROW(text::interpret_offline("The ego stops.", {}, io), Error);
}

TEST(Reports, TextParsesBackAndJsonHasEveryPart) {
  const auto r = run("The ego honks at a truck ahead.");
  const std::string t = text::report_text(r);
  EXPECT_EQ(codes::parse_text(t), r.codes);
  EXPECT_NE(t.find("Not understood:\n  * honks"), std::string::npos) << t;
  const auto j = nlohmann::json::parse(text::report_json(r));
  EXPECT_EQ(codes::parse_json(j.at("codes").dump()), r.codes);
  EXPECT_EQ(j.at("not_understood").get<std::vector<std::string>>(), r.not_understood);
  EXPECT_EQ(j.at("notes").get<std::vector<std::string>>(), r.notes);
  EXPECT_TRUE(j.at("findings").is_array());
  EXPECT_EQ(j.at("labels").size(), 2u);
}

TEST(Reports, DescribeCodesNamesRegionsAndBins) {
  const auto r = run("A truck is 20 m ahead of the ego.");
  const auto d = text::describe_codes(r.codes);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_NE(d[2].find("V2: starts front, 15-30 m away, parallel same"), std::string::npos) << d[2];
}

// Every combination of a few subjects, actions and contexts (and some word salad) gives codes
// that obey every rule of the validator, under the paper's options and its ablations.
TEST(Interpreter, ManyCombinationsAlwaysValidate) {
  const std::vector<std::string> subjects = {
      "The ego",           "A truck",   "Two cars",     "The oncoming bus",
      "A car on the left", "Vehicle 2", "A parked van", "A motorcycle behind the ego"};
  const std::vector<std::string> actions = {"turns left",
                                            "turns right",
                                            "changes lanes to the left",
                                            "changes lanes to the right",
                                            "stops",
                                            "slows down",
                                            "speeds up",
                                            "overtakes the ego",
                                            "follows the ego",
                                            "merges into the ego's lane",
                                            "cuts in front of the ego",
                                            "yields to the ego",
                                            "rear-ends the ego",
                                            "crosses the intersection",
                                            "drives at 90 km/h",
                                            "waits",
                                            "goes straight",
                                            "makes a U-turn"};
  const std::vector<std::string> contexts = {"",
                                             " on a one-way single-lane road",
                                             " at a T-junction 25 m ahead",
                                             " on a highway with three lanes in each direction",
                                             " in a traffic jam",
                                             " while a truck crosses from the right"};
  std::vector<codes::CodeOptions> options(4);
  options[1].num_regions = 4;
  options[2].num_regions = 8;
  options[3].interaction_distance_gap_m = 10;
  int n = 0;
  for (const auto& s : subjects) {
    for (const auto& a : actions) {
      for (const auto& c : contexts) {
        const std::string d = s + " " + a + c + ".";
        const auto& o = options[static_cast<size_t>(n % 4)];
        const auto r = run(d, static_cast<uint64_t>(n), o);
        ++n;
        for (const auto& v : r.findings) ADD_FAILURE() << d << ": " << v.to_string() << "\n" << text::report_text(r);
        ASSERT_GE(r.codes.num_vehicles(), 1);
      }
    }
  }
  for (const char* salad : {"and and the the", "left right left right", "30 m 20 km/h", "it it they", ", , .",
                            "overtakes", "the ego the ego the ego", "12345", "a b c d e f"}) {
    const auto r = run(salad);
    EXPECT_TRUE(r.findings.empty()) << salad;
  }
}
