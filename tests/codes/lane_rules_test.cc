// Trajectory types on real-road geometry (docs/codes.md, "Trajectory types", the cases of issue
// 15): a fork whose branch bends away, a lane that bends in an S, a vehicle that leaves every
// lane, and a turn that ends inside the junction. Each map is built from that geometry with
// centreline points every 0.5 m (as WOMD's); each expected type is derived in the comment next to
// it, with what the rules before these cases said. Frame: the ego at the origin heading +x at
// step 0, T = 50 steps of 0.1 s.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>

#include "interacttraj/codes/extractor.h"
#include "test_maps.h"
#include "test_util/scene_builder.h"

using namespace itraj;
using namespace itraj::codes;
using scene::AgentState;
using scene::Scene;
using scene::Vec2;
using test::SceneBuilder;
using test::codes_maps::add_lane;
using test::codes_maps::link;
constexpr double kPi = geometry::kPi;

namespace {

double deg(double d) { return d * kPi / 180.0; }

double smooth(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

// Points every 0.5 m of the curve f(s), s in [0, length] (f: arc-ish parameter -> point).
std::vector<Vec2> sample(const std::function<Vec2(double)>& f, double length) {
  std::vector<Vec2> pts;
  const int n = static_cast<int>(std::ceil(length / 0.5));
  for (int k = 0; k <= n; ++k) pts.push_back(f(length * k / n));
  return pts;
}
std::vector<Vec2> straight(Vec2 a, Vec2 b) {
  return sample([=](double s) { return a + (b - a) * (s / distance(a, b)); }, distance(a, b));
}
// The graph of y = g(x) for x in [x0, x1], in 0.5 m steps of x.
std::vector<Vec2> graph(const std::function<double(double)>& g, double x0, double x1) {
  return sample([=](double s) { return Vec2{x0 + s, g(x0 + s)}; }, x1 - x0);
}

// A vehicle at p(t); heading along the path (central differences), velocity from the builder.
SceneBuilder& path_agent(SceneBuilder& b, const std::function<Vec2(double)>& p) {
  return b.agent_from([=](double t) {
    const Vec2 d = p(t + 1e-4) - p(std::max(0.0, t - 1e-4));
    AgentState s;
    s.x_m = p(t).x;
    s.y_m = p(t).y;
    s.heading_rad = t == 0.0 && d.x > 0 && std::fabs(d.y) < 1e-12 ? 0.0 : std::atan2(d.y, d.x);
    s.valid = true;
    return s;
  });
}

Scene window_of(SceneBuilder& b) {
  Scene s = b.build();
  s.frame = scene::FrameKind::kEgoAtWindowStart;
  return s;
}

TrajectoryType type_of(const ExtractedCodes& x, size_t row) {
  return static_cast<TrajectoryType>(x.codes.vehicles[row].type);
}

// Both lane searches give the same codes and evidence on every window built here.
void expect_same_with_scan(const Scene& s) {
  const ExtractedCodes a = extract_codes_detailed(s, {}, LaneSearch::kIndexed);
  const ExtractedCodes b = extract_codes_detailed(s, {}, LaneSearch::kScan);
  EXPECT_EQ(a.codes, b.codes);
  ASSERT_EQ(a.features.size(), b.features.size());
  for (size_t i = 0; i < a.features.size(); ++i) {
    EXPECT_EQ(std::memcmp(&a.features[i].lane_lateral_m, &b.features[i].lane_lateral_m, sizeof(double)), 0);
    EXPECT_EQ(a.features[i].end_lane_id, b.features[i].end_lane_id);
  }
}

}  // namespace

// ---- A fork whose branch bends away (the WOMD fixture's south arm) ------------------------------

TEST(LaneRules, GoingStraightPastAForkWhoseBranchBendsAwayIsStraight) {
  // Lane 1 ends at x = 20 and forks into lane 2, which bends right in an S (4 m over 25 m, as the
  // fixture's lane 433 does), and lane 3, straight on; lane 2 is listed first. The ego drives
  // straight at 10 m/s 0.3 m right of the centreline (y = -0.3), to x = 49. Passing x = 20 it is
  // nearer lane 2 (0.28 m) than lane 3 (0.30 m): the route used to take lane 2 and measure the
  // ego 4 m to its left at the end, "a left lane change". The exits start together (0.02 m apart
  // < half a lane), so the fork is decided by the next 2 s: the ego follows lane 3 (offset 0.3 m)
  // and not lane 2 (up to 3.7 m): lane lateral 0, straight.
  SceneBuilder b(50, 0.1);
  b.agent_from([](double t) { return AgentState{10 * t, -0.3, 0.0, 10, 0, true}; });
  Scene s = window_of(b);
  add_lane(s, 1, straight({-100, 0}, {20, 0}));
  add_lane(s, 2, graph([](double x) { return -4 * smooth((x - 20) / 25); }, 20, 100));
  add_lane(s, 3, straight({20, 0}, {120, 0}));
  link(s, 1, 2);
  link(s, 1, 3);
  const ExtractedCodes x = extract_codes_detailed(s);
  EXPECT_EQ(x.features[0].route_lane_id, 3);
  EXPECT_NEAR(x.features[0].lane_lateral_m, 0.0, 1e-6);
  EXPECT_EQ(type_of(x, 0), TrajectoryType::kStraight);
  expect_same_with_scan(s);
}

TEST(LaneRules, TakingTheBranchThatBendsAwayIsStraight) {
  // The same fork; the ego follows lane 2's S (4 m to the right): it stays on its lanes (the
  // route takes lane 2, offset 0), and its own lateral is -4 m against less than 15 deg of net
  // heading change. Following a branch of the lane graph is not a lane change.
  SceneBuilder b(50, 0.1);
  path_agent(b, [](double t) {
    const double x = 10 * t;
    return Vec2{x, -4 * smooth((x - 20) / 25)};
  });
  Scene s = window_of(b);
  add_lane(s, 1, straight({-100, 0}, {20, 0}));
  add_lane(s, 2, graph([](double x) { return -4 * smooth((x - 20) / 25); }, 20, 100));
  add_lane(s, 3, straight({20, 0}, {120, 0}));
  link(s, 1, 3);
  link(s, 1, 2);
  const ExtractedCodes x = extract_codes_detailed(s);
  EXPECT_EQ(x.features[0].route_lane_id, 2);
  EXPECT_LT(x.features[0].lateral_m, -3.5);
  EXPECT_NEAR(x.features[0].lane_lateral_m, 0.0, 0.05);
  EXPECT_EQ(type_of(x, 0), TrajectoryType::kStraight);
  expect_same_with_scan(s);
}

// ---- A lane that bends in an S -------------------------------------------------------------------

TEST(LaneRules, SwingOfTheOffsetAlongAnSBendIsStraight) {
  // One lane that shifts 3.5 m to the left in an S between x = 20 and 35 (up to 19 deg). The ego
  // (7.75 m/s, to x = 38) takes the shift more gently, between x = 20 and 60, and the window ends
  // in the middle of it: the lane is at y = 3.5, the ego at 3.5 smooth(0.45) = 1.49, 2.0 m to the
  // lane's right, "a right lane change" by the offset alone. It ends on its own lane (end lane =
  // route lane: no change in the lane graph), and the lane's direction varies by more than 5 deg
  // along the track, so the held offset is not trusted: straight.
  SceneBuilder b(50, 0.1);
  path_agent(b, [](double t) {
    const double x = 7.75 * t;
    return Vec2{x, 3.5 * smooth((x - 20) / 40)};
  });
  Scene s = window_of(b);
  add_lane(s, 1, graph([](double x) { return 3.5 * smooth((x - 20) / 15); }, -100, 150));
  const ExtractedCodes x = extract_codes_detailed(s);
  const TrajectoryFeatures& f = x.features[0];
  EXPECT_LT(f.lane_lateral_m, -1.9);
  EXPECT_LT(f.lane_lateral_held_m, -1.75);  // the offset is held over the last second...
  EXPECT_GT(f.route_bend_rad, deg(5));      // ...against a lane that bends
  EXPECT_EQ(f.end_lane_id, 1);
  EXPECT_FALSE(f.lane_graph_change);
  EXPECT_EQ(type_of(x, 0), TrajectoryType::kStraight);
  expect_same_with_scan(s);
}

TEST(LaneRules, LaneChangeBetweenTwoSBendingLanesIsALaneChange) {
  // Two lanes that shift 3.5 m left together in an S (lane 1 at y = 0 -> 3.5, lane 2 at
  // 3.5 -> 7); the ego follows lane 1's S and moves one lane left on top of it, between 1 s and
  // 4 s. It ends on lane 2, beside its route lane 1: a change of lane in the lane graph, 3.5 m to
  // the left.
  SceneBuilder b(50, 0.1);
  path_agent(b, [](double t) {
    const double x = 10 * t;
    return Vec2{x, 3.5 * smooth((x - 20) / 15) + 3.5 * smooth((t - 1) / 3)};
  });
  Scene s = window_of(b);
  add_lane(s, 1, graph([](double x) { return 3.5 * smooth((x - 20) / 15); }, -100, 150));
  add_lane(s, 2, graph([](double x) { return 3.5 + 3.5 * smooth((x - 20) / 15); }, -100, 150));
  const ExtractedCodes x = extract_codes_detailed(s);
  EXPECT_TRUE(x.features[0].lane_graph_change);
  EXPECT_NEAR(x.features[0].lane_lateral_m, 3.5, 0.05);
  EXPECT_EQ(type_of(x, 0), TrajectoryType::kLeftLaneChange);
  expect_same_with_scan(s);
}

TEST(LaneRules, OffsetHeldAgainstAStraightLaneIsALaneChange) {
  // Only one lane of the road is mapped (y = 0, straight). The ego moves 2.6 m left between 1 s
  // and 3 s and stays there: it is still matched to lane 1 (2.6 m < 3 m), so there is no other
  // lane to have changed to, but the offset is held (>= 1.75 m over the whole last second)
  // against a lane that keeps its direction: a left lane change (into an unmapped lane).
  SceneBuilder b(50, 0.1);
  path_agent(b, [](double t) { return Vec2{10 * t, 2.6 * smooth((t - 1) / 2)}; });
  Scene s = window_of(b);
  add_lane(s, 1, straight({-100, 0}, {150, 0}));
  const ExtractedCodes x = extract_codes_detailed(s);
  EXPECT_EQ(x.features[0].end_lane_id, 1);
  EXPECT_NEAR(x.features[0].lane_lateral_held_m, 2.6, 1e-6);
  EXPECT_LT(x.features[0].route_bend_rad, deg(1));
  EXPECT_EQ(type_of(x, 0), TrajectoryType::kLeftLaneChange);
  expect_same_with_scan(s);
}

TEST(LaneRules, LaneChangeBetweenMappedLanesOfAStraightRoad) {
  // Lanes at y = 0 and y = -3.5; the ego moves to the right one between 1 s and 4 s: it ends on
  // lane 2, 3.5 m to the right of its route lane 1: a right lane change.
  SceneBuilder b(50, 0.1);
  path_agent(b, [](double t) { return Vec2{10 * t, -3.5 * smooth((t - 1) / 3)}; });
  Scene s = window_of(b);
  add_lane(s, 1, straight({-100, 0}, {150, 0}));
  add_lane(s, 2, straight({-100, -3.5}, {150, -3.5}));
  const ExtractedCodes x = extract_codes_detailed(s);
  EXPECT_TRUE(x.features[0].lane_graph_change);
  EXPECT_EQ(type_of(x, 0), TrajectoryType::kRightLaneChange);
  expect_same_with_scan(s);
}

// ---- A vehicle that leaves every lane -----------------------------------------------------------

TEST(LaneRules, DrivingOffTheRoadIntoALotIsNotALaneChange) {
  // One lane at y = 0. The ego leaves it to the right into a lot, 8 m sideways between 0.5 s and
  // 4.5 s (up to 17 deg of yaw on the way, none net). Its offset from the lane, -8 m, used to be
  // "a right lane change". No lane matches its last state and it is 8 m (> 1.5 lane widths) from
  // its route lane: off the lanes, judged by its own motion: no turn (net heading change 0), and
  // 8 m sideways is more than 1.5 lane widths (5.25 m): no lane to have changed to: straight.
  SceneBuilder b(50, 0.1);
  path_agent(b, [](double t) { return Vec2{10 * t, -8 * smooth((t - 0.5) / 4)}; });
  Scene s = window_of(b);
  add_lane(s, 1, straight({-100, 0}, {150, 0}));
  const ExtractedCodes x = extract_codes_detailed(s);
  const TrajectoryFeatures& f = x.features[0];
  EXPECT_TRUE(f.off_lanes);
  EXPECT_EQ(f.end_lane_id, -1);
  EXPECT_NEAR(f.lane_lateral_m, -8.0, 1e-6);
  EXPECT_NEAR(f.heading_change_rad, 0.0, 1e-6);
  EXPECT_EQ(type_of(x, 0), TrajectoryType::kStraight);
  expect_same_with_scan(s);
}

TEST(LaneRules, PullingOntoTheShoulderIsARightLaneChange) {
  // The same lane; the ego moves 3.5 m right onto the unmapped shoulder (or into a lane the map
  // lacks) and stays: no lane matches its last state (3.5 m > the 3 m match distance), but it is
  // within 1.5 lane widths of its route lane, so it is not off the lanes: the offset, -3.5 m
  // over the whole last second against a straight lane, is held: a right lane change.
  SceneBuilder b(50, 0.1);
  path_agent(b, [](double t) { return Vec2{10 * t, -3.5 * smooth((t - 1) / 3)}; });
  Scene s = window_of(b);
  add_lane(s, 1, straight({-100, 0}, {150, 0}));
  const ExtractedCodes x = extract_codes_detailed(s);
  EXPECT_EQ(x.features[0].end_lane_id, -1);
  EXPECT_FALSE(x.features[0].off_lanes);
  EXPECT_NEAR(x.features[0].lane_lateral_held_m, -3.5 * smooth(2.9 / 3), 1e-9);  // its least, at 3.9 s
  EXPECT_EQ(type_of(x, 0), TrajectoryType::kRightLaneChange);
  expect_same_with_scan(s);
}

TEST(LaneRules, ComingOutOfALotOntoTheRoadIsNotALaneChange) {
  // The reverse: the ego starts in a lot 8 m left of the only lane (no lane matches its first
  // state) and joins the lane. Off the lanes; 8 m of sideways motion: straight.
  SceneBuilder b(50, 0.1);
  path_agent(b, [](double t) { return Vec2{10 * t, -8 * smooth((t - 0.5) / 4)}; });
  Scene s = window_of(b);
  add_lane(s, 1, straight({-100, -8}, {150, -8}));
  const ExtractedCodes x = extract_codes_detailed(s);
  EXPECT_TRUE(x.features[0].off_lanes);
  EXPECT_TRUE(std::isnan(x.features[0].lane_lateral_m));
  EXPECT_EQ(type_of(x, 0), TrajectoryType::kStraight);
  // Without any map the same track is judged as before (no upper bound): a right lane change.
  s.map = scene::Map{};
  EXPECT_EQ(extract_codes(s).vehicles[0].type, static_cast<int>(TrajectoryType::kRightLaneChange));
}

TEST(LaneRules, LeavingTheMappedAreaAlongALaneIsNotOffTheLanes) {
  // The ego's lane ends at x = 30 without an exit (the map stops there); the ego drives on,
  // straight, to x = 49: its route follows the lane's extension, it is not off the lanes, and
  // it drives straight.
  SceneBuilder b(50, 0.1);
  b.agent_from([](double t) { return AgentState{10 * t, 0.0, 0.0, 10, 0, true}; });
  Scene s = window_of(b);
  add_lane(s, 1, straight({-100, 0}, {30, 0}));
  const ExtractedCodes x = extract_codes_detailed(s);
  EXPECT_FALSE(x.features[0].off_lanes);
  EXPECT_EQ(x.features[0].end_lane_id, -1);
  EXPECT_EQ(type_of(x, 0), TrajectoryType::kStraight);
}

// ---- A turn that ends inside the junction -------------------------------------------------------

namespace {

// Approach lane 1 along y = 0 ends at x = 10, where three movements start: 101 straight to
// x = 34, 102 left on a 12 m radius to (22, 12), 103 right on an 8 m radius to (18, -8); they
// lead to the exit lanes 201 (east), 202 (north), 203 (south). `flagged`: the movements are
// flagged junction-internal by the source (SUMO); otherwise (WOMD) they are found as junction
// lanes by the northbound lane 301 at x = 16 that crosses them all.
Scene junction_window(SceneBuilder& b, bool flagged) {
  Scene s = window_of(b);
  add_lane(s, 1, straight({-100, 0}, {10, 0}));
  add_lane(s, 101, straight({10, 0}, {34, 0}), flagged);
  add_lane(s, 102,
           sample(
               [](double a) {
                 return Vec2{10 + 12 * std::sin(a / 12), 12 - 12 * std::cos(a / 12)};
               },
               6 * kPi),
           flagged);
  add_lane(s, 103,
           sample(
               [](double a) {
                 return Vec2{10 + 8 * std::sin(a / 8), -8 + 8 * std::cos(a / 8)};
               },
               4 * kPi),
           flagged);
  add_lane(s, 201, straight({34, 0}, {134, 0}));
  add_lane(s, 202, straight({22, 12}, {22, 112}));
  add_lane(s, 203, straight({18, -8}, {18, -108}));
  link(s, 1, 101);
  link(s, 1, 102);
  link(s, 1, 103);
  link(s, 101, 201);
  link(s, 102, 202);
  link(s, 103, 203);
  if (!flagged) add_lane(s, 301, straight({16, -30}, {16, 40}));
  return s;
}

// The ego along lane 1 at v m/s, then into movement `sign` (+1 left on r = 12, -1 right on r = 8,
// 0 straight) at x = 10, and out along its exit lane.
SceneBuilder& mover(SceneBuilder& b, double v, int sign) {
  return path_agent(b, [=](double t) {
    const double s = v * t;
    if (s <= 10 || sign == 0) return Vec2{s, 0.0};
    const double r = sign > 0 ? 12.0 : 8.0, quarter = 0.5 * kPi * r;
    if (s - 10 >= quarter) return Vec2{10 + r, sign * (r + (s - 10 - quarter))};
    const double a = (s - 10) / r;
    return Vec2{10 + r * std::sin(a), sign * r * (1 - std::cos(a))};
  });
}

}  // namespace

TEST(LaneRules, LeftTurnThatEndsInsideTheJunctionIsALeftTurn) {
  // At 3 m/s the ego reaches the junction at 3.3 s and turns left on movement 102 for the rest
  // of the window: 4.7 m of a 12 m radius, 22.4 deg, 12 (1 - cos 22.4 deg) = 0.9 m sideways.
  // Below the 30 deg of a turn, and 0.9 m from the straight movement (where the route used to
  // go, the nearest exit as the ego passed lane 1's end): it used to be "straight". It ends on a
  // junction lane whose movement leaves northwards, 90 deg left of its first heading, and it has
  // turned >= 15 deg the same way: a left turn. Both for a flagged (SUMO) and a crossing (WOMD)
  // junction.
  for (bool flagged : {true, false}) {
    SceneBuilder b(50, 0.1);
    mover(b, 3.0, +1);
    const Scene s = junction_window(b, flagged);
    const ExtractedCodes x = extract_codes_detailed(s);
    const TrajectoryFeatures& f = x.features[0];
    EXPECT_NEAR(f.heading_change_rad, deg(22.4), deg(0.5)) << flagged;
    EXPECT_NEAR(f.junction_turn_rad, deg(90), 1e-6) << flagged;
    EXPECT_EQ(type_of(x, 0), TrajectoryType::kLeftTurn) << flagged;
    expect_same_with_scan(s);
  }
}

TEST(LaneRules, RightTurnThatEndsInsideTheJunctionIsARightTurn) {
  // 3 m/s into movement 103: 4.7 m of an 8 m radius = 33.7 deg right, 8 (1 - cos) = 1.35 m
  // sideways, short of the 1.75 m of rule 3 ("straight" before); the movement leaves southwards
  // (-90 deg): a right turn.
  SceneBuilder b(50, 0.1);
  mover(b, 3.0, -1);
  const Scene s = junction_window(b, false);
  const ExtractedCodes x = extract_codes_detailed(s);
  EXPECT_NEAR(x.features[0].junction_turn_rad, deg(-90), 1e-6);
  EXPECT_EQ(type_of(x, 0), TrajectoryType::kRightTurn);
  expect_same_with_scan(s);
}

TEST(LaneRules, GoingStraightIntoTheJunctionIsStraight) {
  // 3 m/s straight on into movement 101: the movement leaves eastwards (0 deg) and the ego has
  // not turned: straight.
  SceneBuilder b(50, 0.1);
  mover(b, 3.0, 0);
  const Scene s = junction_window(b, false);
  const ExtractedCodes x = extract_codes_detailed(s);
  EXPECT_EQ(type_of(x, 0), TrajectoryType::kStraight);
}

TEST(LaneRules, TurnJustBegunInsideTheJunctionIsStraight) {
  // 2.3 m/s: 1.3 m into movement 102 at the end, 6 deg of turn (< 15 deg): the movement turns,
  // the vehicle has hardly begun to: straight (and junction_turn_rad is not even looked up).
  SceneBuilder b(50, 0.1);
  mover(b, 2.3, +1);
  const Scene s = junction_window(b, true);
  const ExtractedCodes x = extract_codes_detailed(s);
  EXPECT_TRUE(std::isnan(x.features[0].junction_turn_rad));
  EXPECT_EQ(type_of(x, 0), TrajectoryType::kStraight);
}

TEST(LaneRules, CompletedTurnIsStillJudgedByItsOwnMotion) {
  // 8 m/s: through the 90 deg left movement and 12 m up the north arm. Rule 3 (heading change
  // 90 deg, lateral 12 + 12 m to the left) decides before any lane is read: a left turn.
  SceneBuilder b(50, 0.1);
  mover(b, 8.0, +1);
  const Scene s = junction_window(b, true);
  const ExtractedCodes x = extract_codes_detailed(s);
  EXPECT_EQ(type_of(x, 0), TrajectoryType::kLeftTurn);
  EXPECT_TRUE(std::isnan(x.features[0].junction_turn_rad));  // ends on the north arm, not in the junction
}
