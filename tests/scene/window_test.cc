#include "interacttraj/scene/window.h"

#include <gtest/gtest.h>

#include <cmath>

#include "interacttraj/core/error.h"
#include "test_util/scene_builder.h"

using namespace itraj;
using scene::AgentType;
using scene::Scene;
using test::SceneBuilder;
constexpr double kPi = geometry::kPi;

namespace {

// World frame: the ego starts at (100, 200) heading north (+y, pi/2) at 10 m/s.
//   agent 1  vehicle at (100, 230) heading north  -> 30 m straight ahead: ego frame (30, 0), heading 0
//   agent 2  vehicle at ( 90, 200) heading north  -> 10 m to the ego's left: ego frame (0, 10)
//   agent 3  vehicle at (100, 260)                -> 60 m ahead: outside the 50 m box, dropped
//   agent 4  pedestrian at (95, 205)              -> d = (-5, +5) world; rotating by -pi/2 maps
//                                                    (dx, dy) to (dy, -dx) = (5, 5)
//   agent 5  vehicle at (101, 201), invalid at step 0 -> dropped
// Lanes: 7 runs (100,150)->(100,250), which is (-50,0)->(50,0) in the ego frame; 8 is far away.
Scene make_world() {
  SceneBuilder b(/*num_steps=*/91, /*dt_s=*/0.1);
  b.straight_agent({100, 200}, kPi / 2, 10);
  b.straight_agent({100, 230}, kPi / 2, 8);
  b.straight_agent({90, 200}, kPi / 2, 9);
  b.straight_agent({100, 260}, kPi / 2, 9);
  b.straight_agent({95, 205}, 0, 1.0, AgentType::kPedestrian, 0.5, 0.5);
  b.straight_agent({101, 201}, 0, 1.0).invalidate(0, 5);
  b.lane(7, {{100, 150}, {100, 250}});
  b.lane(8, {{500, 500}, {600, 500}});
  Scene s = b.build();
  s.tracks_to_predict = {1, 3};
  return s;
}

}  // namespace

TEST(Window, EgoAtOriginHeadingPlusX) {
  const Scene w = scene::cut_window(make_world(), 0, scene::WindowOptions{});
  EXPECT_EQ(w.frame, scene::FrameKind::kEgoAtWindowStart);
  EXPECT_EQ(w.num_steps, 50);  // 5 s at 10 Hz
  EXPECT_EQ(w.ego_index, 0);
  const auto& e0 = w.agents[0].states[0];
  EXPECT_EQ(e0.x_m, 0.0);
  EXPECT_EQ(e0.y_m, 0.0);
  EXPECT_EQ(e0.heading_rad, 0.0);
  // 10 m/s north becomes 10 m/s along +x; after 1 s (step 10) the ego is at (10, 0).
  EXPECT_NEAR(e0.vx_mps, 10, 1e-9);
  EXPECT_NEAR(e0.vy_mps, 0, 1e-9);
  EXPECT_NEAR(w.agents[0].states[10].x_m, 10, 1e-9);
  EXPECT_NEAR(w.agents[0].states[10].y_m, 0, 1e-9);
}

TEST(Window, SelectsVehiclesInRangeNearestFirstThenOthers) {
  const Scene w = scene::cut_window(make_world(), 0, scene::WindowOptions{});
  // ego, vehicle 2 (10 m), vehicle 1 (30 m), then the pedestrian.
  ASSERT_EQ(w.agents.size(), 4u);
  EXPECT_EQ(w.agents[1].id, 2);
  EXPECT_NEAR(w.agents[1].states[0].x_m, 0, 1e-9);
  EXPECT_NEAR(w.agents[1].states[0].y_m, 10, 1e-9);
  EXPECT_EQ(w.agents[2].id, 1);
  EXPECT_NEAR(w.agents[2].states[0].x_m, 30, 1e-9);
  EXPECT_NEAR(w.agents[2].states[0].y_m, 0, 1e-9);
  EXPECT_NEAR(w.agents[2].states[0].heading_rad, 0, 1e-9);
  EXPECT_EQ(w.agents[3].type, AgentType::kPedestrian);
  EXPECT_NEAR(w.agents[3].states[0].x_m, 5, 1e-9);
  EXPECT_NEAR(w.agents[3].states[0].y_m, 5, 1e-9);
  // The pedestrian heads east (world 0) = -pi/2 in a frame that looks north.
  EXPECT_NEAR(w.agents[3].states[0].heading_rad, -kPi / 2, 1e-9);
  // tracks_to_predict {1, 3}: agent 1 is window agent 2; agent 3 was dropped.
  ASSERT_EQ(w.tracks_to_predict.size(), 1u);
  EXPECT_EQ(w.tracks_to_predict[0], 2);
}

