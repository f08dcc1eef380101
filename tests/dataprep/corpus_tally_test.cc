// dataprep::CorpusTally and stops_after_moving: the corpus counts of apps/corpus-report.
#include "interacttraj/dataprep/corpus_tally.h"

#include <gtest/gtest.h>

#include <vector>

#include "test_util/scene_builder.h"

namespace itraj::dataprep {
namespace {

// An agent with the given speed (m/s, along +x) at each step; < 0: an invalid step.
scene::Agent with_speeds(const std::vector<double>& v) {
  scene::Scene s = test::SceneBuilder(static_cast<int>(v.size()), 0.1).straight_agent({0, 0}, 0, 1).build();
  scene::Agent a = s.agents[0];
  for (size_t t = 0; t < v.size(); ++t) {
    a.states[t].valid = v[t] >= 0;
    a.states[t].vx_mps = v[t];
    a.states[t].vy_mps = 0;
  }
  return a;
}

std::vector<double> run(std::vector<double> v, double speed, int n) {
  v.insert(v.end(), static_cast<size_t>(n), speed);
  return v;
}

TEST(StopsAfterMoving, TenSlowStepsAfterMovingIsAStop) {
  EXPECT_TRUE(stops_after_moving(with_speeds(run(run({}, 5.0, 3), 0.0, 10))));
  EXPECT_FALSE(stops_after_moving(with_speeds(run(run({}, 5.0, 3), 0.0, 9))));  // 0.9 s only
  // 0.5 m/s is moving, just below is slow.
  EXPECT_FALSE(stops_after_moving(with_speeds(run(run({}, 5.0, 3), kStopSpeedMps, 20))));
  EXPECT_TRUE(stops_after_moving(with_speeds(run(run({}, 5.0, 3), 0.49, 10))));
}

TEST(StopsAfterMoving, StandingStillFromTheStartOrAnInvalidStepInBetweenIsNot) {
  EXPECT_FALSE(stops_after_moving(with_speeds(run({}, 0.0, 30))));  // parked: never moved
  // Slow 5 + invalid + slow 5: the count restarts at the invalid step.
  std::vector<double> v = run(run({}, 5.0, 3), 0.0, 5);
  v.push_back(-1);
  v = run(v, 0.0, 5);
  EXPECT_FALSE(stops_after_moving(with_speeds(v)));
  v = run(v, 0.0, 5);  // now 10 in a row after the gap
  EXPECT_TRUE(stops_after_moving(with_speeds(v)));
}

TEST(CorpusTally, CountsLabelsAndInteractiveWindows) {
  test::SceneBuilder b(20, 0.1);
  b.straight_agent({0, 0}, 0, 10).straight_agent({10, 0}, 0, 10).straight_agent({-10, 0}, 0, 10);
  b.straight_agent({0, 5}, 0, 1, scene::AgentType::kPedestrian);
  scene::Scene s = b.build();
  s.agents[2] = with_speeds(run(run({}, 5.0, 5), 0.0, 15));  // a stop
  s.labels.lane_changes.push_back({});
  s.labels.lane_changes.back().agent = 1;
  scene::JunctionPassageLabel left, straight, turnaround;
  left.direction = scene::TurnDirection::kPartlyLeft;
  turnaround.direction = scene::TurnDirection::kTurnaround;
  s.labels.junction_passages = {left, straight, turnaround};
  s.labels.follows.resize(2);
  scene::ConflictLabel crossing_with_ego, following;
  crossing_with_ego.type = scene::ConflictType::kCrossing;
  crossing_with_ego.agent_a = 2;
  crossing_with_ego.agent_b = s.ego_index;
  following.type = scene::ConflictType::kFollowing;
  s.labels.conflicts = {crossing_with_ego, following};

  CorpusTally t;
  t.add(s);
  scene::Scene plain = test::SceneBuilder(20, 0.1).straight_agent({0, 0}, 0, 10).build();
  t.add(plain);
  EXPECT_EQ(t.windows, 2);
  EXPECT_EQ(t.agents, 5);
  EXPECT_EQ(t.vehicles, 4);
  EXPECT_EQ(t.stops, 1);
  EXPECT_EQ(t.lane_changes, 1);
  EXPECT_EQ(t.turns, 2);
  EXPECT_EQ(t.turns_left, 1);
  EXPECT_EQ(t.turns_right, 0);
  EXPECT_EQ(t.turnarounds, 1);
  EXPECT_EQ(t.follows, 2);
  EXPECT_EQ(t.crossing, 1);
  EXPECT_EQ(t.merging, 0);
  EXPECT_EQ(t.ssm_following, 1);
  EXPECT_EQ(t.with_lane_change, 1);
  EXPECT_EQ(t.with_crossing, 1);
  EXPECT_EQ(t.with_merge, 0);
  EXPECT_EQ(t.interactive, 1);
  EXPECT_EQ(t.interactive_ego, 1);  // the crossing involves the ego

  // A lane change of a non-ego vehicle alone: interactive, not with the ego.
  scene::Scene lc = plain;
  lc.agents.push_back(lc.agents[0]);
  lc.labels.lane_changes.push_back({});
  lc.labels.lane_changes.back().agent = 1;
  CorpusTally u;
  u.add(lc);
  EXPECT_EQ(u.interactive, 1);
  EXPECT_EQ(u.interactive_ego, 0);
}

}  // namespace
}  // namespace itraj::dataprep
