// Vehicle and interaction codes and trajectory types on hand-built windows. Every expected value
// is derived in the comment next to it. Frame: the ego at the origin heading +x at step 0 (a
// window), T = 50 steps of 0.1 s, samples at steps 0, 10, 20, 30, 40, last step 49.
#include <gtest/gtest.h>

#include <cmath>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/core/error.h"
#include "test_util/scene_builder.h"

using namespace itraj;
using namespace itraj::codes;
using scene::AgentState;
using scene::AgentType;
using scene::Scene;
using test::SceneBuilder;
constexpr double kPi = geometry::kPi;

namespace {

double deg(double d) { return d * kPi / 180.0; }

Scene as_window(SceneBuilder& b) {
  Scene s = b.build();
  s.frame = scene::FrameKind::kEgoAtWindowStart;
  return s;
}

// The ego: along +x from the origin at 10 m/s (speed bin floor(10 / 2.5) = 4).
SceneBuilder with_ego() {
  SceneBuilder b(50, 0.1);
  b.straight_agent({0, 0}, 0, 10);
  return b;
}

AgentState state(double x, double y, double h, double vx = 0, double vy = 0) {
  AgentState s;
  s.x_m = x;
  s.y_m = y;
  s.heading_rad = h;
  s.vx_mps = vx;
  s.vy_mps = vy;
  s.valid = true;
  return s;
}

// Smoothstep from 0 at t0 to 1 at t1, and its time derivative.
double smooth(double t, double t0, double t1) {
  const double u = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
  return u * u * (3 - 2 * u);
}
double dsmooth(double t, double t0, double t1) {
  const double u = (t - t0) / (t1 - t0);
  if (u <= 0 || u >= 1) return 0;
  return 6 * u * (1 - u) / (t1 - t0);
}

// A vehicle at 10 m/s along +x from (x0, y0) whose y moves by dy between 1 s and 4 s (a lane
// change when |dy| is about a lane width). Heading follows the velocity.
SceneBuilder& lane_changer(SceneBuilder& b, double x0, double y0, double dy) {
  return b.agent_from([=](double t) {
    const double vy = dy * dsmooth(t, 1, 4);
    return state(x0 + 10 * t, y0 + dy * smooth(t, 1, 4), std::atan2(vy, 10.0), 10, vy);
  });
}

// A 90 degree turn (left when sign = +1) of radius r at 5 m/s that starts at (x0, y0) heading +x
// at t = 0.5 s and ends heading +-y; straight before and after.
SceneBuilder& turner(SceneBuilder& b, double x0, double y0, double r, double sign) {
  const double v = 5.0, t0 = 0.5, t_turn = (kPi / 2) * r / v;  // r = 10: 3.14 s
  return b.agent_from([=](double t) {
    if (t <= t0) return state(x0 + v * (t - t0), y0, 0, v, 0);
    if (t <= t0 + t_turn) {
      const double phi = v * (t - t0) / r;  // angle turned so far
      const double h = sign * phi;
      return state(x0 + r * std::sin(phi), y0 + sign * r * (1 - std::cos(phi)), h, v * std::cos(h), v * std::sin(h));
    }
    const double s = v * (t - t0 - t_turn);
    return state(x0 + r, y0 + sign * (r + s), sign * kPi / 2, 0, sign * v);
  });
}

}  // namespace

TEST(VehicleCode, EgoRowConventions) {
  auto b = with_ego();
  const ExtractedCodes x = extract_codes_detailed(as_window(b));
  ASSERT_EQ(x.codes.vehicles.size(), 1u);
  const VehicleCode& e = x.codes.vehicles[0];
  // Ego: region -1, distance 0, direction 0; 10 m/s everywhere -> 4; straight (1).
  EXPECT_EQ(e.to_array(), (std::array<int, 10>{-1, 0, 0, 4, 4, 4, 4, 4, 4, 1}));
  EXPECT_EQ(x.codes.interactions[0].to_array(), (std::array<int, 10>{}));  // all zeros
  EXPECT_EQ(x.agent_indices, (std::vector<int32_t>{0}));
}