TEST(Window, MaxVehiclesCountsTheEgoAndIgnoresPedestrians) {
  scene::WindowOptions o;
  o.max_vehicles = 2;
  const Scene w = scene::cut_window(make_world(), 0, o);
  ASSERT_EQ(w.agents.size(), 3u);  // ego + nearest vehicle + the pedestrian
  EXPECT_EQ(w.agents[1].id, 2);
  EXPECT_EQ(w.agents[2].type, AgentType::kPedestrian);
  EXPECT_EQ(w.num_vehicles(), 2);
}

TEST(Window, KeepsMapFeaturesInsideTheBoxInTheEgoFrame) {
  const Scene w = scene::cut_window(make_world(), 0, scene::WindowOptions{});
  ASSERT_EQ(w.map.lanes.size(), 1u);
  EXPECT_EQ(w.map.lanes[0].id, 7);
  EXPECT_NEAR(w.map.lanes[0].centerline[0].x, -50, 1e-9);
  EXPECT_NEAR(w.map.lanes[0].centerline[0].y, 0, 1e-9);
  EXPECT_NEAR(w.map.lanes[0].centerline[1].x, 50, 1e-9);
}

TEST(Window, KeepsALongLaneWhoseEndsAreBothOutsideTheBox) {
  // Lane 9 runs (300, 200) -> (-100, 200) in the world: a straight two-point centreline whose
  // ends are 200 m from the ego but which passes right through it (y = 200 is the ego's row).
  // In the ego frame (rotation by -pi/2: (dx, dy) -> (dy, -dx)) the ends are (0, -200) and (0, 200).
  Scene s = make_world();
  scene::Lane l;
  l.id = 9;
  l.centerline = {{300, 200}, {-100, 200}};
  s.map.lanes.push_back(l);
  // Lane 10 is parallel to it but 60 m away: (300, 260) -> (-100, 260), ego frame x = 60.
  l.id = 10;
  l.centerline = {{300, 260}, {-100, 260}};
  s.map.lanes.push_back(l);
  const Scene w = scene::cut_window(s, 0, scene::WindowOptions{});
  std::vector<int64_t> ids;
  for (const auto& lane : w.map.lanes) ids.push_back(lane.id);
  EXPECT_EQ(ids, (std::vector<int64_t>{7, 9}));
}

TEST(Window, RangeOptionShrinksTheBox) {
  scene::WindowOptions o;
  o.range_m = 20;  // vehicle 1 at 30 m is now outside
  const Scene w = scene::cut_window(make_world(), 0, o);
  for (const auto& a : w.agents) EXPECT_NE(a.id, 1);
}

TEST(Window, StartsRespectLengthStrideAndEgoValidity) {
  Scene s = make_world();
  scene::WindowOptions o;
  // 91 steps, windows of 50: with the default 5 s stride only start 0 fits.
  EXPECT_EQ(scene::window_starts(s, o), (std::vector<int32_t>{0}));
  o.stride_s = 1.0;
  EXPECT_EQ(scene::window_starts(s, o), (std::vector<int32_t>{0, 10, 20, 30, 40}));
  s.agents[0].states[20].valid = false;  // the ego is missing at step 20
  EXPECT_EQ(scene::window_starts(s, o), (std::vector<int32_t>{0, 10, 30, 40}));
  EXPECT_THROW(scene::cut_window(s, 20, o), Error);
  EXPECT_THROW(scene::cut_window(s, 45, o), Error);  // 45 + 50 > 91
}

TEST(Window, LaterWindowIsExpressedAtItsOwnFirstStep) {
  scene::WindowOptions o;
  o.stride_s = 1.0;
  const Scene w = scene::cut_window(make_world(), 10, o);
  EXPECT_EQ(w.provenance.window_start, 10);
  // At source step 10 (t = 1 s) the ego (10 m/s) is at (100, 210) and vehicle 1 (8 m/s) at
  // (100, 238): 28 m ahead.
  EXPECT_NEAR(w.agents[0].states[0].x_m, 0, 1e-12);
  bool found = false;
  for (const auto& a : w.agents) {
    if (a.id != 1) continue;
    found = true;
    EXPECT_NEAR(a.states[0].x_m, 28, 1e-9);
    EXPECT_NEAR(a.states[0].y_m, 0, 1e-9);
  }
  EXPECT_TRUE(found);
}

