// Map codes of hand-built maps in the ego frame (the ego at the origin heading +x). Lane width
// 3.5 m throughout. Expected codes are derived in the comments.
#include <gtest/gtest.h>

#include <cmath>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/core/error.h"
#include "test_maps.h"
#include "test_util/scene_builder.h"

using namespace itraj;
using namespace itraj::codes;
using scene::Scene;
constexpr double kPi = geometry::kPi;
using namespace itraj::test::codes_maps;

TEST(MapCode, NoMapGivesOneUnmappedLaneAndNoIntersection) {
  MapAnalysis an;
  const MapCode m = extract_map_code(ego_only(), CodeOptions{}, &an);
  EXPECT_EQ(m.to_array(), (std::array<int, 6>{1, 0, 0, 0, -1, 1}));
  EXPECT_EQ(an.ego_lane_id, -1);
  EXPECT_EQ(an.reference_lane_id, -1);
}

TEST(MapCode, TwoLanesEachWayEgoInTheRightLane) {
  // Eastbound at y = 0 (ego) and 3.5; westbound at 7 and 10.5. The section at x = 0 crosses
  // all four: same {0, 3.5} -> 2 lanes, the ego's is the first from the right -> 1; opposite
  // {7, 10.5}: 3.5 m from the road's edge -> 2. No junction lanes -> no intersection.
  Scene s = ego_only();
  two_way_road(s, 2, 2, 0.0);
  MapAnalysis an;
  const MapCode m = extract_map_code(s, CodeOptions{}, &an);
  EXPECT_EQ(m.to_array(), (std::array<int, 6>{2, 2, 0, 0, -1, 1}));
  EXPECT_EQ(an.ego_lane_id, 1);
  EXPECT_EQ(an.same_direction_lanes, (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(an.opposite_lanes, (std::vector<int64_t>{11, 12}));
}

TEST(MapCode, EgoInTheLeftLaneOfThree) {
  // Eastbound at y = -7, -3.5, 0 (ego, leftmost): lane 3 of 3. One westbound lane at 3.5.
  Scene s = ego_only();
  two_way_road(s, 3, 1, -7.0);
  EXPECT_EQ(extract_map_code(s, CodeOptions{}).to_array(), (std::array<int, 6>{3, 1, 0, 0, -1, 3}));
}

TEST(MapCode, GeometryAloneWithoutNeighbourLinks) {
  // The same road without left/right neighbour links: the 3.5 m spacing (<= 6 m) joins the lanes.
  Scene s = ego_only();
  two_way_road(s, 2, 2, -3.5, /*neighbours=*/false);
  EXPECT_EQ(extract_map_code(s, CodeOptions{}).to_array(), (std::array<int, 6>{2, 2, 0, 0, -1, 2}));
}

TEST(MapCode, NeighbourLinkBridgesAWideGap) {
  // Lanes at y = 0 and y = 8 (8 m > max_lane_gap_m = 6 m): two roads by geometry, one road of
  // two lanes when the lane graph says they are neighbours.
  Scene s = ego_only();
  add_lane(s, 1, {{-100, 0}, {100, 0}});
  add_lane(s, 2, {{-100, 8}, {100, 8}});
  EXPECT_EQ(extract_map_code(s, CodeOptions{}).same_direction_lanes, 1);
  find(s, 1)->left_neighbors.push_back(2);
  EXPECT_EQ(extract_map_code(s, CodeOptions{}).same_direction_lanes, 2);
}

TEST(MapCode, ParallelRoadFarAwayAndVehiclesDoNotCount) {
  // A second eastbound road 30 m to the right (gap > 6 m) is not the ego's road, and the map
  // code ignores where vehicles are: a car driving on the far road changes nothing.
  Scene s = ego_only();
  two_way_road(s, 1, 1, 0.0);
  add_lane(s, 50, {{-100, -30}, {100, -30}});
  add_lane(s, 51, {{-100, -33.5}, {100, -33.5}});
  scene::Agent car = s.agents[0];
  for (auto& st : car.states) st.y_m -= 30;
  s.agents.push_back(car);
  EXPECT_EQ(extract_map_code(s, CodeOptions{}).to_array(), (std::array<int, 6>{1, 1, 0, 0, -1, 1}));
}

TEST(MapCode, LaneSplitAtTheEgoIsOneLane) {
  // The ego's lane is two consecutive lanes meeting at x = 2 (the ego is 2 m before the end of
  // lane 1, and 2 m > 0.5 m before the start of lane 2, so it is on lane 1). The section keeps
  // 5 m from lane 1's end: x = 2 - 5 = -3, where it meets lane 1 (s = 0) and a duplicated
  // centreline 0.4 m to its left, merged with it (0.4 < 1 m): one lane.
  Scene s = ego_only();
  add_lane(s, 1, {{-100, 0}, {2, 0}});
  add_lane(s, 2, {{2, 0}, {100, 0}});
  add_lane(s, 3, {{-100, 0.4}, {100, 0.4}});
  link(s, 1, 2);
  EXPECT_EQ(extract_map_code(s, CodeOptions{}).to_array(), (std::array<int, 6>{1, 0, 0, 0, -1, 1}));
}

TEST(MapCode, FourWayIntersectionAhead) {
  // Centre x = 25: the box x in [14, 36], y in [-5.75, 16.25], centre (25, 5.25).
  // Ego road: 2 eastbound (ego rightmost) + 2 westbound. Crossing road: 3 up (+y), 1 down.
  // Distance: floor(25 / 15) = 1.
  MapAnalysis an;
  const MapCode m = extract_map_code(four_way(25), CodeOptions{}, &an);
  EXPECT_EQ(m.to_array(), (std::array<int, 6>{2, 2, 3, 1, 1, 1}));
  EXPECT_TRUE(an.has_intersection);
  EXPECT_NEAR(an.intersection_center.x, 25, 1e-9);
  EXPECT_NEAR(an.intersection_center.y, 5.25, 1e-9);
  EXPECT_EQ(an.intersection_lanes.size(), 8u);  // 2 + 2 + 3 + 1 internal lanes
  // Without any entry/exit links the junction lanes still form one junction (they cross) and
  // the corridor ahead finds it.
  EXPECT_EQ(extract_map_code(four_way(25, /*links=*/false), CodeOptions{}).to_array(),
            (std::array<int, 6>{2, 2, 3, 1, 1, 1}));
  // 50 m ahead -> floor(50 / 15) = 3; with 10 m bins -> 5.
  EXPECT_EQ(extract_map_code(four_way(50), CodeOptions{}).intersection_distance, 3);
  CodeOptions o10;
  o10.intersection_distance_gap_m = 10;
  EXPECT_EQ(extract_map_code(four_way(50), o10).intersection_distance, 5);
}

TEST(MapCode, EgoInsideTheIntersection) {
  // Centre x = 5: the ego (origin) is on internal lane 101. The section moves to the approach
  // lane 1 (5 m before its end at x = -6) and still counts 2 + 2; the junction is the ego's own
  // and its centre x = 5 -> bin 0.
  MapAnalysis an;
  const MapCode m = extract_map_code(four_way(5), CodeOptions{}, &an);
  EXPECT_EQ(m.to_array(), (std::array<int, 6>{2, 2, 3, 1, 0, 1}));
  EXPECT_TRUE(an.ego_in_junction);
  EXPECT_EQ(an.ego_lane_id, 101);
  EXPECT_EQ(an.reference_lane_id, 1);
  EXPECT_NEAR(an.section_origin.x, -11, 1e-9);
}

TEST(MapCode, IntersectionBehindOrOutOfRangeIsNone) {
  // Centre x = -30 (box [-41, -19]): the ego is on exit lane 201, past it -> no intersection.
  EXPECT_EQ(extract_map_code(four_way(-30), CodeOptions{}).to_array(), (std::array<int, 6>{2, 2, 0, 0, -1, 1}));
  // Centre x = 90 (box [79, 101]): 79 m of travel to the box > the 60 m range -> none.
  EXPECT_EQ(extract_map_code(four_way(90), CodeOptions{}).intersection_distance, -1);
}

TEST(MapCode, JunctionWithoutPerpendicularArmsIsNoIntersection) {
  // A lane splitting at x = 20 into a through lane and a 15-degree off-ramp: junction lanes,
  // but no crossing road -> not an intersection.
  Scene s = ego_only();
  add_lane(s, 1, {{-100, 0}, {20, 0}});
  add_lane(s, 2, {{20, 0}, {40, 0}}, true);
  add_lane(s, 3, {{20, 0}, {40, -20 * std::tan(15 * kPi / 180)}}, true);
  add_lane(s, 4, {{40, 0}, {140, 0}});
  add_lane(s, 5, {{40, -5.36}, {140, -32.2}});
  link(s, 1, 2);
  link(s, 1, 3);
  link(s, 2, 4);
  link(s, 3, 5);
  EXPECT_EQ(extract_map_code(s, CodeOptions{}).to_array(), (std::array<int, 6>{1, 0, 0, 0, -1, 1}));
}

TEST(MapCode, EgoOffEveryLaneUsesItsOwnPose) {
  // Lanes at y = 5 and 8.5 (5 m > 3 m from the ego): no ego lane; the ego counts as an unmapped
  // lane at y = 0 and lane 5 joins it (gap 5 m <= 6 m), lane 8.5 too: 3 lanes, the ego rightmost.
  Scene s = ego_only();
  add_lane(s, 1, {{-100, 5}, {100, 5}});
  add_lane(s, 2, {{-100, 8.5}, {100, 8.5}});
  MapAnalysis an;
  EXPECT_EQ(extract_map_code(s, CodeOptions{}, &an).to_array(), (std::array<int, 6>{3, 0, 0, 0, -1, 1}));
  EXPECT_EQ(an.same_direction_lanes, (std::vector<int64_t>{-1, 1, 2}));
}

TEST(MapCode, NeedsAWindowFrame) {
  Scene s = ego_only();
  s.agents[0].states[0].x_m = 3;
  EXPECT_THROW((void)extract_map_code(s, CodeOptions{}), Error);
  // extract_codes moves such a scene into the ego frame itself.
  EXPECT_NO_THROW((void)extract_codes(s));
}

TEST(MapCode, UnflaggedJunctionLanesAreFoundByTheirCrossings) {
  // WOMD often leaves intersection lanes unflagged. Clear every flag: the straight-through
  // lanes still cross the perpendicular ones at 90 deg (>= 20 deg), so the same 8 lanes form
  // the junction and the code is unchanged.
  Scene s = four_way(25);
  for (auto& l : s.map.lanes) l.is_junction_internal = l.interpolating = false;
  MapAnalysis an;
  EXPECT_EQ(extract_map_code(s, CodeOptions{}, &an).to_array(), (std::array<int, 6>{2, 2, 3, 1, 1, 1}));
  EXPECT_EQ(an.intersection_lanes.size(), 8u);
  // Lanes that merely touch end to end (a road split into consecutive pieces) do not cross.
  Scene r = ego_only();
  two_way_road(r, 2, 2, 0.0);
  add_lane(r, 5, {{100, 0}, {200, 0}});
  EXPECT_EQ(extract_map_code(r, CodeOptions{}).intersection_distance, -1);
}
