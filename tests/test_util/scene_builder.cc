#include "test_util/scene_builder.h"

#include <cmath>

namespace itraj::test {

using scene::Agent;
using scene::AgentState;

SceneBuilder::SceneBuilder(int num_steps, double dt_s) {
  scene_.num_steps = num_steps;
  scene_.dt_s = dt_s;
  scene_.provenance.source = "test";
  scene_.provenance.scenario_id = "synthetic";
}

SceneBuilder& SceneBuilder::straight_agent(scene::Vec2 p0, double heading_rad, double speed_mps, scene::AgentType type,
                                           double length_m, double width_m) {
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  return agent_from(
      [=](double t) {
        AgentState st;
        st.x_m = p0.x + c * speed_mps * t;
        st.y_m = p0.y + s * speed_mps * t;
        st.heading_rad = heading_rad;
        st.vx_mps = c * speed_mps;
        st.vy_mps = s * speed_mps;
        st.valid = true;
        return st;
      },
      type, length_m, width_m);
}

SceneBuilder& SceneBuilder::agent_from(std::function<AgentState(double)> f, scene::AgentType type, double length_m,
                                       double width_m) {
  Agent a;
  a.id = static_cast<int64_t>(scene_.agents.size());
  a.type = type;
  a.length_m = length_m;
  a.width_m = width_m;
  a.height_m = 1.5;
  for (int t = 0; t < scene_.num_steps; ++t) {
    AgentState st = f(t * scene_.dt_s);
    st.valid = true;
    a.states.push_back(st);
  }
  // Velocities from central differences where the callback left them zero.
  for (int t = 0; t < scene_.num_steps; ++t) {
    AgentState& st = a.states[static_cast<size_t>(t)];
    if (st.vx_mps != 0.0 || st.vy_mps != 0.0 || scene_.num_steps < 2) continue;
    const int t0 = t > 0 ? t - 1 : t, t1 = t + 1 < scene_.num_steps ? t + 1 : t;
    const double span = (t1 - t0) * scene_.dt_s;
    st.vx_mps = (a.states[static_cast<size_t>(t1)].x_m - a.states[static_cast<size_t>(t0)].x_m) / span;
    st.vy_mps = (a.states[static_cast<size_t>(t1)].y_m - a.states[static_cast<size_t>(t0)].y_m) / span;
  }
  scene_.agents.push_back(std::move(a));
  return *this;
}

SceneBuilder& SceneBuilder::invalidate(int from, int to) {
  auto& states = scene_.agents.back().states;
  for (int t = from; t < to && t < static_cast<int>(states.size()); ++t) {
    states[static_cast<size_t>(t)] = AgentState{};
  }
  return *this;
}

SceneBuilder& SceneBuilder::lane(int64_t id, std::vector<scene::Vec2> centerline, std::vector<int64_t> exits,
                                 std::vector<int64_t> entries) {
  scene::Lane l;
  l.id = id;
  l.type = scene::LaneType::kSurfaceStreet;
  l.speed_limit_mps = 13.9;
  l.centerline = std::move(centerline);
  l.exit_lanes = std::move(exits);
  l.entry_lanes = std::move(entries);
  scene_.map.lanes.push_back(std::move(l));
  return *this;
}

SceneBuilder& SceneBuilder::ego(int index) {
  scene_.ego_index = index;
  return *this;
}

scene::Scene SceneBuilder::build() const { return scene_; }

}  // namespace itraj::test