TEST(VehicleCode, VehicleAt30DegreesFrontLeftAt20m) {
  // (20 cos 30, 20 sin 30) = (17.32, 10): bearing 30 deg, the boundary between front [-30, 30)
  // and front left [30, 90); boundaries go counter-clockwise, so region 5 (front left).
  // Distance 20 m: floor(20 / 15) = 1. Same heading: direction 0. Same velocity as the ego, so
  // the offset and therefore every interaction sample stays (17.32, 10): d = 1, p = 5.
  auto b = with_ego();
  b.straight_agent({20 * std::cos(deg(30)), 20 * std::sin(deg(30))}, 0, 10);
  const SceneCodes c = extract_codes(as_window(b));
  ASSERT_EQ(c.vehicles.size(), 2u);
  EXPECT_EQ(c.vehicles[1].to_array(), (std::array<int, 10>{5, 1, 0, 4, 4, 4, 4, 4, 4, 1}));
  EXPECT_EQ(c.interactions[1].to_array(), (std::array<int, 10>{1, 1, 1, 1, 1, 5, 5, 5, 5, 5}));

  // Ablation settings: 8 regions of 45 deg put 30 deg in front left [22.5, 67.5) = 7; 4 regions
  // of 90 deg put it in front [-45, 45) = 0. A 10 m gap gives floor(20/10) = 2, 20 m gives 1.
  CodeOptions o8;
  o8.num_regions = 8;
  o8.interaction_distance_gap_m = 10;
  const SceneCodes c8 = extract_codes(as_window(b), o8);
  EXPECT_EQ(c8.vehicles[1].region, 7);
  EXPECT_EQ(c8.interactions[1].to_array(), (std::array<int, 10>{2, 2, 2, 2, 2, 7, 7, 7, 7, 7}));
  CodeOptions o4;
  o4.num_regions = 4;
  o4.interaction_distance_gap_m = 20;
  const SceneCodes c4 = extract_codes(as_window(b), o4);
  EXPECT_EQ(c4.vehicles[1].region, 0);
  EXPECT_EQ(c4.interactions[1].to_array(), (std::array<int, 10>{1, 1, 1, 1, 1, 0, 0, 0, 0, 0}));
}

TEST(VehicleCode, RegionsAndDistancesAroundTheEgo) {
  // All at the ego's speed and heading, so they keep their offsets.
  auto b = with_ego();
  b.straight_agent({-40, 0}, 0, 10);    // back (180 deg) -> 3; 40 m -> 2
  b.straight_agent({10, -10}, 0, 10);   // -45 deg -> front right 1; 14.1 m -> 0
  b.straight_agent({-10, -10}, 0, 10);  // -135 deg -> back right 2; 14.1 m -> 0
  b.straight_agent({-10, 12}, 0, 10);   // 129.8 deg -> back left 4; 15.6 m -> 1
  b.straight_agent({50, 1}, 0, 10);     // 1.1 deg -> front 0; 50.01 m -> 3 (45..60)
  const SceneCodes c = extract_codes(as_window(b));
  ASSERT_EQ(c.vehicles.size(), 6u);
  // Rows nearest first: (10,-10) and (-10,-10) tie at 14.14 m -> lower agent index first.
  EXPECT_EQ(c.vehicles[1].region, 1);
  EXPECT_EQ(c.vehicles[1].distance, 0);
  EXPECT_EQ(c.vehicles[2].region, 2);
  EXPECT_EQ(c.vehicles[3].region, 4);
  EXPECT_EQ(c.vehicles[3].distance, 1);
  EXPECT_EQ(c.vehicles[4].region, 3);
  EXPECT_EQ(c.vehicles[4].distance, 2);
  EXPECT_EQ(c.vehicles[5].region, 0);
  EXPECT_EQ(c.vehicles[5].distance, 3);
}

TEST(VehicleCode, DirectionClassesAtStepZero) {
  auto b = with_ego();
  b.straight_agent({30, 7}, kPi, 10);           // opposite: |180| > 135 -> 1
  b.straight_agent({31, -20}, kPi / 2, 10);     // heading +90: perpendicular up -> 2
  b.straight_agent({32, 20}, -kPi / 2, 10);     // heading -90: perpendicular down -> 3
  b.straight_agent({33, 3.5}, deg(40), 10);     // 40 deg < 45: parallel same -> 0
  b.straight_agent({34, -3.5}, deg(-140), 10);  // |-140| > 135: opposite -> 1
  const SceneCodes c = extract_codes(as_window(b));
  ASSERT_EQ(c.vehicles.size(), 6u);
  // Nearest first: (30,7) 30.8, (33,3.5) 33.2, (34,-3.5) 34.2, (31,-20) 36.9, (32,20) 37.7.
  EXPECT_EQ(c.vehicles[1].direction, 1);
  EXPECT_EQ(c.vehicles[2].direction, 0);
  EXPECT_EQ(c.vehicles[3].direction, 1);
  EXPECT_EQ(c.vehicles[4].direction, 2);
  EXPECT_EQ(c.vehicles[5].direction, 3);
}