TEST(Window, OtherEgoCanBeChosen) {
  // Around vehicle 1 at (100, 230): the old ego is 30 m behind it, at (-30, 0).
  const Scene w = scene::cut_window(make_world(), 0, scene::WindowOptions{}, /*ego=*/1);
  EXPECT_EQ(w.agents[0].id, 1);
  bool found = false;
  for (const auto& a : w.agents) {
    if (a.id != 0) continue;
    found = true;
    EXPECT_NEAR(a.states[0].x_m, -30, 1e-9);
  }
  EXPECT_TRUE(found);
}

TEST(Window, LabelsAreCutAndReindexed) {
  Scene s = make_world();
  s.labels.lane_changes.push_back({/*agent=*/1, /*step=*/30, scene::LaneChangeDirection::kLeft, "speedGain"});
  s.labels.lane_changes.push_back({/*agent=*/1, /*step=*/70, scene::LaneChangeDirection::kLeft, "late"});
  s.labels.lane_changes.push_back({/*agent=*/3, /*step=*/10, scene::LaneChangeDirection::kRight, "dropped agent"});
  s.labels.follows.push_back({/*follower=*/0, /*leader=*/1, /*start=*/0, /*end=*/90});
  const Scene w = scene::cut_window(s, 0, scene::WindowOptions{});
  ASSERT_EQ(w.labels.lane_changes.size(), 1u);
  EXPECT_EQ(w.labels.lane_changes[0].agent, 2);  // source agent 1 is window agent 2
  EXPECT_EQ(w.labels.lane_changes[0].step, 30);
  ASSERT_EQ(w.labels.follows.size(), 1u);
  EXPECT_EQ(w.labels.follows[0].end_step, 49);  // clipped to the window
}

TEST(Window, BadOptionsAreNamed) {
  scene::WindowOptions o;
  o.max_vehicles = 0;
  try {
    (void)scene::window_starts(make_world(), o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("max_vehicles"), std::string::npos);
  }
}

TEST(Validate, NamesTheInconsistency) {
  Scene s = make_world();
  s.agents[2].states.pop_back();
  try {
    scene::validate(s, "x.h5");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("x.h5: agent 2"), std::string::npos) << e.what();
  }
}

TEST(InEgoFrame, MovesASourceSceneAndLeavesOneAlreadyThere) {
  const Scene world = make_world();  // ego at (100, 200) heading north
  Scene storage;
  const Scene& moved = scene::in_ego_frame(world, &storage);
  ASSERT_EQ(&moved, &storage);
  EXPECT_EQ(moved.frame, scene::FrameKind::kEgoAtWindowStart);
  const auto& e0 = moved.ego().states[0];
  EXPECT_EQ(e0.x_m, 0.0);  // exactly, not within rounding
  EXPECT_EQ(e0.y_m, 0.0);
  EXPECT_EQ(e0.heading_rad, 0.0);
  // Agent 1, 30 m straight ahead (north) of the ego: (30, 0) heading 0; lane 7 runs along +x.
  EXPECT_NEAR(moved.agents[1].states[0].x_m, 30.0, 1e-9);
  EXPECT_NEAR(moved.agents[1].states[0].y_m, 0.0, 1e-9);
  EXPECT_NEAR(moved.agents[1].states[0].heading_rad, 0.0, 1e-12);
  EXPECT_NEAR(moved.map.lanes[0].centerline.front().x, -50.0, 1e-9);
  EXPECT_NEAR(moved.map.lanes[0].centerline.front().y, 0.0, 1e-9);
  EXPECT_EQ(moved.agents.size(), world.agents.size());  // nothing cut: a frame change only

  // Already in the ego frame: the same object back, storage untouched.
  Scene again;
  EXPECT_EQ(&scene::in_ego_frame(moved, &again), &moved);
  EXPECT_TRUE(again.agents.empty());
  // By value: the same numbers as the storage form.
  const Scene by_value = scene::in_ego_frame(world);
  EXPECT_EQ(by_value.agents[1].states[0].x_m, moved.agents[1].states[0].x_m);
  EXPECT_EQ(by_value.frame, scene::FrameKind::kEgoAtWindowStart);

  // An ego invalid at step 0 is left where it is (there is no pose to move to).
  Scene invalid = world;
  invalid.agents[static_cast<size_t>(invalid.ego_index)].states[0].valid = false;
  Scene unused;
  EXPECT_EQ(&scene::in_ego_frame(invalid, &unused), &invalid);
}
