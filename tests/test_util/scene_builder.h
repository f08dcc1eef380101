// SceneBuilder: small synthetic scenes for tests, written inline with hand-known values.
//
//   Scene s = SceneBuilder(/*num_steps=*/50, /*dt_s=*/0.1)
//                 .straight_agent({0, 0}, /*heading_rad=*/0, /*speed_mps=*/10)   // ego, index 0
//                 .straight_agent({20, 3.5}, 0, 8)
//                 .lane(1, {{-50, 0}, {50, 0}})
//                 .build();
//
// Frame: whatever frame the caller writes the numbers in (FrameKind::kSource by default).
#pragma once

#include <functional>
#include <vector>

#include "interacttraj/scene/scene.h"

namespace itraj::test {

class SceneBuilder {
 public:
  SceneBuilder(int num_steps = 50, double dt_s = 0.1);
  /// An agent moving at constant velocity along heading_rad from p0 (valid at every step).
  SceneBuilder& straight_agent(scene::Vec2 p0, double heading_rad, double speed_mps,
                               scene::AgentType type = scene::AgentType::kVehicle, double length_m = 4.5,
                               double width_m = 2.0);
  /// An agent whose state at step t is f(t * dt) (position and heading); velocity from finite
  /// differences of the positions.
  SceneBuilder& agent_from(std::function<scene::AgentState(double t_s)> f,
                           scene::AgentType type = scene::AgentType::kVehicle, double length_m = 4.5,
                           double width_m = 2.0);
  /// Marks steps [from, to) of the last added agent invalid.
  SceneBuilder& invalidate(int from, int to);
  SceneBuilder& lane(int64_t id, std::vector<scene::Vec2> centerline, std::vector<int64_t> exits = {},
                     std::vector<int64_t> entries = {});
  SceneBuilder& ego(int index);
  [[nodiscard]] scene::Scene build() const;
  scene::Scene& scene() { return scene_; }

 private:
  scene::Scene scene_;
};

}  // namespace itraj::test
