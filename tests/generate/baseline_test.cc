// The codes-only baseline on hand-built maps: where vehicles start, where they end, how fast
// they go, and that Psi of the result gives back the codes it was made from.
#include "interacttraj/generate/baseline.h"

#include <gtest/gtest.h>

#include <thread>

#include <algorithm>
#include <cmath>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/core/error.h"
#include "interacttraj/generate/generator.h"
#include "interacttraj/geometry/polygon.h"
#include "interacttraj/geometry/polyline.h"
#include "interacttraj/mapgen/builder.h"
#include "test_util/scene_builder.h"

namespace itraj::generate {
namespace {

using codes::CodeOptions;
using codes::SceneCodes;
using codes::TrajectoryType;
using codes::VehicleCode;
using geometry::kPi;
using geometry::Vec2;

constexpr int kT = 50;         // 5 s at 0.1 s
constexpr double kLast = 4.9;  // time of the last step

VehicleCode vehicle(int region, int distance, int direction, std::array<int, 6> speed, TrajectoryType type) {
  VehicleCode v;
  v.region = region;
  v.distance = distance;
  v.direction = direction;
  v.speed = speed;
  v.type = static_cast<int>(type);
  return v;
}

VehicleCode ego(std::array<int, 6> speed, TrajectoryType type = TrajectoryType::kStraight) {
  return vehicle(codes::kEgoRegion, 0, 0, speed, type);
}

// Interaction codes all kMissing (the ego row all zeros, as Psi writes it): no interaction
// information, so only the type, overlaps, clearance and snap distance choose among candidates.
SceneCodes make_codes(std::vector<VehicleCode> vehicles) {
  SceneCodes c;
  c.vehicles = std::move(vehicles);
  c.interactions.resize(c.vehicles.size());
  for (size_t i = 1; i < c.interactions.size(); ++i) {
    c.interactions[i].distance.fill(codes::kMissing);
    c.interactions[i].region.fill(codes::kMissing);
  }
  return c;
}

const scene::Lane* lane_by_id(const scene::Map& m, int64_t id) {
  for (const auto& l : m.lanes) {
    if (l.id == id) return &l;
  }
  return nullptr;
}

// A straight 3-lane road along +x (lanes 3.5 m wide): lane 1 at y = 0 (the ego's), lane 2 at
// y = -3.5 (right), lane 3 at y = +3.5 (left). Neighbour lists filled unless `neighbours` is false.
scene::Map three_lane_road(bool neighbours = true) {
  scene::Map m = test::SceneBuilder()
                     .lane(1, {{-100, 0}, {0, 0}, {100, 0}, {200, 0}})
                     .lane(2, {{-100, -3.5}, {200, -3.5}})
                     .lane(3, {{-100, 3.5}, {200, 3.5}})
                     .build()
                     .map;
  if (neighbours) {
    m.lanes[0].left_neighbors = {3};
    m.lanes[0].right_neighbors = {2};
    m.lanes[1].left_neighbors = {1};
    m.lanes[2].right_neighbors = {1};
  }
  return m;
}

// The procedural road of map code [3, 2, 0, 0, -1, 2] (mapgen::build_map): three eastbound lanes
// 101 (y = -3.5), 102 (y = 0, the ego's) and 103 (y = +3.5), two westbound ones at y = 7 and
// 10.5, all from x = -80 to 120 with neighbour lists.
scene::Map three_lane_procedural_road() {
  return mapgen::build_map(codes::MapCode::from_array({3, 2, 0, 0, -1, 2}), CodeOptions{});
}

codes::InteractionCode interaction(std::array<int, 5> distance, std::array<int, 5> region) {
  codes::InteractionCode ic;
  ic.distance = distance;
  ic.region = region;
  return ic;
}

// Steps at which the boxes (4.5 m x 1.9 m, the baseline's) of agents a and b overlap.
int overlapping_steps(const scene::Scene& s, size_t a, size_t b) {
  int n = 0;
  for (size_t t = 0; t < s.agents[a].states.size(); ++t) {
    const auto& p = s.agents[a].states[t];
    const auto& q = s.agents[b].states[t];
    if (!p.valid || !q.valid) continue;
    const geometry::OrientedBox bp{p.position(), p.heading_rad, s.agents[a].length_m, s.agents[a].width_m};
    const geometry::OrientedBox bq{q.position(), q.heading_rad, s.agents[b].length_m, s.agents[b].width_m};
    n += geometry::box_iou(bp, bq) > 0;
  }
  return n;
}

// Fraction of the samples where Psi's interaction field of row `row` equals the requested one.
double agreement(const std::array<int, 5>& got, const std::array<int, 5>& want) {
  int n = 0;
  for (size_t k = 0; k < 5; ++k) n += got[k] == want[k];
  return n / 5.0;
}

std::vector<Vec2> arc(Vec2 centre, double radius, double from_rad, double to_rad, int segments) {
  std::vector<Vec2> pts;
  for (int i = 0; i <= segments; ++i) {
    const double a = from_rad + (to_rad - from_rad) * i / segments;
    pts.push_back(centre + Vec2{std::cos(a), std::sin(a)} * radius);
  }
  return pts;
}

// A 4-way intersection, right-hand traffic. The ego's approach (lane 10) runs east along y = 0 to
// x = 30; the crossing road runs north at x = 42 (northbound) and south at x = 38.5 (southbound).
// Connectors out of lane 10: 11 straight to (50, 0), 12 a left quarter circle of radius 12 about
// (30, 12) ending at (42, 12) heading north, 13 a right quarter circle of radius 8.5 about
// (30, -8.5) ending at (38.5, -8.5) heading south. Exits: 14 east, 15 north, 16 south. Also the
// westbound lane of the ego's road (20, y = 3.5) and the crossing road's approaches (21, 22).
scene::Map intersection() {
  test::SceneBuilder b;
  b.lane(10, {{-60, 0}, {30, 0}}, {11, 12, 13})
      .lane(11, {{30, 0}, {50, 0}}, {14}, {10})
      .lane(12, arc({30, 12}, 12, -kPi / 2, 0, 24), {15}, {10})
      .lane(13, arc({30, -8.5}, 8.5, kPi / 2, 0, 24), {16}, {10})
      .lane(14, {{50, 0}, {150, 0}}, {}, {11})
      .lane(15, {{42, 12}, {42, 110}}, {}, {12})
      .lane(16, {{38.5, -8.5}, {38.5, -110}}, {}, {13})
      .lane(20, {{150, 3.5}, {-60, 3.5}})
      .lane(21, {{42, -110}, {42, -8.5}})
      .lane(22, {{38.5, 110}, {38.5, 12}});
  scene::Map m = b.build().map;
  // Junction lanes (the map code counts the crossing road through them).
  for (auto& l : m.lanes) l.is_junction_internal = l.id >= 11 && l.id <= 13;
  return m;
}

TEST(Baseline, StraightVehicleInFrontAtDistanceBinOneEndsWhereExpected) {
  // V2: front (region 0), distance bin 1 (15..30 m -> centre 22.5 m), same direction, speed bin 4
  // (10..12.5 m/s -> 11.25 m/s) throughout. Target (22.5, 0) lies on lane 1, so it is placed
  // there; it drives 11.25 * 4.9 = 55.125 m along +x and ends at (77.625, 0).
  const SceneCodes c =
      make_codes({ego({4, 4, 4, 4, 4, 4}), vehicle(0, 1, 0, {4, 4, 4, 4, 4, 4}, TrajectoryType::kStraight)});
  BaselineReport rep;
  const scene::Scene s = generate_baseline(c, three_lane_road(), CodeOptions{}, {}, &rep);
  ASSERT_EQ(s.agents.size(), 2u);
  EXPECT_EQ(s.num_steps, kT);
  EXPECT_DOUBLE_EQ(s.dt_s, 0.1);
  EXPECT_EQ(s.frame, scene::FrameKind::kEgoAtWindowStart);
  const auto& e = s.agents[0].states;
  EXPECT_EQ(e[0].x_m, 0.0);
  EXPECT_EQ(e[0].y_m, 0.0);
  EXPECT_EQ(e[0].heading_rad, 0.0);
  const auto& v = s.agents[1].states;
  EXPECT_NEAR(v[0].x_m, 22.5, 1e-9);
  EXPECT_NEAR(v[0].y_m, 0.0, 1e-9);
  EXPECT_NEAR(v.back().x_m, 22.5 + 11.25 * kLast, 1e-6);
  EXPECT_NEAR(v.back().y_m, 0.0, 1e-9);
  EXPECT_NEAR(v.back().heading_rad, 0.0, 1e-9);
  EXPECT_NEAR(v[20].vx_mps, 11.25, 1e-9);
  EXPECT_TRUE(v.back().valid);
  EXPECT_DOUBLE_EQ(s.agents[1].length_m, 4.5);
  EXPECT_DOUBLE_EQ(s.agents[1].width_m, 1.9);
  EXPECT_EQ(rep.vehicles[1].placement, Placement::kLane);
  EXPECT_EQ(rep.vehicles[1].lane_id, 1);
  EXPECT_TRUE(rep.vehicles[1].bins_preserved);
  EXPECT_EQ(rep.num_free(), 0);
  // Psi gives the codes back (region, distance, direction, speeds, type; the ego row too).
  const SceneCodes back = codes::extract_codes(s);
  ASSERT_EQ(back.vehicles.size(), 2u);
  EXPECT_EQ(back.vehicles[0], c.vehicles[0]);
  EXPECT_EQ(back.vehicles[1], c.vehicles[1]);
}

TEST(Baseline, SpeedsFollowTheBinsAndSetTheDistanceTravelled) {
  // Bins [2, 2, 4, 4, 4, 4]: 6.25 m/s at 0 and 1 s, 11.25 m/s at 2, 3, 4 and 4.9 s. The monotone
  // cubic has zero slope at every knot here (flat neighbours), so on [1, 2] s it is
  // 6.25 + 5 (3u^2 - 2u^3): 8.75 m/s at 1.5 s, and its integral over that second is 8.75 m.
  // Distance: 6.25 * 1 + 8.75 + 11.25 * 2.9 = 47.625 m (trapezoidal steps: error << 1 cm).
  const SceneCodes c = make_codes({ego({2, 2, 4, 4, 4, 4})});
  const scene::Scene s = generate_baseline(c, three_lane_road(), CodeOptions{});
  const auto& e = s.agents[0].states;
  EXPECT_NEAR(e[10].vx_mps, 6.25, 1e-9);
  EXPECT_NEAR(e[15].vx_mps, 8.75, 1e-9);
  EXPECT_NEAR(e[20].vx_mps, 11.25, 1e-9);
  EXPECT_NEAR(e[49].vx_mps, 11.25, 1e-9);
  EXPECT_NEAR(e[10].x_m, 6.25, 1e-9);
  EXPECT_NEAR(e.back().x_m, 47.625, 0.01);
  for (int t = 1; t < kT; ++t) EXPECT_GE(e[static_cast<size_t>(t)].x_m, e[static_cast<size_t>(t - 1)].x_m);
  EXPECT_EQ(codes::extract_codes(s).vehicles[0].speed, c.vehicles[0].speed);
}

TEST(Baseline, RightLaneChangeEndsOneLaneWidthRight) {
  // V2 placed at (22.5, 0) on lane 1; its right neighbour (lane 2) is 3.5 m to the right. The
  // lateral offset runs 0 -> -3.5 m between 1 s and 4 s, so at 4.9 s it is at y = -3.5 with
  // heading 0 again, and at 2.5 s (u = 1/2 of the quintic) halfway, y = -1.75.
  for (const bool neighbours : {true, false}) {
    SCOPED_TRACE(neighbours ? "neighbour lists" : "geometric neighbour search");
    const SceneCodes c =
        make_codes({ego({4, 4, 4, 4, 4, 4}), vehicle(0, 1, 0, {4, 4, 4, 4, 4, 4}, TrajectoryType::kRightLaneChange)});
    BaselineReport rep;
    const scene::Scene s = generate_baseline(c, three_lane_road(neighbours), CodeOptions{}, {}, &rep);
    const auto& v = s.agents[1].states;
    EXPECT_NEAR(v[0].y_m, 0.0, 1e-9);
    EXPECT_NEAR(v[10].y_m, 0.0, 1e-9);
    EXPECT_NEAR(v[25].y_m, -1.75, 1e-9);
    EXPECT_NEAR(v[40].y_m, -3.5, 1e-9);
    EXPECT_NEAR(v.back().y_m, -3.5, 1e-9);
    EXPECT_NEAR(v.back().x_m, 22.5 + 11.25 * kLast, 1e-6);
    EXPECT_NEAR(v.back().heading_rad, 0.0, 1e-9);
    EXPECT_LT(v[25].heading_rad, 0.0);  // heading right while moving right
    EXPECT_TRUE(rep.vehicles[1].neighbor_lane_found);
    EXPECT_NEAR(rep.vehicles[1].lane_change_offset_m, -3.5, 1e-9);
    const SceneCodes back = codes::extract_codes(s);
    EXPECT_EQ(back.vehicles[1].type, static_cast<int>(TrajectoryType::kRightLaneChange));
    EXPECT_EQ(back.vehicles[1].region, 0);
    EXPECT_EQ(back.vehicles[1].direction, 0);
  }
}

TEST(Baseline, LaneChangeWithoutNeighbourLaneShiftsByOneLaneWidth) {
  // One lane only: no neighbour on the left, so the left change shifts by lane_width_m = 3.5 m.
  const scene::Map m = test::SceneBuilder().lane(1, {{-100, 0}, {200, 0}}).build().map;
  const SceneCodes c = make_codes({ego({4, 4, 4, 4, 4, 4}, TrajectoryType::kLeftLaneChange)});
  BaselineReport rep;
  const scene::Scene s = generate_baseline(c, m, CodeOptions{}, {}, &rep);
  EXPECT_NEAR(s.agents[0].states.back().y_m, 3.5, 1e-9);
  EXPECT_FALSE(rep.vehicles[0].neighbor_lane_found);
  EXPECT_EQ(rep.num_missing_neighbors(), 1);
  EXPECT_EQ(codes::extract_codes(s).vehicles[0].type, static_cast<int>(TrajectoryType::kLeftLaneChange));
}

TEST(Baseline, StopStaysWhereItWasPlaced) {
  // V2: back (region 3, bearing 180 deg), distance bin 0 (7.5 m): (-7.5, 0) on lane 1; stop.
  const SceneCodes c =
      make_codes({ego({4, 4, 4, 4, 4, 4}), vehicle(3, 0, 0, {0, 0, 0, 0, 0, 0}, TrajectoryType::kStop)});
  const scene::Scene s = generate_baseline(c, three_lane_road(), CodeOptions{});
  const auto& v = s.agents[1].states;
  for (const auto& st : v) {
    EXPECT_TRUE(st.valid);
    EXPECT_NEAR(st.x_m, -7.5, 1e-9);
    EXPECT_NEAR(st.y_m, 0.0, 1e-9);
    EXPECT_EQ(st.vx_mps, 0.0);
    EXPECT_EQ(st.vy_mps, 0.0);
    EXPECT_NEAR(st.heading_rad, 0.0, 1e-12);
  }
  const SceneCodes back = codes::extract_codes(s);
  EXPECT_EQ(back.vehicles[1], c.vehicles[1]);
}

TEST(Baseline, LeftTurnFollowsTheConnectorAndEndsHeadingNorth) {
  // The ego (speed bin 4, 11.25 m/s, 55.125 m) drives 30 m to the junction, takes the left
  // connector 12 (not the straight 11 nor the right 13) and goes on north on lane 15 at x = 42:
  // it ends at y = 12 + (55.125 - 30 - L12) heading +90 deg, L12 the connector's polyline length.
  const scene::Map m = intersection();
  const double l12 = geometry::polyline_length(lane_by_id(m, 12)->centerline);
  ASSERT_NEAR(l12, 12 * kPi / 2, 0.02);
  // V2: front, bin 1 (22.5 m, on lane 10), 8.75 m/s (bin 3): 42.875 m, also turning left:
  // 7.5 m to the junction, the connector, then 42.875 - 7.5 - L12 north of y = 12.
  const SceneCodes c = make_codes({ego({4, 4, 4, 4, 4, 4}, TrajectoryType::kLeftTurn),
                                   vehicle(0, 1, 0, {3, 3, 3, 3, 3, 3}, TrajectoryType::kLeftTurn)});
  BaselineReport rep;
  const scene::Scene s = generate_baseline(c, m, CodeOptions{}, {}, &rep);
  const auto& e = s.agents[0].states.back();
  EXPECT_NEAR(e.x_m, 42.0, 1e-9);
  EXPECT_NEAR(e.y_m, 12 + (11.25 * kLast - 30 - l12), 1e-6);
  EXPECT_NEAR(e.heading_rad, kPi / 2, 1e-9);
  const auto& v = s.agents[1].states.back();
  EXPECT_NEAR(v.x_m, 42.0, 1e-9);
  EXPECT_NEAR(v.y_m, 12 + (8.75 * kLast - 7.5 - l12), 1e-6);
  EXPECT_NEAR(v.heading_rad, kPi / 2, 1e-9);
  EXPECT_TRUE(rep.vehicles[0].turn_found);
  EXPECT_TRUE(rep.vehicles[1].turn_found);
  const codes::ExtractedCodes back = codes::extract_codes_detailed(s);
  EXPECT_EQ(back.codes.vehicles[0].type, static_cast<int>(TrajectoryType::kLeftTurn));
  EXPECT_EQ(back.codes.vehicles[1].type, static_cast<int>(TrajectoryType::kLeftTurn));
  EXPECT_EQ(back.codes.vehicles[1].region, 0);
  EXPECT_EQ(back.codes.vehicles[1].distance, 1);
  EXPECT_EQ(back.codes.vehicles[1].direction, 0);
}

TEST(Baseline, LanesSharingAnIdAreReadAsTheFirstUsableOne) {
  // Lane id 12 (the left connector) three times: first as a one-point lane far away (not
  // usable), then the connector itself, then last with the right connector's geometry. Exit links
  // to 12 lead to the first usable lane with the id, the left connector: the ego still turns
  // left onto lane 15 (x = 42, heading north), as on the map without the copies.
  scene::Map m = intersection();
  const scene::Lane left = *lane_by_id(m, 12);
  scene::Lane stub = left, late = *lane_by_id(m, 13);
  stub.centerline = {{500, 500}};
  late.id = 12;
  m.lanes.insert(m.lanes.begin(), stub);
  m.lanes.push_back(late);
  const SceneCodes c = make_codes({ego({4, 4, 4, 4, 4, 4}, TrajectoryType::kLeftTurn)});
  BaselineReport rep;
  const scene::Scene s = generate_baseline(c, m, CodeOptions{}, {}, &rep);
  const auto& e = s.agents[0].states.back();
  EXPECT_NEAR(e.x_m, 42.0, 1e-9);
  EXPECT_NEAR(e.y_m, 12 + (11.25 * kLast - 30 - geometry::polyline_length(left.centerline)), 1e-6);
  EXPECT_NEAR(e.heading_rad, kPi / 2, 1e-9);
  EXPECT_TRUE(rep.vehicles[0].turn_found);
  EXPECT_EQ(s.agents[0].states, generate_baseline(c, intersection(), CodeOptions{}).agents[0].states);
}

TEST(Baseline, RightTurnAndStraightPickTheirConnectors) {
  // Right turn: 30 m, connector 13 (radius 8.5), then south on lane 16 at x = 38.5, heading -90.
  // Straight: through connector 11 onto lane 14, still on y = 0 at x = 55.125.
  const scene::Map m = intersection();
  const double l13 = geometry::polyline_length(lane_by_id(m, 13)->centerline);
  const scene::Scene r =
      generate_baseline(make_codes({ego({4, 4, 4, 4, 4, 4}, TrajectoryType::kRightTurn)}), m, CodeOptions{});
  EXPECT_NEAR(r.agents[0].states.back().x_m, 38.5, 1e-9);
  EXPECT_NEAR(r.agents[0].states.back().y_m, -8.5 - (11.25 * kLast - 30 - l13), 1e-6);
  EXPECT_NEAR(r.agents[0].states.back().heading_rad, -kPi / 2, 1e-9);
  EXPECT_EQ(codes::extract_codes(r).vehicles[0].type, static_cast<int>(TrajectoryType::kRightTurn));
  const scene::Scene st = generate_baseline(make_codes({ego({4, 4, 4, 4, 4, 4})}), m, CodeOptions{});
  EXPECT_NEAR(st.agents[0].states.back().x_m, 11.25 * kLast, 1e-6);
  EXPECT_NEAR(st.agents[0].states.back().y_m, 0.0, 1e-9);
  EXPECT_EQ(codes::extract_codes(st).vehicles[0].type, static_cast<int>(TrajectoryType::kStraight));
}

TEST(Baseline, PerpendicularVehicleGoesOnTheCrossingLaneOfItsDirection) {
  // V2: front left (region 5, bearings [30, 90) deg), bin 2 ([30, 45) m): target (18.75, 32.48)
  // at the centres. Direction perpendicular down (3, heading -90): the only southbound lanes are
  // 22 (x = 38.5, y 110 -> 12) and the connector 13. No fitting lane passes within
  // max_snap_distance_m = 10 m of the target (lane 22 is 19.75 m away), so the lane points inside
  // the cell are scanned (1 m apart): on x = 38.5 the cell is 38.5 tan 30 = 22.23 <= y <
  // sqrt(45^2 - 38.5^2) = 23.30, and lane 22's points lie on whole metres of y: (38.5, 23).
  const scene::Map m = intersection();
  const SceneCodes c =
      make_codes({ego({4, 4, 4, 4, 4, 4}), vehicle(5, 2, 3, {2, 2, 2, 2, 2, 2}, TrajectoryType::kStraight)});
  BaselineReport rep;
  const scene::Scene s = generate_baseline(c, m, CodeOptions{}, {}, &rep);
  EXPECT_EQ(rep.vehicles[1].placement, Placement::kLane);
  EXPECT_EQ(rep.vehicles[1].lane_id, 22);
  EXPECT_TRUE(rep.vehicles[1].bins_preserved);
  EXPECT_NEAR(s.agents[1].states[0].x_m, 38.5, 1e-9);
  EXPECT_NEAR(s.agents[1].states[0].y_m, 23.0, 1e-9);
  EXPECT_NEAR(s.agents[1].states[0].heading_rad, -kPi / 2, 1e-9);
  EXPECT_EQ(codes::extract_codes(s).vehicles[1], c.vehicles[1]);

  // Without lane 22 nothing southbound is left in the cell (the connector 13 is at y < 0): free
  // placement at the target, heading -90, moving 6.25 m/s (bin 2) towards -y.
  scene::Map no22 = m;
  no22.lanes.erase(
      std::remove_if(no22.lanes.begin(), no22.lanes.end(), [](const scene::Lane& l) { return l.id == 22; }),
      no22.lanes.end());
  const scene::Scene f = generate_baseline(c, no22, CodeOptions{}, {}, &rep);
  const Vec2 target = Vec2{std::cos(kPi / 3), std::sin(kPi / 3)} * 37.5;
  EXPECT_EQ(rep.vehicles[1].placement, Placement::kFree);
  EXPECT_NEAR(f.agents[1].states[0].x_m, target.x, 1e-9);
  EXPECT_NEAR(f.agents[1].states[0].y_m, target.y, 1e-9);
  EXPECT_NEAR(f.agents[1].states[0].heading_rad, -kPi / 2, 1e-9);
  EXPECT_NEAR(f.agents[1].states.back().y_m, target.y - 6.25 * kLast, 1e-6);
  EXPECT_EQ(codes::extract_codes(f).vehicles[1].direction, 3);
}

TEST(Baseline, SecondVehicleWithTheSameCodeStartsClearOfTheFirst) {
  // Two identical rows (front, bin 1, straight, no interaction code). The first takes its target
  // (22.5, 0). For the second, every candidate with the bins costs 0.01 per metre of snap; on lane
  // 1 the slides by 1.5, 3 and 4.5 m leave the inflated 5.5 m start boxes overlapping (+0.5), +6
  // m (28.5) is clear: 0.06. The foot on the right lane (22.5, -3.5) is clear and 3.5 m from the
  // target: 0.035, the cheapest (the left lane ties, but comes later in the map).
  const VehicleCode v = vehicle(0, 1, 0, {4, 4, 4, 4, 4, 4}, TrajectoryType::kStraight);
  const scene::Scene s =
      generate_baseline(make_codes({ego({4, 4, 4, 4, 4, 4}), v, v}), three_lane_road(), CodeOptions{});
  EXPECT_NEAR(s.agents[1].states[0].x_m, 22.5, 1e-9);
  EXPECT_NEAR(s.agents[2].states[0].x_m, 22.5, 1e-9);
  EXPECT_NEAR(s.agents[2].states[0].y_m, -3.5, 1e-9);
  // On a one-lane road the slide it is: +6 m, (28.5, 0), the boxes 6 m apart do not touch.
  const scene::Map one = test::SceneBuilder().lane(1, {{-100, 0}, {200, 0}}).build().map;
  const scene::Scene s1 = generate_baseline(make_codes({ego({4, 4, 4, 4, 4, 4}), v, v}), one, CodeOptions{});
  EXPECT_NEAR(s1.agents[2].states[0].x_m, 28.5, 1e-9);
  EXPECT_NEAR(s1.agents[2].states[0].y_m, 0.0, 1e-9);
  const geometry::OrientedBox a{{22.5, 0}, 0, 4.5, 1.9}, b{{28.5, 0}, 0, 4.5, 1.9};
  EXPECT_EQ(geometry::box_iou(a, b), 0.0);
}

TEST(Baseline, OvertakerOfTheInterpretExamplePassesInTheNextLaneWithoutTouchingTheEgo) {
  // `interpret --text "The ego drives straight in the middle lane of a three-lane road. A red car
  // behind it on the left overtakes it and ends up in front."` gives these codes. The ego drives
  // 11.25 m/s (bin 4) along y = 0; V2 starts back (region 3) within 15 m and drives 13.75 m/s
  // (bin 5): it gains 2.5 m/s. The code asks for regions [3, 3, 0, 0, 0] at 0..4 s, all within
  // 15 m.
  const scene::Map m = three_lane_procedural_road();
  SceneCodes c = make_codes({ego({4, 4, 4, 4, 4, 4}), vehicle(3, 0, 0, {5, 5, 5, 5, 5, 5}, TrajectoryType::kStraight)});
  c.interactions[1] = interaction({0, 0, 0, 0, 0}, {3, 3, 0, 0, 0});
  BaselineReport rep;
  const scene::Scene s = generate_baseline(c, m, CodeOptions{}, {}, &rep);
  // On the ego's lane every start with the bins (x in [-13.5, -1.5]) runs into the ego: gap
  // 13.5 m or less, closed at 2.5 m/s within 4.9 s, so 100 per overlapping step. On a side lane
  // (y = -+3.5) the region of x is: 3 below -6.06 (= -3.5 / tan 30), 4 / 2 up to 0, 5 / 1 up to
  // +6.06. Starts x0 = -7.5 + 1.5 k; x(t) = x0 + 2.5 t; cost per sample 1 for a region off by
  // one, 1.5 off by two, 2 off by three:
  //   x0 = -7.5:  -7.5 -5 -2.5 0 2.5   -> regions 3 4 4 4 5: 0 + 1 + 1.5 + 1.5 + 1 = 5
  //   x0 = -9:    -9 -6.5 -4 -1.5 1    -> 3 3 4 4 5:          0 + 0 + 1.5 + 1.5 + 1 = 4
  //   x0 = -10.5: ... -3 -0.5          -> 3 3 4 4 4:          4.5;  x0 = -12, -13.5: 5
  // plus 0.01 per metre of snap from the target (-7.5, 0): x0 = -9 costs 4.038. The speed
  // fractions 0.2 and 0.8 (1.75 and 3.25 m/s gained) do no better than 4.0 + 0.25. Both side
  // lanes tie; lane 101 (right) comes first in the map: regions 3 3 2 2 1.
  const auto& v = s.agents[1].states;
  const auto& e = s.agents[0].states;
  EXPECT_NEAR(v[0].x_m, -9.0, 1e-9);
  EXPECT_NEAR(v[0].y_m, -3.5, 1e-9);
  EXPECT_EQ(rep.vehicles[1].lane_id, 101);
  EXPECT_EQ(rep.vehicles[1].overlap_steps, 0);
  EXPECT_NEAR(rep.vehicles[1].cost, 4.0 + 0.01 * std::hypot(1.5, 3.5), 1e-9);
  EXPECT_EQ(overlapping_steps(s, 0, 1), 0);
  // In the other lane the whole time, and it does pass: behind at 0 s, level, ahead at the end.
  int level = 0;
  for (size_t t = 0; t < v.size(); ++t) {
    EXPECT_NEAR(v[t].y_m - e[t].y_m, -3.5, 1e-9) << "step " << t;
    level += std::fabs(v[t].x_m - e[t].x_m) < 4.5;
  }
  EXPECT_GT(level, 0);
  EXPECT_GT(v.back().x_m, e.back().x_m);
  // Psi of the result: the vehicle code back as requested, the interaction distances all kept,
  // the regions [3, 3, 2, 2, 1]: 2 of 5 equal to the request, and at 4 s front right (1), i.e.
  // it ends up ahead.
  const SceneCodes back = codes::extract_codes(s);
  EXPECT_EQ(back.vehicles[1], c.vehicles[1]);
  EXPECT_EQ(back.interactions[1].distance, c.interactions[1].distance);
  EXPECT_EQ(back.interactions[1].region, (std::array<int, 5>{3, 3, 2, 2, 1}));
  EXPECT_DOUBLE_EQ(agreement(back.interactions[1].region, c.interactions[1].region), 0.4);
  EXPECT_EQ(rep.vehicles[1].interaction_samples, 5);
  EXPECT_EQ(rep.vehicles[1].interaction_mismatches, 3);

  // Without the interaction codes the cheapest start is the target itself, in the ego's lane:
  // it drives through the ego (the old baseline's picture), which the overlap term now forbids
  // wherever another lane is free: the choice falls on the right lane's foot (-7.5, -3.5).
  BaselineOptions no_interactions;
  no_interactions.use_interaction_codes = false;
  const scene::Scene n = generate_baseline(c, m, CodeOptions{}, no_interactions, &rep);
  EXPECT_NEAR(n.agents[1].states[0].x_m, -7.5, 1e-9);
  EXPECT_NEAR(n.agents[1].states[0].y_m, -3.5, 1e-9);
  EXPECT_EQ(overlapping_steps(n, 0, 1), 0);
}

TEST(Baseline, OvertakerWithConsistentCodesReproducesThemExactly) {
  // A faster overtaker: V2 at 16.25 m/s (bin 6), 5 m/s more than the ego, regions [3, 3, 4, 5, 0]
  // (back, back, back left, front left, front) within 15 m: a pass on the left. On lane 103
  // (y = 3.5), x0 = -12: x = -12 -7 -2 3 8 at 0..4 s: bearings 164, 153, 120, 49, 24 deg ->
  // regions 3 3 4 5 0, all within 15 m: cost 0 + 0.01 * hypot(4.5, 3.5). x0 = -13.5 also
  // matches (-13.5 -8.5 -3.5 1.5 6.5) but starts farther from the target; x0 = -10.5 is at
  // -5.5 (region 4) at 1 s. On the right lane the regions would be 3 3 2 1 0.
  const scene::Map m = three_lane_procedural_road();
  SceneCodes c = make_codes({ego({4, 4, 4, 4, 4, 4}), vehicle(3, 0, 0, {6, 6, 6, 6, 6, 6}, TrajectoryType::kStraight)});
  c.interactions[1] = interaction({0, 0, 0, 0, 0}, {3, 3, 4, 5, 0});
  BaselineReport rep;
  const scene::Scene s = generate_baseline(c, m, CodeOptions{}, {}, &rep);
  EXPECT_NEAR(s.agents[1].states[0].x_m, -12.0, 1e-9);
  EXPECT_NEAR(s.agents[1].states[0].y_m, 3.5, 1e-9);
  EXPECT_EQ(rep.vehicles[1].lane_id, 103);
  EXPECT_DOUBLE_EQ(rep.vehicles[1].speed_fraction, 0.5);
  EXPECT_EQ(rep.vehicles[1].interaction_mismatches, 0);
  EXPECT_EQ(overlapping_steps(s, 0, 1), 0);
  const SceneCodes back = codes::extract_codes(s);
  EXPECT_EQ(back.vehicles[1], c.vehicles[1]);
  EXPECT_EQ(back.interactions[1], c.interactions[1]);
  EXPECT_DOUBLE_EQ(agreement(back.interactions[1].region, c.interactions[1].region), 1.0);
}

TEST(Baseline, FollowerStaysBehindTheEgoInItsLane) {
  // V2 back (region 3) within 15 m at the ego's speed (bin 4), interaction regions 3 and bins 0
  // throughout: at the target (-7.5, 0), on the ego's lane, the gap stays 7.5 m (boxes 4.5 m long
  // never touch) and every sample matches: cost 0, the cheapest of all.
  const scene::Map m = three_lane_procedural_road();
  SceneCodes c = make_codes({ego({4, 4, 4, 4, 4, 4}), vehicle(3, 0, 0, {4, 4, 4, 4, 4, 4}, TrajectoryType::kStraight)});
  c.interactions[1] = interaction({0, 0, 0, 0, 0}, {3, 3, 3, 3, 3});
  BaselineReport rep;
  const scene::Scene s = generate_baseline(c, m, CodeOptions{}, {}, &rep);
  const auto& v = s.agents[1].states;
  const auto& e = s.agents[0].states;
  EXPECT_EQ(rep.vehicles[1].lane_id, 102);
  for (size_t t = 0; t < v.size(); ++t) {
    EXPECT_NEAR(v[t].y_m, 0.0, 1e-9);
    EXPECT_NEAR(e[t].x_m - v[t].x_m, 7.5, 1e-9);
  }
  EXPECT_EQ(overlapping_steps(s, 0, 1), 0);
  EXPECT_NEAR(rep.vehicles[1].cost, 0.0, 1e-9);
  const SceneCodes back = codes::extract_codes(s);
  EXPECT_EQ(back.vehicles[1], c.vehicles[1]);
  EXPECT_EQ(back.interactions[1], c.interactions[1]);
}

TEST(Baseline, WhereEveryStartCollidesTheFewestOverlappingStepsWin) {
  // One lane, V2 back within 15 m and 2.5 m/s faster than the ego, no interaction code: every
  // start with the bins (x0 = -13.5 .. -1.5 in 1.5 m steps) catches up with the ego. From -13.5
  // the gap 13.5 m shrinks to 4.5 m (bumper to bumper) at 3.6 s: the boxes overlap at steps 37 to
  // 49, 13 steps, fewer than from any other start; the report records them.
  const scene::Map one = test::SceneBuilder().lane(1, {{-100, 0}, {200, 0}}).build().map;
  const SceneCodes c =
      make_codes({ego({4, 4, 4, 4, 4, 4}), vehicle(3, 0, 0, {5, 5, 5, 5, 5, 5}, TrajectoryType::kStraight)});
  BaselineReport rep;
  const scene::Scene s = generate_baseline(c, one, CodeOptions{}, {}, &rep);
  EXPECT_NEAR(s.agents[1].states[0].x_m, -13.5, 1e-9);
  EXPECT_EQ(rep.vehicles[1].overlap_steps, 13);
  EXPECT_EQ(overlapping_steps(s, 0, 1), 13);
  EXPECT_EQ(rep.num_overlapping_tracks(), 1);
  EXPECT_TRUE(rep.vehicles[1].type_reproduced);
}

TEST(Baseline, RejectsOutOfRangeInteractionCodesNamingTheField) {
  // I2 = [d0..d4 | p0..p4]: p2 = 6 is field 7 (regions are 0..5); d1 = 4 is field 1 (bins 0..3).
  SceneCodes c = make_codes({ego({4, 4, 4, 4, 4, 4}), vehicle(0, 1, 0, {4, 4, 4, 4, 4, 4}, TrajectoryType::kStraight)});
  c.interactions[1] = interaction({1, 1, 1, 1, 1}, {0, 0, 6, 0, 0});
  try {
    (void)generate_baseline(c, three_lane_road(), CodeOptions{});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("I2[7]"), std::string::npos) << e.what();
  }
  c.interactions[1] = interaction({1, 4, 1, 1, 1}, {0, 0, 0, 0, 0});
  try {
    (void)generate_baseline(c, three_lane_road(), CodeOptions{});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("I2[1]"), std::string::npos) << e.what();
  }
  // Fewer interaction rows than vehicles: the rows without one are placed without it.
  c.interactions.resize(1);
  EXPECT_NO_THROW((void)generate_baseline(c, three_lane_road(), CodeOptions{}));
}

