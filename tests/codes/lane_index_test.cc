// Psi's lane index (LaneSearch::kIndexed) against the scan of every lane and segment
// (LaneSearch::kScan): the same codes and the same evidence, bit for bit, on the WOMD fixture's
// windows, on a synthetic town of ~640 lanes and on hand-built edge cases. And what the fixture's
// windows are (docs/codes.md, "The WOMD fixture, by hand").
#include <gtest/gtest.h>

#include <cstring>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/scene/window.h"
#include "interacttraj/sources/womd_reader.h"
#include "test_maps.h"
#include "test_util/paths.h"
#include "town_map.h"

using namespace itraj;
using namespace itraj::codes;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

// Every field of the two results, doubles compared bit for bit.
void expect_identical(const ExtractedCodes& a, const ExtractedCodes& b, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.codes, b.codes);
  EXPECT_EQ(a.agent_indices, b.agent_indices);
  ASSERT_EQ(a.features.size(), b.features.size());
  for (size_t i = 0; i < a.features.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i));
    const TrajectoryFeatures& f = a.features[i];
    const TrajectoryFeatures& g = b.features[i];
    EXPECT_EQ(f.valid_steps, g.valid_steps);
    EXPECT_EQ(f.first_step, g.first_step);
    EXPECT_EQ(f.last_step, g.last_step);
    for (const auto& [x, y] : {std::pair{f.diameter_m, g.diameter_m},
                               {f.min_speed_mps, g.min_speed_mps},
                               {f.max_speed_mps, g.max_speed_mps},
                               {f.stop_speed_range_mps, g.stop_speed_range_mps},
                               {f.longitudinal_m, g.longitudinal_m},
                               {f.lateral_m, g.lateral_m},
                               {f.lateral_bisector_m, g.lateral_bisector_m},
                               {f.heading_change_rad, g.heading_change_rad},
                               {f.lane_lateral_m, g.lane_lateral_m},
                               {f.lane_lateral_held_m, g.lane_lateral_held_m},
                               {f.route_bend_rad, g.route_bend_rad},
                               {f.junction_turn_rad, g.junction_turn_rad}}) {
      EXPECT_TRUE(same_bits(x, y)) << x << " vs " << y;
    }
    EXPECT_EQ(f.start_lane_id, g.start_lane_id);
    EXPECT_EQ(f.route_lane_id, g.route_lane_id);
    EXPECT_EQ(f.end_lane_id, g.end_lane_id);
    EXPECT_EQ(f.off_lanes, g.off_lanes);
    EXPECT_EQ(f.lane_graph_change, g.lane_graph_change);
  }
  const MapAnalysis& m = a.map;
  const MapAnalysis& n = b.map;
  EXPECT_EQ(m.ego_lane_id, n.ego_lane_id);
  EXPECT_EQ(m.ego_in_junction, n.ego_in_junction);
  EXPECT_EQ(m.reference_lane_id, n.reference_lane_id);
  EXPECT_TRUE(same_bits(m.section_origin.x, n.section_origin.x) && same_bits(m.section_origin.y, n.section_origin.y));
  EXPECT_TRUE(same_bits(m.section_heading_rad, n.section_heading_rad));
  EXPECT_EQ(m.same_direction_lanes, n.same_direction_lanes);
  EXPECT_EQ(m.opposite_lanes, n.opposite_lanes);
  EXPECT_EQ(m.has_intersection, n.has_intersection);
  EXPECT_TRUE(same_bits(m.intersection_center.x, n.intersection_center.x) &&
              same_bits(m.intersection_center.y, n.intersection_center.y));
  EXPECT_EQ(m.intersection_lanes, n.intersection_lanes);
  EXPECT_EQ(m.perpendicular_up, n.perpendicular_up);
  EXPECT_EQ(m.perpendicular_down, n.perpendicular_down);
}

void expect_scan_equals_index(const scene::Scene& s, const std::string& what) {
  expect_identical(extract_codes_detailed(s, {}, LaneSearch::kIndexed),
                   extract_codes_detailed(s, {}, LaneSearch::kScan), what);
  EXPECT_EQ(extract_map_code(s, {}, nullptr, LaneSearch::kIndexed),
            extract_map_code(s, {}, nullptr, LaneSearch::kScan));
}