TEST(VehicleCode, SpeedTrendAtOneSecondSamplesAndTheLastStep) {
  // Accelerating at 4 m/s^2 from rest: v = 4t. Samples at 0,1,2,3,4 s and 4.9 s:
  // 0, 4, 8, 12, 16, 19.6 m/s -> bins 0, 1, 3, 4, 6, 7.
  auto b = with_ego();
  b.agent_from([](double t) { return state(20 + 2 * t * t, -3.5, 0, 4 * t + 1e-12, 0); });
  // 25 m/s: above the 20 m/s range -> the top bin 8.
  b.straight_agent({-30, -3.5}, 0, 25);
  const SceneCodes c = extract_codes(as_window(b));
  ASSERT_EQ(c.vehicles.size(), 3u);
  EXPECT_EQ(c.vehicles[1].speed, (std::array<int, 6>{0, 1, 3, 4, 6, 7}));
  EXPECT_EQ(c.vehicles[2].speed, (std::array<int, 6>{8, 8, 8, 8, 8, 8}));
}

TEST(VehicleCode, SpeedFromPositionsWhenVelocitiesAreMissing) {
  // Moves 1 m per step (10 m/s) but its velocity fields are zero: the state says bin 0, the
  // position differences say 10 m/s -> bin 4.
  auto b = with_ego();
  b.straight_agent({20, 0}, 0, 10);
  Scene s = as_window(b);
  for (auto& st : s.agents[1].states) st.vx_mps = st.vy_mps = 0;
  EXPECT_EQ(extract_codes(s).vehicles[1].speed[2], 0);
  CodeOptions o;
  o.speed_from_positions = true;
  const SceneCodes c = extract_codes(s, o);
  EXPECT_EQ(c.vehicles[1].speed, (std::array<int, 6>{4, 4, 4, 4, 4, 4}));
  EXPECT_EQ(c.vehicles[1].type, 1);
}

