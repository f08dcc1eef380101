// Psi sees only the window: moving or rotating the whole source scene before windowing must not
// change a single code (the reference's codes do change, because its missing states sit at the
// global origin).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/codes/text_format.h"
#include "interacttraj/codes/validate.h"
#include "interacttraj/scene/window.h"
#include "test_maps.h"
#include "test_util/scene_builder.h"

using namespace itraj;
using namespace itraj::codes;
using namespace itraj::test::codes_maps;
using scene::AgentState;
using scene::AgentType;
using test::SceneBuilder;
constexpr double kPi = geometry::kPi;

namespace {

AgentState st(double x, double y, double h, double vx, double vy) {
  AgentState s;
  s.x_m = x;
  s.y_m = y;
  s.heading_rad = h;
  s.vx_mps = vx;
  s.vy_mps = vy;
  s.valid = true;
  return s;
}

// 8 s at 10 Hz on the four-way intersection centred at x = 25 (test_maps.h); the window starts
// at step 10 (t = 1 s), where the ego is at (0, 0).
Scene world() {
  SceneBuilder b(80, 0.1);
  b.straight_agent({-10, 0}, 0, 10);  // ego: eastbound in the right lane
  // Left turner in the left eastbound lane: radius 8 m at 5 m/s from (18, 3.5) at t = 1.5 s.
  b.agent_from([](double t) {
    const double v = 5, r = 8, t0 = 1.5, tt = (kPi / 2) * r / v;
    if (t <= t0) return st(18 + v * (t - t0), 3.5, 0, v, 0);
    if (t <= t0 + tt) {
      const double phi = v * (t - t0) / r;
      return st(18 + r * std::sin(phi), 3.5 + r * (1 - std::cos(phi)), phi, v * std::cos(phi), v * std::sin(phi));
    }
    return st(26, 11.5 + v * (t - t0 - tt), kPi / 2, 0, v);
  });
  // Lane changer ahead of the ego: y from 0 to 3.5 between t = 2 and 4.5 s at 9 m/s.
  b.agent_from([](double t) {
    const double u = std::clamp((t - 2) / 2.5, 0.0, 1.0);
    const double du = (t > 2 && t < 4.5) ? 6 * u * (1 - u) / 2.5 : 0.0;
    return st(-2 + 9 * t, 3.5 * u * u * (3 - 2 * u), std::atan2(3.5 * du, 9), 9, 3.5 * du);
  });
  b.straight_agent({40, 7}, kPi, 0);                                        // stopped in the westbound lane
  b.straight_agent({55, 10.5}, kPi, 8);                                     // westbound
  b.straight_agent({26.75, -40}, kPi / 2, 7);                               // northbound on the crossing road
  b.straight_agent({-21, 3.5}, 0, 9).invalidate(0, 10).invalidate(13, 80);  // window steps 0..2
  b.straight_agent({-24, 0}, 0, 11).invalidate(25, 45);                     // window steps 15..34 missing
  b.straight_agent({5, -8}, kPi / 2, 1.3, AgentType::kPedestrian, 0.5, 0.5);
  Scene s = four_way(25, true, b.build());
  s.provenance.scenario_id = "invariance";
  return s;
}

}  // namespace

TEST(Invariance, TranslatedAndRotatedScenesGiveIdenticalCodes) {
  const scene::WindowOptions wo;
  const Scene base_world = world();
  const Scene base_window = scene::cut_window(base_world, 10, wo);
  const ExtractedCodes base = extract_codes_detailed(base_window);
  // The base codes are what the scene shows (so the comparison below is not of two empty sets):
  // map: 2 + 2 lanes, crossing road 3 up / 1 down, centre x = 25 - 0 -> bin 1, ego lane 1.
  EXPECT_EQ(base.codes.map.to_array(), (std::array<int, 6>{2, 2, 3, 1, 1, 1}));
  ASSERT_EQ(base.codes.vehicles.size(), 8u);  // ego + 7 vehicles (the pedestrian has no row)
  // Check by source agent (Agent::id): the left turner (1) turns left, the lane changer (2)
  // changes lanes to the left, the stopped car (3) stops, the westbound car (4) is opposite,
  // the northbound car (5) is perpendicular up. Each of them must have a row.
  std::map<int64_t, VehicleCode> by_id;
  for (size_t r = 0; r < base.agent_indices.size(); ++r) {
    by_id[base_window.agents[static_cast<size_t>(base.agent_indices[r])].id] = base.codes.vehicles[r];
  }
  for (int64_t id : {1, 2, 3, 4, 5}) ASSERT_EQ(by_id.count(id), 1u) << "agent " << id << " has no row";
  EXPECT_EQ(by_id[1].type, static_cast<int>(TrajectoryType::kLeftTurn));
  EXPECT_EQ(by_id[2].type, static_cast<int>(TrajectoryType::kLeftLaneChange));
  EXPECT_EQ(by_id[3].type, static_cast<int>(TrajectoryType::kStop));
  EXPECT_EQ(by_id[4].direction, static_cast<int>(Direction::kParallelOpposite));
  EXPECT_EQ(by_id[5].direction, static_cast<int>(Direction::kPerpendicularUp));
  for (double angle : {0.3, 1.0, 2.5, -2.0, kPi, -kPi / 2, 5.9}) {
    for (geometry::Vec2 shift : {geometry::Vec2{10000, 0}, geometry::Vec2{-7000, 4321.5}, geometry::Vec2{0, 0}}) {
      geometry::Transform2d tf;
      tf.angle_rad = angle;
      tf.translation = shift;
      const Scene moved = scene::transform_scene(base_world, tf);
      const ExtractedCodes x = extract_codes_detailed(scene::cut_window(moved, 10, wo));
      EXPECT_EQ(x.codes, base.codes) << "angle " << angle << " shift " << shift.x << "," << shift.y << "\n"
                                     << to_text(x.codes) << "vs\n"
                                     << to_text(base.codes);
      EXPECT_EQ(x.agent_indices, base.agent_indices);
      EXPECT_EQ(x.map.ego_lane_id, base.map.ego_lane_id);
      // Psi on the moved source scene directly (not windowed: 80 steps in the world frame) moves
      // it into the ego frame itself: the same codes as on the unmoved source scene.
      EXPECT_EQ(extract_codes(moved), extract_codes(base_world));
    }
  }
}

TEST(Invariance, WorldCodesObeyThePromptRules) {
  // Psi's output on a sane scene passes the validator (missing samples allowed).
  const Scene w = scene::cut_window(world(), 10, scene::WindowOptions{});
  const SceneCodes c = extract_codes(w);
  const auto v = validate_codes(c);
  std::string all;
  for (const auto& x : v) all += x.to_string() + "\n";
  EXPECT_TRUE(v.empty()) << all << to_text(c);
}
