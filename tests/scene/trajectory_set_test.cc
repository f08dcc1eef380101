// scene::TrajectorySet: the array form of a scene's trajectories (what the metrics read).
#include "interacttraj/scene/trajectory_set.h"

#include <gtest/gtest.h>

#include "interacttraj/core/error.h"
#include "test_util/scene_builder.h"

namespace itraj::scene {
namespace {

using itraj::test::SceneBuilder;

TEST(TrajectorySet, ExtractPutsTheEgoFirstAndDropsAgentsNeverValid) {
  SceneBuilder b(10, 0.1);
  b.straight_agent({0, 0}, 0, 1).straight_agent({5, 0}, 0, 1).invalidate(0, 10).straight_agent({9, 0}, 0, 1);
  b.ego(2);
  const TrajectorySet s = extract_trajectories(b.build());
  ASSERT_EQ(s.num_agents, 2);
  EXPECT_EQ(s.source, (std::vector<int32_t>{2, 0}));
  EXPECT_DOUBLE_EQ(s.x[s.at(0, 0)], 9.0);
  s.validate("test");
  TrajectorySet broken = s;
  broken.length.pop_back();
  EXPECT_THROW(broken.validate("test"), itraj::Error);
}

TEST(TrajectorySet, ExtractOptionsFilterTypesAndStepZeroAndCapTheRows) {
  SceneBuilder b(10, 0.1);
  b.straight_agent({0, 0}, 0, 1).straight_agent({5, 0}, 0, 1).invalidate(0, 1).straight_agent({9, 0}, 0, 1);
  Scene s = b.build();
  s.agents[2].type = AgentType::kPedestrian;
  TrajectoryExtractOptions o;
  EXPECT_EQ(extract_trajectories(s, o).num_agents, 2);  // vehicles only: rows 0 and 1
  o.vehicles_only = false;
  EXPECT_EQ(extract_trajectories(s, o).num_agents, 3);
  o.require_valid_at_step0 = true;  // agent 1 is invalid at step 0
  const TrajectorySet t0 = extract_trajectories(s, o);
  EXPECT_EQ(t0.source, (std::vector<int32_t>{0, 2}));
  o.require_valid_at_step0 = false;
  o.max_agents = 2;
  EXPECT_EQ(extract_trajectories(s, o).source, (std::vector<int32_t>{0, 1}));
}

}  // namespace
}  // namespace itraj::scene