TEST(Baseline, NoLanesFallsBackToFreeStraightMotion) {
  // Zero lanes: every row is placed freely; a left turn becomes straight motion (recorded).
  const SceneCodes c = make_codes({ego({2, 2, 2, 2, 2, 2}, TrajectoryType::kLeftTurn),
                                   vehicle(3, 1, 1, {4, 4, 4, 4, 4, 4}, TrajectoryType::kStraight)});
  BaselineReport rep;
  const scene::Scene s = generate_baseline(c, scene::Map{}, CodeOptions{}, {}, &rep);
  EXPECT_EQ(rep.num_free(), 2);
  EXPECT_EQ(rep.num_turns_not_found(), 1);
  EXPECT_NEAR(s.agents[0].states.back().x_m, 6.25 * kLast, 1e-6);
  // V2: back (180 deg) at 22.5 m, opposite direction (heading pi): starts at (-22.5, 0) and moves
  // towards -x.
  EXPECT_NEAR(s.agents[1].states[0].x_m, -22.5, 1e-9);
  EXPECT_NEAR(s.agents[1].states.back().x_m, -22.5 - 11.25 * kLast, 1e-6);
  EXPECT_NEAR(std::fabs(s.agents[1].states[0].heading_rad), kPi, 1e-9);
}

TEST(Baseline, TrailingMissingSpeedsEndTheTrack) {
  // Speeds known at 0, 1, 2 s and missing from 3 s on: the track ends at step 30 (the first
  // missing sample); Psi sees the same missing samples.
  const SceneCodes c = make_codes(
      {ego({4, 4, 4, 4, 4, 4}),
       vehicle(0, 1, 0, {4, 4, 4, codes::kMissing, codes::kMissing, codes::kMissing}, TrajectoryType::kStraight)});
  const scene::Scene s = generate_baseline(c, three_lane_road(), CodeOptions{});
  EXPECT_TRUE(s.agents[1].states[29].valid);
  EXPECT_FALSE(s.agents[1].states[30].valid);
  EXPECT_FALSE(s.agents[1].states[49].valid);
  EXPECT_EQ(codes::extract_codes(s).vehicles[1].speed, c.vehicles[1].speed);

  // An interior missing sample (1 s) is a one-step gap at step 10; the speeds around it hold 4.
  const SceneCodes gap = make_codes(
      {ego({4, 4, 4, 4, 4, 4}), vehicle(0, 1, 0, {4, codes::kMissing, 4, 4, 4, 4}, TrajectoryType::kStraight)});
  const scene::Scene g = generate_baseline(gap, three_lane_road(), CodeOptions{});
  EXPECT_TRUE(g.agents[1].states[9].valid);
  EXPECT_FALSE(g.agents[1].states[10].valid);
  EXPECT_TRUE(g.agents[1].states[11].valid);
  EXPECT_NEAR(g.agents[1].states[11].x_m, 22.5 + 11.25 * 1.1, 1e-6);
  EXPECT_EQ(codes::extract_codes(g).vehicles[1].speed, gap.vehicles[1].speed);
}

