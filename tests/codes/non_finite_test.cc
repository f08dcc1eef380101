// Psi and non-finite values: a NaN or inf in a state Psi reads is an itraj::Error naming the
// scenario, the agent index, the step and the field; invalid states may hold anything. Frame: the
// ego at the origin heading +x at step 0 (a window), T = 50 steps of 0.1 s.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/core/error.h"
#include "test_util/scene_builder.h"

using namespace itraj;
using namespace itraj::codes;
using scene::Scene;
using test::SceneBuilder;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The ego along +x at 10 m/s, V1 20 m ahead, V2 40 m ahead (both at 10 m/s), one lane on y = 0.
Scene window(const std::string& id) {
  SceneBuilder b(50, 0.1);
  b.straight_agent({0, 0}, 0, 10).straight_agent({20, 0}, 0, 10).straight_agent({40, 0}, 0, 10);
  b.lane(1, {{-100, 0}, {200, 0}});
  Scene s = b.build();
  s.frame = scene::FrameKind::kEgoAtWindowStart;
  s.provenance.scenario_id = id;
  return s;
}

std::string error_of(const Scene& s, const CodeOptions& o = {}) {
  try {
    (void)extract_codes(s, o);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

void expect_all(const std::string& message, const std::vector<std::string>& parts) {
  for (const auto& p : parts) EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' in: " << message;
}

bool same_codes(const SceneCodes& a, const SceneCodes& b) {
  if (a.vehicles.size() != b.vehicles.size() || a.interactions.size() != b.interactions.size()) return false;
  for (size_t i = 0; i < a.vehicles.size(); ++i) {
    const VehicleCode &u = a.vehicles[i], &v = b.vehicles[i];
    if (u.region != v.region || u.distance != v.distance || u.direction != v.direction || u.speed != v.speed ||
        u.type != v.type) {
      return false;
    }
    if (a.interactions[i].distance != b.interactions[i].distance ||
        a.interactions[i].region != b.interactions[i].region) {
      return false;
    }
  }
  return true;
}

TEST(NonFinite, NanEgoHeadingIsRejected) {
  // Step 12 (not a sample step): before the check the heading change became NaN and the codes
  // came back anyway.
  Scene s = window("nan-ego");
  s.agents[0].states[12].heading_rad = kNaN;
  expect_all(error_of(s), {"scenario 'nan-ego'", "agent 0", "heading_rad", "(nan)", "step 12"});
  // At step 0 too (the pose the frame change reads): rejected before the transform spreads it.
  s = window("nan-ego-0");
  s.agents[0].states[0].heading_rad = kNaN;
  expect_all(error_of(s), {"scenario 'nan-ego-0'", "agent 0", "heading_rad", "step 0"});
}

TEST(NonFinite, NanXOfAnotherVehicleValidAtStepZeroIsRejected) {
  // V2 (agent 2) at step 0: it would rank the rows with a NaN distance.
  Scene s = window("nan-v2");
  s.agents[2].states[0].x_m = kNaN;
  expect_all(error_of(s), {"scenario 'nan-v2'", "agent 2", "x_m", "(nan)", "step 0"});
  // Later in a row vehicle's track (V1, step 33): the trajectory type reads it.
  s = window("nan-v1");
  s.agents[1].states[33].y_m = kNaN;
  expect_all(error_of(s), {"scenario 'nan-v1'", "agent 1", "y_m", "step 33"});
  // An infinite velocity counts as well (the speed bins read it).
  s = window("inf-v1");
  s.agents[1].states[10].vx_mps = std::numeric_limits<double>::infinity();
  expect_all(error_of(s), {"scenario 'inf-v1'", "agent 1", "vx_mps", "(inf)", "step 10"});
}

TEST(NonFinite, InvalidStatesAndUnreadAgentsMayHoldAnything) {
  const Scene clean = window("gaps");
  const SceneCodes expected = extract_codes(clean);
  Scene s = clean;
  // Gaps holding NaNs in the ego's and V1's tracks (steps 20..29: sample 2 goes missing).
  for (int t = 20; t < 30; ++t) {
    for (int a : {0, 1}) {
      auto& st = s.agents[static_cast<size_t>(a)].states[static_cast<size_t>(t)];
      st.valid = false;
      st.x_m = st.y_m = st.heading_rad = st.vx_mps = st.vy_mps = kNaN;
    }
  }
  Scene c = clean;  // the same gaps with finite values
  for (int t = 20; t < 30; ++t) {
    for (int a : {0, 1}) c.agents[static_cast<size_t>(a)].states[static_cast<size_t>(t)].valid = false;
  }
  SceneCodes with_gaps;
  ASSERT_NO_THROW(with_gaps = extract_codes(s));
  EXPECT_TRUE(same_codes(with_gaps, extract_codes(c)));
  EXPECT_EQ(with_gaps.vehicles[0].speed[2], kMissing);  // the gap really is read as a gap
  // A pedestrian with NaN valid states and a vehicle that is not valid at step 0 (no rows): Psi
  // never reads them, the codes are those of the clean scene.
  s = clean;
  SceneBuilder extra(50, 0.1);
  extra.straight_agent({5, 8}, 0, 1.2, scene::AgentType::kPedestrian, 0.5, 0.5);
  extra.straight_agent({-30, 0}, 0, 10).invalidate(0, 5);
  const Scene e = extra.build();
  s.agents.push_back(e.agents[0]);
  s.agents.push_back(e.agents[1]);
  s.agents[3].states[7].x_m = kNaN;
  s.agents[4].states[9].heading_rad = kNaN;
  SceneCodes unread;
  ASSERT_NO_THROW(unread = extract_codes(s)) << error_of(s);
  EXPECT_TRUE(same_codes(unread, expected));
  // A vehicle beyond max_vehicles: only its step-0 state ranks it, later NaNs are not read.
  CodeOptions two;
  two.max_vehicles = 2;  // the ego and V1; V2 (40 m) gets no row
  s = clean;
  s.agents[2].states[30].x_m = kNaN;
  EXPECT_EQ(error_of(s, two), "(no error)");
  s.agents[2].states[0].x_m = kNaN;
  expect_all(error_of(s, two), {"agent 2", "x_m", "step 0"});
}

TEST(NonFinite, NanLanePointIsRejected) {
  Scene s = window("nan-lane");
  s.map.lanes[0].centerline.push_back({kNaN, 0});
  expect_all(error_of(s), {"scenario 'nan-lane'", "lane 0", "id 1", "centreline point 2"});
}

}  // namespace