constexpr const char* kFixture = "womd/motion_data_one_scenario.tfrecord";

// The fixture's five windows at a 1 s stride (as preprocess --stride-s 1 writes them).
std::vector<scene::Scene> fixture_windows(const std::string& path) {
  sources::WomdFileReader reader(path);
  std::vector<scene::Scene> out;
  while (auto r = reader.next()) {
    if (!r->ok()) continue;
    scene::WindowOptions wo;
    wo.stride_s = 1.0;
    for (scene::Scene& w : scene::make_windows(*r->scene, wo)) out.push_back(std::move(w));
  }
  return out;
}

}  // namespace

TEST(LaneIndex, SameCodesAsTheScanOnTheWomdFixture) {
  ITRAJ_REQUIRE_FIXTURE(path, kFixture);
  const auto windows = fixture_windows(path);
  ASSERT_EQ(windows.size(), 5u);
  for (size_t i = 0; i < windows.size(); ++i) expect_scan_equals_index(windows[i], "window " + std::to_string(i));
}

TEST(LaneIndex, SameCodesAsTheScanInASyntheticTown) {
  for (uint32_t seed : {1u, 2u, 3u}) {
    test::town::TownOptions o;
    o.seed = seed;
    const scene::Scene s = test::town::make_town(o);
    ASSERT_GT(s.map.lanes.size(), 600u);
    expect_scan_equals_index(s, "seed " + std::to_string(seed));
  }
}

TEST(LaneIndex, SameCodesAsTheScanOnEdgeCases) {
  using test::codes_maps::add_lane;
  // Lanes of one point, of two coincident points, far away (1e6 m), a vehicle far outside the
  // lanes' extent, a vehicle exactly on a lane's end point, and the four-way junction.
  scene::Scene s = test::codes_maps::four_way(30.0);
  add_lane(s, 900, {{5, 5}});
  add_lane(s, 901, {{7, -2}, {7, -2}});
  add_lane(s, 902, {{1e6, 1e6}, {1e6 + 50, 1e6}});
  test::SceneBuilder b(50, 0.1);
  b.straight_agent({0, 0}, 0, 10);
  b.straight_agent({-500, 300}, 0.3, 12);
  b.straight_agent({19, 0}, 0, 8);  // lane 1 ends at x = 19
  b.straight_agent({30, -30}, geometry::kPi / 2, 6);
  s.agents = b.build().agents;
  expect_scan_equals_index(s, "edge cases");
  // No lanes at all.
  s.map = scene::Map{};
  expect_scan_equals_index(s, "no lanes");
}

// What the fixture's windows show (the pictures: build/bin/render --labels on each window), in
// docs/codes.md: the ego waits at the stop line of a 6-lane approach; the southbound traffic
// across the junction goes straight on, past a fork whose right branch (lane 433) bends away in
// an S (these were "left lane changes" before the fork rule); one vehicle per window turns right
// from the north arm in windows 3 and 4; the rest are parked or queued (stops).
TEST(LaneIndex, FixtureWindowsByHand) {
  ITRAJ_REQUIRE_FIXTURE(path, kFixture);
  const auto windows = fixture_windows(path);
  ASSERT_EQ(windows.size(), 5u);
  for (size_t i = 0; i < windows.size(); ++i) {
    SCOPED_TRACE("window " + std::to_string(i));
    const ExtractedCodes x = extract_codes_detailed(windows[i]);
    EXPECT_EQ(x.codes.map.to_array(), (std::array<int, 6>{6, 2, 6, 6, 2, 5}));
    int turns = 0, lane_changes = 0;
    for (const VehicleCode& v : x.codes.vehicles) {
      const auto t = static_cast<TrajectoryType>(v.type);
      turns += t == TrajectoryType::kLeftTurn || t == TrajectoryType::kRightTurn;
      lane_changes += t == TrajectoryType::kLeftLaneChange || t == TrajectoryType::kRightLaneChange;
    }
    EXPECT_EQ(lane_changes, 0);
    EXPECT_EQ(turns, i >= 3 ? 1 : 0);
    EXPECT_EQ(x.codes.vehicles[0].type, static_cast<int>(TrajectoryType::kStop));  // the ego waits
  }
}