TEST(Baseline, IsDeterministicAndValid) {
  const SceneCodes c = make_codes({ego({4, 4, 4, 4, 4, 4}, TrajectoryType::kLeftTurn),
                                   vehicle(0, 1, 0, {3, 3, 3, 3, 3, 3}, TrajectoryType::kStraight),
                                   vehicle(4, 0, 1, {3, 3, 3, 3, 3, 3}, TrajectoryType::kStraight),
                                   vehicle(1, 3, 2, {5, 5, 5, 5, 5, 5}, TrajectoryType::kStraight)});
  const scene::Scene a = generate_baseline(c, intersection(), CodeOptions{});
  ASSERT_EQ(a.agents.size(), 4u);
  EXPECT_EQ(a.num_steps, 50);
  EXPECT_NO_THROW(scene::validate(a, "baseline"));
  // No hidden state: the same codes give the same scene after other codes were generated, and
  // from two threads at once.
  const SceneCodes other = make_codes({ego({6, 6, 5, 5, 5, 5}, TrajectoryType::kRightTurn),
                                       vehicle(3, 0, 0, {2, 2, 0, 0, 0, 0}, TrajectoryType::kStop)});
  (void)generate_baseline(other, intersection(), CodeOptions{});
  const scene::Scene b = generate_baseline(c, intersection(), CodeOptions{});
  EXPECT_TRUE(a == b);
  scene::Scene t1, t2;
  std::thread x([&] { t1 = generate_baseline(c, intersection(), CodeOptions{}); });
  std::thread y([&] { t2 = generate_baseline(c, intersection(), CodeOptions{}); });
  x.join();
  y.join();
  EXPECT_TRUE(t1 == a);
  EXPECT_TRUE(t2 == a);
  // And it is not the same scene whatever the codes: another speed bin moves V2.
  SceneCodes faster = c;
  faster.vehicles[1].speed = {5, 5, 5, 5, 5, 5};
  const scene::Scene f = generate_baseline(faster, intersection(), CodeOptions{});
  EXPECT_GT(std::fabs(f.agents[1].states.back().x_m - a.agents[1].states.back().x_m) +
                std::fabs(f.agents[1].states.back().y_m - a.agents[1].states.back().y_m),
            1.0);
}

