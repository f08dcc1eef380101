// The description suite: every case of tests/text/descriptions.json is its own test, run under
// several seeds; every expectation must hold for every seed (a miss is a failure, not a warning).
// The file's "about" field explains the expectation keys.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/text/interpreter.h"
#include "test_util/paths.h"

using namespace itraj;
using nlohmann::json;

namespace {

struct Case {
  std::string name;
  json spec;
};

// gtest prints a parameter with this (instead of its bytes).
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::vector<Case> load_cases() {
  const std::string path = test::source_dir() + "/tests/text/descriptions.json";
  std::ifstream in(path);
  if (!in) return {};
  json j = json::parse(in);
  std::vector<Case> out;
  for (const auto& c : j.at("cases")) out.push_back({c.at("name").get<std::string>(), c});
  return out;
}

std::string type_name(int t) { return codes::to_string(static_cast<codes::TrajectoryType>(t)); }
std::string direction_name(int d) { return codes::to_string(static_cast<codes::Direction>(d)); }

/// Whether `actual` (a name) is allowed by `want` (a name or a list of names).
bool allowed(const json& want, const std::string& actual) {
  if (want.is_array()) {
    for (const auto& w : want) {
      if (w.get<std::string>() == actual) return true;
    }
    return false;
  }
  return want.get<std::string>() == actual;
}

std::string dump(const text::InterpretResult& r) { return text::report_text(r); }

void check_speed(const json& want, const codes::VehicleCode& v, const std::string& row) {
  const auto& s = v.speed;
  if (want.is_string()) {
    const std::string w = want.get<std::string>();
    if (w == "zero") {
      for (int x : s) EXPECT_EQ(x, 0) << row << " speeds should all be 0";
    } else if (w == "moving") {
      EXPECT_GT(s[0], 0) << row << " should be moving at the start";
    } else if (w == "decreasing") {
      EXPECT_LT(s[5], s[0]) << row << " should slow down";
    } else if (w == "increasing") {
      EXPECT_GT(s[5], s[0]) << row << " should speed up";
    } else if (w == "constant") {
      for (int x : s) EXPECT_EQ(x, s[0]) << row << " speeds should be constant";
    } else if (w == "dip") {
      int lo = s[0];
      for (int k = 1; k < 5; ++k) lo = std::min(lo, s[static_cast<size_t>(k)]);
      EXPECT_LT(lo, s[0]) << row << " should slow down during its manoeuvre";
    } else if (w == "ends_zero") {
      EXPECT_EQ(s[5], 0) << row << " should end stopped";
    } else {
      ADD_FAILURE() << "unknown speed check " << w;
    }
    return;
  }
  if (want.contains("first")) EXPECT_EQ(s[0], want["first"].get<int>()) << row << " first speed bin";
  if (want.contains("last")) EXPECT_EQ(s[5], want["last"].get<int>()) << row << " last speed bin";
  if (want.contains("max")) {
    for (int x : s) EXPECT_LE(x, want["max"].get<int>()) << row << " speed bins";
  }
}

void check_case(const json& spec, uint64_t seed) {
  codes::CodeOptions o;
  if (spec.contains("options")) {
    const json& op = spec["options"];
    if (op.contains("num_regions")) o.num_regions = op["num_regions"].get<int>();
    if (op.contains("interaction_distance_gap_m"))
      o.interaction_distance_gap_m = op["interaction_distance_gap_m"].get<double>();
    if (op.contains("vehicle_distance_gap_m")) o.vehicle_distance_gap_m = op["vehicle_distance_gap_m"].get<double>();
  }
  text::InterpretOptions io;
  io.seed = seed;
  const std::string description = spec.at("text").get<std::string>();
  const text::InterpretResult r = text::interpret_offline(description, o, io);
  const json& e = spec.at("expect");
  SCOPED_TRACE("seed " + std::to_string(seed) + ": \"" + description + "\"\n" + dump(r));
  const auto& c = r.codes;
  const int n = c.num_vehicles();

  // The interpreter's codes always obey the validator.
  for (const auto& v : r.findings) ADD_FAILURE() << "validator: " << v.to_string();

  if (e.contains("vehicles")) {
    ASSERT_EQ(n, e["vehicles"].get<int>()) << "number of vehicles";
  }
  if (e.contains("min_vehicles")) {
    ASSERT_GE(n, e["min_vehicles"].get<int>()) << "number of vehicles";
  }
  auto rows = [&](const char* key, const std::function<void(const json&, int)>& f) {
    if (!e.contains(key)) return;
    const json& list = e[key];
    for (size_t i = 0; i < list.size(); ++i) {
      if (list[i].is_null()) continue;
      ASSERT_LT(static_cast<int>(i), n) << key << " names row " << i + 1 << " but there are " << n << " rows";
      f(list[i], static_cast<int>(i));
    }
  };
  rows("types", [&](const json& w, int i) {
    EXPECT_TRUE(allowed(w, type_name(c.vehicles[i].type))) << "V" << i + 1 << " type " << type_name(c.vehicles[i].type);
  });
  rows("directions", [&](const json& w, int i) {
    EXPECT_TRUE(allowed(w, direction_name(c.vehicles[i].direction)))
        << "V" << i + 1 << " direction " << direction_name(c.vehicles[i].direction);
  });
  rows("start_regions", [&](const json& w, int i) {
    const std::string got = codes::region_name(c.vehicles[i].region, o.num_regions);
    EXPECT_TRUE(allowed(w, got)) << "V" << i + 1 << " starts " << got;
  });
  rows("end_regions", [&](const json& w, int i) {
    const std::string got = codes::region_name(c.interactions[i].region[4], o.num_regions);
    EXPECT_TRUE(allowed(w, got)) << "I" << i + 1 << " ends " << got;
  });
  rows("start_distance", [&](const json& w, int i) {
    EXPECT_EQ(c.vehicles[i].distance, w.get<int>()) << "V" << i + 1 << " distance bin";
  });
  rows("interaction_start_distance", [&](const json& w, int i) {
    EXPECT_EQ(c.interactions[i].distance[0], w.get<int>()) << "I" << i + 1 << " distance bin at sample 0";
  });
  rows("end_distance", [&](const json& w, int i) {
    EXPECT_EQ(c.interactions[i].distance[4], w.get<int>()) << "I" << i + 1 << " distance bin at sample 4";
  });
  rows("speeds", [&](const json& w, int i) { check_speed(w, c.vehicles[i], "V" + std::to_string(i + 1)); });
  if (e.contains("same_speed_as")) {
    for (const auto& p : e["same_speed_as"]) {
      const int a = p[0].get<int>(), b = p[1].get<int>();
      EXPECT_EQ(c.vehicles[a].speed, c.vehicles[b].speed) << "V" << a + 1 << " and V" << b + 1 << " speeds";
    }
  }
  if (e.contains("map")) {
    const json& m = e["map"];
    const auto& map = c.map;
    if (m.contains("same")) EXPECT_EQ(map.same_direction_lanes, m["same"].get<int>()) << "Map[0]";
    if (m.contains("opposite")) EXPECT_EQ(map.opposite_lanes, m["opposite"].get<int>()) << "Map[1]";
    if (m.contains("min_same")) EXPECT_GE(map.same_direction_lanes, m["min_same"].get<int>()) << "Map[0]";
    if (m.contains("min_opposite")) EXPECT_GE(map.opposite_lanes, m["min_opposite"].get<int>()) << "Map[1]";
    if (m.contains("intersection")) EXPECT_EQ(map.has_intersection(), m["intersection"].get<bool>()) << "Map[4]";
    if (m.contains("intersection_distance")) {
      EXPECT_EQ(map.intersection_distance, m["intersection_distance"].get<int>()) << "Map[4]";
    }
    if (m.contains("ego_lane")) EXPECT_EQ(map.ego_lane, m["ego_lane"].get<int>()) << "Map[5]";
    if (m.contains("ego_lane_not_leftmost")) EXPECT_LT(map.ego_lane, map.same_direction_lanes) << "Map[5]";
    if (m.contains("ego_lane_not_rightmost")) EXPECT_GT(map.ego_lane, 1) << "Map[5]";
  }
  if (e.contains("junction_arms")) EXPECT_EQ(r.junction_arms, e["junction_arms"].get<int>());
  if (e.contains("not_understood")) {
    std::vector<std::string> want = e["not_understood"].get<std::vector<std::string>>();
    EXPECT_EQ(r.not_understood, want) << "not understood";
  }
  if (e.contains("not_understood_contains")) {
    for (const auto& w : e["not_understood_contains"]) {
      bool found = false;
      for (const auto& s : r.not_understood) found = found || s.find(w.get<std::string>()) != std::string::npos;
      EXPECT_TRUE(found) << "not understood should mention '" << w.get<std::string>() << "'";
    }
  }
  if (e.contains("notes_contain")) {
    for (const auto& w : e["notes_contain"]) {
      bool found = false;
      for (const auto& s : r.notes) found = found || s.find(w.get<std::string>()) != std::string::npos;
      EXPECT_TRUE(found) << "notes should mention '" << w.get<std::string>() << "'";
    }
  }
}

class Descriptions : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(Descriptions, GiveTheCodesTheTextDetermines) {
  const Case& c = GetParam();
  std::vector<uint64_t> seeds = {0, 1, 2, 3, 4};
  if (const char* n = std::getenv("ITRAJ_TEXT_SUITE_SEEDS")) {
    seeds.clear();
    for (uint64_t s = 0; s < std::strtoull(n, nullptr, 10); ++s) seeds.push_back(s);
  }
  if (c.spec.contains("seeds")) seeds = c.spec["seeds"].get<std::vector<uint64_t>>();
  for (uint64_t s : seeds) check_case(c.spec, s);
}

INSTANTIATE_TEST_SUITE_P(Suite, Descriptions, ::testing::ValuesIn(load_cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

TEST(DescriptionSuite, HasAtLeastSixtyCasesIncludingTheDemoThree) {
  const auto cases = load_cases();
  ASSERT_GE(cases.size(), 60u) << "tests/text/descriptions.json";
  int demo = 0;
  for (const auto& c : cases) demo += c.name.rfind("demo_", 0) == 0 ? 1 : 0;
  EXPECT_EQ(demo, 3) << "demo_overtake, demo_merge and demo_yield";
}