TEST(TrajectoryType, Stop) {
  // Parked at (15, -3.5), speed 0: diameter 0 <= 1 m, speed range 0, max speed 0 < 2.5.
  auto b = with_ego();
  b.straight_agent({15, -3.5}, 0, 0);
  // Creeping at 0.15 m/s: 0.15 * 4.9 = 0.735 m <= 1 m, constant speed -> still a stop.
  b.straight_agent({16, 3.5}, 0, 0.15);
  // 0.3 m/s: 1.47 m > 1 m -> not a stop; no heading change or lateral motion -> straight.
  b.straight_agent({17, 7}, 0, 0.3);
  const ExtractedCodes x = extract_codes_detailed(as_window(b));
  ASSERT_EQ(x.codes.vehicles.size(), 4u);
  EXPECT_EQ(x.codes.vehicles[1].type, 0);
  EXPECT_EQ(x.codes.vehicles[1].speed, (std::array<int, 6>{0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(x.codes.vehicles[2].type, 0);
  EXPECT_NEAR(x.features[2].diameter_m, 0.735, 1e-9);
  EXPECT_EQ(x.codes.vehicles[3].type, 1);
  EXPECT_EQ(x.codes.vehicles[0].type, 1);  // the ego drives 49 m: straight
}

TEST(TrajectoryType, StoppingHalfwayIsNotAStop) {
  // Decelerates from 5 m/s to rest in 2.5 s (2 m/s^2): travels 6.25 m > 1 m -> straight.
  auto b = with_ego();
  b.agent_from([](double t) {
    const double tt = std::min(t, 2.5);
    return state(20 + 5 * tt - tt * tt, -3.5, 0, std::max(0.0, 5 - 2 * t) + 1e-12, 0);
  });
  const SceneCodes c = extract_codes(as_window(b));
  EXPECT_EQ(c.vehicles[1].type, 1);
  // 5, 3, 1, 0, 0, 0 m/s -> 2, 1, 0, 0, 0, 0.
  EXPECT_EQ(c.vehicles[1].speed, (std::array<int, 6>{2, 1, 0, 0, 0, 0}));
}

TEST(TrajectoryType, NinetyDegreeLeftAndRightTurns) {
  // Radius 10 m at 5 m/s from t = 0.5 s: the turn takes (pi/2) * 10 / 5 = 3.14 s, then straight
  // on along +-y for 1.26 s. Heading change +-90 deg >= 30 deg; lateral offset 10 + 6.3 m >= 1.75 m
  // (0.5 lane widths).
  auto b = with_ego();
  turner(b, 20, -3.5, 10, +1);
  turner(b, 25, -7, 10, -1);
  const ExtractedCodes x = extract_codes_detailed(as_window(b));
  ASSERT_EQ(x.codes.vehicles.size(), 3u);
  EXPECT_EQ(x.codes.vehicles[1].type, static_cast<int>(TrajectoryType::kLeftTurn));
  EXPECT_NEAR(x.features[1].heading_change_rad, kPi / 2, 1e-9);
  EXPECT_GT(x.features[1].lateral_m, 15.0);
  EXPECT_EQ(x.codes.vehicles[2].type, static_cast<int>(TrajectoryType::kRightTurn));
  EXPECT_NEAR(x.features[2].heading_change_rad, -kPi / 2, 1e-9);
  // 5 m/s throughout -> bin 2; direction at step 0 is parallel same (heading 0).
  EXPECT_EQ(x.codes.vehicles[1].speed, (std::array<int, 6>{2, 2, 2, 2, 2, 2}));
  EXPECT_EQ(x.codes.vehicles[1].direction, 0);
}

TEST(TrajectoryType, TurnThatHasOnlyBegunIsStraight) {
  // Radius 10 m, turning from t = 4.0 s: 0.9 s * 5 m/s = 4.5 m of arc = 25.8 deg < 30 deg, and
  // lateral 10 (1 - cos 25.8 deg) = 1.0 m: neither a turn nor a lane change (< 1.75 m).
  auto b = with_ego();
  b.agent_from([](double t) {
    if (t <= 4.0) return state(10 + 5 * t, -3.5, 0, 5, 0);
    const double phi = 5 * (t - 4.0) / 10;
    return state(30 + 10 * std::sin(phi), -3.5 + 10 * (1 - std::cos(phi)), phi, 5 * std::cos(phi), 5 * std::sin(phi));
  });
  const SceneCodes c = extract_codes(as_window(b));
  EXPECT_EQ(c.vehicles[1].type, 1);
}

TEST(TrajectoryType, LaneChangeOfOneLaneWidth) {
  // y moves by +-3.5 m (one lane width) between 1 s and 4 s at 10 m/s: net heading change 0
  // (< 30 deg), lateral offset 3.5 m >= 0.5 * 3.5 m -> left (+) / right (-) lane change.
  auto b = with_ego();
  lane_changer(b, 20, -3.5, +3.5);
  lane_changer(b, -20, 3.5, -3.5);
  // Drifting 1.0 m inside its lane: 1.0 < 1.75 m -> straight.
  lane_changer(b, 35, -3.5, 1.0);
  const ExtractedCodes x = extract_codes_detailed(as_window(b));
  ASSERT_EQ(x.codes.vehicles.size(), 4u);
  EXPECT_EQ(x.codes.vehicles[1].type, static_cast<int>(TrajectoryType::kLeftLaneChange));
  EXPECT_NEAR(x.features[1].lateral_m, 3.5, 1e-9);
  EXPECT_NEAR(x.features[1].heading_change_rad, 0.0, 1e-9);
  EXPECT_EQ(x.codes.vehicles[2].type, static_cast<int>(TrajectoryType::kRightLaneChange));
  EXPECT_EQ(x.codes.vehicles[3].type, 1);
}

TEST(TrajectoryType, InstantaneousLaneChangeWithoutYaw) {
  // SUMO's default lane change: the car jumps 3.2 m sideways at t = 2 s and never turns its box.
  auto b = with_ego();
  b.agent_from([](double t) { return state(20 + 10 * t, t < 2.0 ? -3.2 : 0.0, 0, 10, 0); });
  EXPECT_EQ(extract_codes(as_window(b)).vehicles[1].type, static_cast<int>(TrajectoryType::kLeftLaneChange));
}

TEST(TrajectoryType, FollowingACurvedRoadIsStraight) {
  // A constant-curvature arc of radius 300 m at 15 m/s: 73.5 m of arc = 14 deg, lateral offset
  // against the initial heading 300 (1 - cos 14 deg) = 9.0 m (a naive rule says lane change),
  // but against the mean heading it is 0 -> straight.
  auto b = with_ego();
  b.agent_from([](double t) {
    const double phi = 15 * t / 300;
    return state(300 * std::sin(phi) + 10, -3.5 + 300 * (1 - std::cos(phi)), phi, 15 * std::cos(phi),
                 15 * std::sin(phi));
  });
  const ExtractedCodes x = extract_codes_detailed(as_window(b));
  EXPECT_GT(x.features[1].lateral_m, 8.5);
  EXPECT_NEAR(x.features[1].lateral_bisector_m, 0.0, 1e-6);
  EXPECT_EQ(x.codes.vehicles[1].type, 1);
}

TEST(InteractionCode, OvertakingVehicleMovesFromBackToFrontLeft) {
  // Ego 10 m/s; the other at 14 m/s from (-13, 3.5): relative x = -13 + 4t at t = 0..4 s:
  //   -13 -> atan2(3.5, -13) = 164.9 deg -> back 3,       distance 13.46 m
  //    -9 -> 158.7 deg -> back 3,                         9.66 m
  //    -5 -> 145.0 deg -> back left 4 ([90, 150)),        6.10 m
  //    -1 -> 105.9 deg -> back left 4,                    3.64 m
  //     3 ->  49.4 deg -> front left 5,                   4.61 m
  // With a 5 m gap: 2, 1, 1, 0, 0. With the default 15 m: all 0.
  auto b = with_ego();
  b.straight_agent({-13, 3.5}, 0, 14);
  CodeOptions o;
  o.interaction_distance_gap_m = 5;
  const SceneCodes c = extract_codes(as_window(b), o);
  EXPECT_EQ(c.interactions[1].to_array(), (std::array<int, 10>{2, 1, 1, 0, 0, 3, 3, 4, 4, 5}));
  EXPECT_EQ(c.vehicles[1].region, 3);
  EXPECT_EQ(extract_codes(as_window(b)).interactions[1].distance, (std::array<int, 5>{0, 0, 0, 0, 0}));
}

TEST(InteractionCode, RegionsFollowTheEgosCurrentHeading) {
  // The ego stands at the origin and turns its box to +60 deg from t = 0.5 s; a parked car at
  // (20, 0) is ahead at t = 0 (region 0) and at bearing 0 - 60 = -60 deg afterwards: front right 1.
  SceneBuilder b(50, 0.1);
  b.agent_from([](double t) { return state(0, 0, t < 0.5 ? 0.0 : deg(60)); });
  b.straight_agent({20, 0}, 0, 0);
  const SceneCodes c = extract_codes(as_window(b));
  EXPECT_EQ(c.interactions[1].region, (std::array<int, 5>{0, 1, 1, 1, 1}));
  EXPECT_EQ(c.interactions[1].distance, (std::array<int, 5>{1, 1, 1, 1, 1}));  // 20 m -> 1
}

TEST(Rows, OnlyVehiclesValidAtStepZeroNearestFirstEgoFirst) {
  SceneBuilder b(50, 0.1);
  b.straight_agent({40, 0}, 0, 5);                                     // 0: vehicle, 40 m
  b.straight_agent({0, 0}, 0, 10);                                     // 1: the ego
  b.straight_agent({5, 2}, 0, 1.4, AgentType::kPedestrian, 0.5, 0.5);  // 2: pedestrian, skipped
  b.straight_agent({-8, 0}, 0, 10, AgentType::kCyclist, 1.8, 0.6);     // 3: cyclist, skipped
  b.straight_agent({12, 3.5}, 0, 8);                                   // 4: vehicle, 12.5 m
  b.straight_agent({6, 0}, 0, 8).invalidate(0, 1);                     // 5: invalid at step 0
  b.ego(1);
  Scene s = as_window(b);
  const ExtractedCodes x = extract_codes_detailed(s);
  EXPECT_EQ(x.agent_indices, (std::vector<int32_t>{1, 4, 0}));
  CodeOptions o;
  o.max_vehicles = 2;
  EXPECT_EQ(extract_codes_detailed(s, o).agent_indices, (std::vector<int32_t>{1, 4}));
}

TEST(Robustness, VehicleValidForOnlyThreeSteps) {
  // Valid at steps 0, 1, 2 only (the reference crashes below five frames). Sample 0 is valid:
  // region front 0, 25 m -> 1, 10 m/s -> 4; samples 1..4 and the last step are missing (-1).
  // Diameter 0.2 m but 10 m/s >= 2.5 m/s: not a stop; too short to turn: straight.
  auto b = with_ego();
  b.straight_agent({25, 0}, 0, 10).invalidate(3, 50);
  // Valid at steps 20..22 only: not valid at step 0 -> no row.
  b.straight_agent({5, -3.5}, 0, 10).invalidate(0, 20).invalidate(23, 50);
  const ExtractedCodes x = extract_codes_detailed(as_window(b));
  ASSERT_EQ(x.codes.vehicles.size(), 2u);
  EXPECT_EQ(x.codes.vehicles[1].to_array(), (std::array<int, 10>{0, 1, 0, 4, -1, -1, -1, -1, -1, 1}));
  EXPECT_EQ(x.codes.interactions[1].to_array(), (std::array<int, 10>{1, -1, -1, -1, -1, 0, -1, -1, -1, -1}));
  EXPECT_EQ(x.features[1].valid_steps, 3);
}

TEST(Robustness, VehiclesWithIdenticalCoordinates) {
  // Two vehicles at exactly the same place, and one exactly on the ego: bearings are undefined,
  // region 0 by convention, distance 0; nothing divides by zero; ties keep agent order.
  auto b = with_ego();
  b.straight_agent({10, 3.5}, 0, 10);
  b.straight_agent({10, 3.5}, 0, 10);
  b.straight_agent({0, 0}, 0, 10);
  const ExtractedCodes x = extract_codes_detailed(as_window(b));
  ASSERT_EQ(x.codes.vehicles.size(), 4u);
  EXPECT_EQ(x.agent_indices, (std::vector<int32_t>{0, 3, 1, 2}));
  EXPECT_EQ(x.codes.vehicles[1].region, 0);
  EXPECT_EQ(x.codes.vehicles[1].distance, 0);
  EXPECT_EQ(x.codes.interactions[1].to_array(), (std::array<int, 10>{}));
  EXPECT_EQ(x.codes.vehicles[2], x.codes.vehicles[3]);
  // (10, 3.5): 19.3 deg -> front 0; 10.6 m -> 0.
  EXPECT_EQ(x.codes.interactions[2].region, (std::array<int, 5>{0, 0, 0, 0, 0}));
}

TEST(Robustness, GapsInTheMiddleOfATrack) {
  // A left lane change whose states 15..34 are missing: samples at steps 20 and 30 are missing
  // (-1, never the origin); the type still comes from the valid states: 3.5 m to the left.
  auto b = with_ego();
  lane_changer(b, 20, -3.5, 3.5).invalidate(15, 35);
  const ExtractedCodes x = extract_codes_detailed(as_window(b));
  EXPECT_EQ(x.codes.vehicles[1].speed, (std::array<int, 6>{4, 4, -1, -1, 4, 4}));
  EXPECT_EQ(x.codes.vehicles[1].type, static_cast<int>(TrajectoryType::kLeftLaneChange));
  const auto& ic = x.codes.interactions[1];
  EXPECT_EQ(ic.distance[2], -1);
  EXPECT_EQ(ic.region[2], -1);
  EXPECT_EQ(ic.distance[3], -1);
  EXPECT_EQ(ic.region[3], -1);
  // At 4 s: offset (20, 0) -> front 0, 20 m -> 1.
  EXPECT_EQ(ic.region[4], 0);
  EXPECT_EQ(ic.distance[4], 1);
  EXPECT_EQ(x.features[1].valid_steps, 30);
}

TEST(Robustness, MissingEgoSampleIsMissingForEveryone) {
  // The ego has no state at steps 10..19: sample 1 is missing in every non-ego row.
  auto b = with_ego();
  b.invalidate(10, 20);
  b.straight_agent({20, 0}, 0, 10);
  const SceneCodes c = extract_codes(as_window(b));
  EXPECT_EQ(c.vehicles[0].speed[1], -1);
  EXPECT_EQ(c.interactions[1].distance[1], -1);
  EXPECT_EQ(c.interactions[1].region[1], -1);
  EXPECT_EQ(c.interactions[1].region[2], 0);
}

TEST(Robustness, ShortWindowsAndOtherStepSizes) {
  // T = 20 at dt 0.2 s (4 s): samples at steps 0, 5, 10, 15, 20 -> step 20 is past the end;
  // the last step is 19.
  SceneBuilder b(20, 0.2);
  b.straight_agent({0, 0}, 0, 10);
  b.straight_agent({20, 0}, 0, 10);
  const SceneCodes c = extract_codes(as_window(b));
  EXPECT_EQ(c.vehicles[1].speed, (std::array<int, 6>{4, 4, 4, 4, -1, 4}));
  EXPECT_EQ(c.interactions[1].distance[4], -1);
}

TEST(Robustness, EgoMustBeValidAtStepZero) {
  auto b = with_ego();
  b.invalidate(0, 1);
  try {
    (void)extract_codes(as_window(b));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not valid at step 0"), std::string::npos) << e.what();
  }
}

TEST(TrajectoryType, FinishingATurnIsStraight) {
  // Turned 28 deg in the first 0.98 s (radius 10 m, 5 m/s), then straight on for 3.9 s: net
  // heading change 28 deg is below a turn's 30 deg and above a lane change's 15 deg -> straight
  // (the paper's lane-change band [15, 30] deg would call this a left lane change).
  auto b = with_ego();
  const double phi_end = deg(28), t_end = phi_end * 10 / 5;
  b.agent_from([=](double t) {
    if (t <= t_end) {
      const double phi = 5 * t / 10;
      return state(10 + 10 * std::sin(phi), -3.5 + 10 * (1 - std::cos(phi)), phi, 5 * std::cos(phi), 5 * std::sin(phi));
    }
    const double s = 5 * (t - t_end);
    return state(10 + 10 * std::sin(phi_end) + s * std::cos(phi_end),
                 -3.5 + 10 * (1 - std::cos(phi_end)) + s * std::sin(phi_end), phi_end, 5 * std::cos(phi_end),
                 5 * std::sin(phi_end));
  });
  const ExtractedCodes x = extract_codes_detailed(as_window(b));
  EXPECT_NEAR(x.features[1].heading_change_rad, phi_end, 1e-9);
  EXPECT_GT(x.features[1].lateral_m, 1.75);
  EXPECT_EQ(x.codes.vehicles[1].type, 1);
}

TEST(TrajectoryType, ParkedCarWithNoisyVelocitiesIsAStop) {
  // As on the WOMD fixture: a parked car whose logged position wobbles by +-5 cm and whose
  // per-step velocity jitters between 0 and 0.7 m/s. Per-step speed range 0.7 > the paper's
  // 0.2 m/s, but the 1 s displacement speeds stay within 0.1 m/s (positions differ by <= 0.1 m):
  // a stop even with the paper's delta_v.
  auto b = with_ego();
  b.agent_from([](double t) {
    const int k = static_cast<int>(std::lround(t * 10));
    const double wobble = (k % 3 == 0) ? 0.05 : (k % 3 == 1 ? -0.05 : 0.0);
    return state(12 + wobble, -3.5, 0, (k % 2) ? 0.7 : 1e-9, 0);
  });
  CodeOptions paper;
  paper.stop_max_speed_change_mps = 0.2;
  const ExtractedCodes x = extract_codes_detailed(as_window(b), paper);
  EXPECT_NEAR(x.features[1].max_speed_mps - x.features[1].min_speed_mps, 0.7, 1e-6);
  EXPECT_LE(x.features[1].stop_speed_range_mps, 0.1 + 1e-9);
  EXPECT_EQ(x.codes.vehicles[1].type, static_cast<int>(TrajectoryType::kStop));
}

TEST(TrajectoryType, CreepingInAQueue) {
  // Creeps 0.4 m in the first second, then stands: 1 s displacement speeds 0.4 .. 0 m/s.
  // Default (delta_v = 1 m/s, i.e. the diameter test alone): 0.4 m <= 1 m -> stop. With the
  // paper's delta_v = 0.2 m/s: range 0.4 > 0.2 -> straight.
  auto b = with_ego();
  b.agent_from([](double t) { return state(12 + 0.4 * std::min(t, 1.0), -3.5, 0, t < 1.0 ? 0.4 : 1e-9, 0); });
  EXPECT_EQ(extract_codes(as_window(b)).vehicles[1].type, static_cast<int>(TrajectoryType::kStop));
  CodeOptions paper;
  paper.stop_max_speed_change_mps = 0.2;
  EXPECT_EQ(extract_codes(as_window(b), paper).vehicles[1].type, static_cast<int>(TrajectoryType::kStraight));
}

TEST(TrajectoryType, MergeFromACurvedRampIsALaneChange) {
  // A 3.5 m wide ramp lane (id 2) joins the main road at 16 deg: the car follows the ramp (its
  // heading changes by 16 deg, so the trajectory-only rule says straight: 16 > delta_a = 15 deg)
  // and then moves 3.5 m left into the main lane. Relative to its lane route (ramp -> its exit,
  // the acceleration lane 3 at y = -3.5), it ends 3.5 m to the left -> left lane change.
  Scene s = [] {
    SceneBuilder b(50, 0.1);
    b.straight_agent({0, 0}, 0, 10);  // the ego (on the main lane)
    const double a = deg(-16);
    b.agent_from([=](double t) {
      // On the ramp towards (-20, -3.5) until t = 1.0, then on y = -3.5, then 3.5 m to the left.
      const double v = 12;
      if (t <= 1.0) {
        const double back = v * (1.0 - t);
        return state(-20 - back * std::cos(a), -3.5 - back * std::sin(a), a, v * std::cos(a), v * std::sin(a));
      }
      const double x = -20 + v * (t - 1.0);
      const double dy = 3.5 * smooth(t, 2.0, 4.5);
      const double vy = 3.5 * dsmooth(t, 2.0, 4.5);
      return state(x, -3.5 + dy, std::atan2(vy, v), v, vy);
    });
    b.lane(1, {{-100, 0}, {100, 0}});                                                  // main lane
    b.lane(2, {{-20 - 60 * std::cos(a), -3.5 - 60 * std::sin(a)}, {-20, -3.5}}, {3});  // ramp
    b.lane(3, {{-20, -3.5}, {60, -3.5}}, {}, {2});                                     // acceleration lane (ends)
    Scene w = b.build();
    w.frame = scene::FrameKind::kEgoAtWindowStart;
    return w;
  }();
  const ExtractedCodes x = extract_codes_detailed(s);
  EXPECT_NEAR(x.features[1].heading_change_rad, deg(16), 1e-6);
  EXPECT_NEAR(x.features[1].lane_lateral_m, 3.5, 1e-6);
  EXPECT_EQ(x.codes.vehicles[1].type, static_cast<int>(TrajectoryType::kLeftLaneChange));
  // Without the map the same trajectory is "straight".
  s.map = scene::Map{};
  EXPECT_EQ(extract_codes(s).vehicles[1].type, static_cast<int>(TrajectoryType::kStraight));
}

// Psi bins a distance or a speed from the square root of the squared norm where that decides the
// bin, and from the norm (std::hypot) within 1e-9 of a bin edge. The codes must be the bins of the
// norm for every offset and velocity, above all those at an edge: distances k * 15 m and speeds
// k * 2.5 m/s (and the edges shifted by kBinTolerance), from rounding distance out to 1e-4 on both
// sides, along several directions, beyond the last bin, and with 10 and 20 m interaction bins.
TEST(Bins, DistanceAndSpeedBinsAreThoseOfTheNorm) {
  int64_t checked = 0;
  for (double gap : {15.0, 10.0, 20.0}) {
    CodeOptions o;
    o.interaction_distance_gap_m = gap;
    std::vector<double> probes;
    for (int k = 0; k <= 6; ++k) {
      for (double base : {k * gap, k * gap * (1 - kBinTolerance)}) {
        for (double d : {0.0, 1e-14, 1e-12, 1e-10, 1e-8, 1e-6, 1e-4}) {
          probes.push_back(base + d);
          probes.push_back(base - d);
        }
      }
    }
    std::vector<double> speeds;
    for (int k = 0; k <= 10; ++k) {
      for (double base : {k * 2.5, k * 2.5 * (1 - kBinTolerance)}) {
        for (double d : {0.0, 1e-14, 1e-11, 1e-8, 1e-5}) {
          speeds.push_back(base + d);
          speeds.push_back(base - d);
        }
      }
    }
    for (double angle : {0.0, 0.3, 1.1, 2.6, -2.2}) {
      for (size_t i = 0; i < probes.size(); ++i) {  // one vehicle a window: rows are ordered by distance
        const double r = std::fabs(probes[i]), v = speeds[i % speeds.size()];
        const double x = r * std::cos(angle), y = r * std::sin(angle);
        const double vx = v * std::cos(angle + 0.7), vy = v * std::sin(angle + 0.7);
        SceneBuilder b(50, 0.1);
        b.agent_from([](double) { return state(0, 0, 0); });  // the ego, standing at the origin
        b.agent_from([=](double) { return state(x, y, 0, vx, vy); });
        const SceneCodes c = extract_codes(as_window(b), o);
        ASSERT_EQ(c.vehicles.size(), 2u);
        const double d = std::hypot(x, y), speed = std::hypot(vx, vy);
        EXPECT_EQ(c.vehicles[1].distance, distance_bin(d, o.vehicle_distance_gap_m, o.distance_range_m)) << d;
        for (int sb : c.vehicles[1].speed) EXPECT_EQ(sb, speed_bin(speed, o)) << speed;
        for (int id : c.interactions[1].distance) {
          EXPECT_EQ(id, distance_bin(d, o.interaction_distance_gap_m, o.distance_range_m)) << d << " gap " << gap;
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 2500);
}