TEST(Baseline, RejectsOutOfRangeCodesNamingTheField) {
  SceneCodes c = make_codes({ego({4, 4, 4, 4, 4, 4}), vehicle(6, 1, 0, {4, 4, 4, 4, 4, 4}, TrajectoryType::kStraight)});
  try {
    (void)generate_baseline(c, scene::Map{}, CodeOptions{});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("V2[0]"), std::string::npos) << e.what();
  }
  c.vehicles[1].region = 0;
  c.vehicles[1].speed[2] = 9;  // max bin is 8
  EXPECT_THROW((void)generate_baseline(c, scene::Map{}, CodeOptions{}), Error);
  EXPECT_THROW((void)generate_baseline(make_codes({}), scene::Map{}, CodeOptions{}), Error);
}

TEST(GeneratorRegistry, BaselineIsRegisteredAndUsesTheRealTimeGrid) {
  const auto names = generator_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "baseline"), names.end());
  try {
    (void)make_generator("no-such-generator");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("baseline"), std::string::npos) << e.what();
  }
  EXPECT_THROW(
      register_generator("baseline", "again", [](const GeneratorConfig&) { return std::unique_ptr<Generator>(); }),
      Error);
  GeneratorConfig bad;
  bad.params["checkpoint"] = "x";
  EXPECT_THROW((void)make_generator("baseline", bad), Error);

  auto g = make_generator("baseline");
  scene::Scene real;
  real.dt_s = 0.1;
  real.num_steps = 30;
  real.provenance.scenario_id = "abc";
  const scene::Scene s = g->generate(make_codes({ego({4, 4, 4, 4, 4, 4})}), three_lane_road(), &real);
  EXPECT_EQ(s.num_steps, 30);
  EXPECT_EQ(s.agents[0].states.size(), 30u);
  EXPECT_EQ(s.provenance.scenario_id, "abc");
  EXPECT_EQ(s.provenance.source, "generated");
  EXPECT_EQ(g->last_counters().at("vehicles"), 1);
}

}  // namespace
}  // namespace itraj::generate
