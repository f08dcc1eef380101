#include "interacttraj/scene/scene.h"

#include <cmath>
#include <tuple>

#include "interacttraj/core/error.h"

namespace itraj::scene {

const char* first_non_finite_field(const AgentState& s, double* value) {
  if (all_finite(s)) return nullptr;
  const struct {
    const char* name;
    double v;
  } fields[] = {
      {"x_m", s.x_m}, {"y_m", s.y_m}, {"heading_rad", s.heading_rad}, {"vx_mps", s.vx_mps}, {"vy_mps", s.vy_mps}};
  for (const auto& f : fields) {
    if (!std::isfinite(f.v)) {
      *value = f.v;
      return f.name;
    }
  }
  return nullptr;
}

const char* to_string(AgentType t) {
  switch (t) {
    case AgentType::kUnset:
      return "unset";
    case AgentType::kVehicle:
      return "vehicle";
    case AgentType::kPedestrian:
      return "pedestrian";
    case AgentType::kCyclist:
      return "cyclist";
    case AgentType::kOther:
      return "other";
  }
  return "invalid";
}

int Scene::num_vehicles() const {
  int n = 0;
  for (const auto& a : agents) n += a.is_vehicle() ? 1 : 0;
  return n;
}

bool operator==(const Lane& a, const Lane& b) {
  return std::tie(a.id, a.type, a.speed_limit_mps, a.interpolating, a.is_junction_internal, a.centerline, a.entry_lanes,
                  a.exit_lanes, a.left_neighbors, a.right_neighbors) ==
         std::tie(b.id, b.type, b.speed_limit_mps, b.interpolating, b.is_junction_internal, b.centerline, b.entry_lanes,
                  b.exit_lanes, b.left_neighbors, b.right_neighbors);
}
bool operator==(const RoadLine& a, const RoadLine& b) {
  return std::tie(a.id, a.type, a.polyline) == std::tie(b.id, b.type, b.polyline);
}
bool operator==(const RoadEdge& a, const RoadEdge& b) {
  return std::tie(a.id, a.type, a.polyline) == std::tie(b.id, b.type, b.polyline);
}
bool operator==(const Area& a, const Area& b) {
  return std::tie(a.id, a.type, a.polygon) == std::tie(b.id, b.type, b.polygon);
}
bool operator==(const StopSign& a, const StopSign& b) {
  return std::tie(a.id, a.lanes, a.position) == std::tie(b.id, b.lanes, b.position);
}
bool operator==(const SignalLaneState& a, const SignalLaneState& b) {
  return std::tie(a.lane_id, a.state, a.stop_point) == std::tie(b.lane_id, b.state, b.stop_point);
}
bool operator==(const Map& a, const Map& b) {
  return std::tie(a.lanes, a.road_lines, a.road_edges, a.areas, a.stop_signs) ==
         std::tie(b.lanes, b.road_lines, b.road_edges, b.areas, b.stop_signs);
}
bool operator==(const LaneChangeLabel& a, const LaneChangeLabel& b) {
  return std::tie(a.agent, a.step, a.direction, a.reason) == std::tie(b.agent, b.step, b.direction, b.reason);
}
bool operator==(const JunctionPassageLabel& a, const JunctionPassageLabel& b) {
  return std::tie(a.agent, a.enter_step, a.exit_step, a.direction, a.roundabout) ==
         std::tie(b.agent, b.enter_step, b.exit_step, b.direction, b.roundabout);
}
bool operator==(const FollowLabel& a, const FollowLabel& b) {
  return std::tie(a.follower, a.leader, a.start_step, a.end_step) ==
         std::tie(b.follower, b.leader, b.start_step, b.end_step);
}
bool operator==(const ConflictLabel& a, const ConflictLabel& b) {
  return std::tie(a.agent_a, a.agent_b, a.type, a.step, a.first_agent, a.min_ttc_s, a.pet_s) ==
         std::tie(b.agent_a, b.agent_b, b.type, b.step, b.first_agent, b.min_ttc_s, b.pet_s);
}
bool operator==(const Labels& a, const Labels& b) {
  return std::tie(a.lane_changes, a.junction_passages, a.follows, a.conflicts) ==
         std::tie(b.lane_changes, b.junction_passages, b.follows, b.conflicts);
}
bool operator==(const Provenance& a, const Provenance& b) {
  return std::tie(a.source, a.file, a.scenario_id, a.record_offset, a.window_start) ==
         std::tie(b.source, b.file, b.scenario_id, b.record_offset, b.window_start);
}
bool operator==(const Scene& a, const Scene& b) {
  return std::tie(a.dt_s, a.num_steps, a.timestamps_s, a.agents, a.ego_index, a.current_time_index, a.tracks_to_predict,
                  a.objects_of_interest, a.map, a.signals, a.labels, a.frame, a.provenance) ==
         std::tie(b.dt_s, b.num_steps, b.timestamps_s, b.agents, b.ego_index, b.current_time_index, b.tracks_to_predict,
                  b.objects_of_interest, b.map, b.signals, b.labels, b.frame, b.provenance);
}

void validate(const Scene& s, const std::string& where) {
  ITRAJ_CHECK(s.dt_s > 0 && std::isfinite(s.dt_s), "%s: dt_s must be > 0, found %g", where.c_str(), s.dt_s);
  ITRAJ_CHECK(s.num_steps > 0, "%s: num_steps must be > 0, found %d", where.c_str(), s.num_steps);
  ITRAJ_CHECK(!s.agents.empty(), "%s: scene has no agents", where.c_str());
  ITRAJ_CHECK(s.ego_index >= 0 && s.ego_index < static_cast<int32_t>(s.agents.size()),
              "%s: ego_index %d out of range [0, %zu)", where.c_str(), s.ego_index, s.agents.size());
  ITRAJ_CHECK(s.timestamps_s.empty() || static_cast<int32_t>(s.timestamps_s.size()) == s.num_steps,
              "%s: %zu timestamps, expected num_steps = %d", where.c_str(), s.timestamps_s.size(), s.num_steps);
  ITRAJ_CHECK(s.signals.empty() || static_cast<int32_t>(s.signals.size()) == s.num_steps,
              "%s: %zu signal steps, expected num_steps = %d", where.c_str(), s.signals.size(), s.num_steps);
  for (size_t i = 0; i < s.agents.size(); ++i) {
    const Agent& a = s.agents[i];
    ITRAJ_CHECK(static_cast<int32_t>(a.states.size()) == s.num_steps,
                "%s: agent %zu (id %lld) has %zu states, expected num_steps = %d", where.c_str(), i,
                static_cast<long long>(a.id), a.states.size(), s.num_steps);
    for (size_t t = 0; t < a.states.size(); ++t) {
      const AgentState& st = a.states[t];
      if (!st.valid) continue;
      ITRAJ_CHECK(std::isfinite(st.x_m) && std::isfinite(st.y_m) && std::isfinite(st.heading_rad) &&
                      std::isfinite(st.vx_mps) && std::isfinite(st.vy_mps),
                  "%s: agent %zu (id %lld) step %zu: non-finite value in a valid state", where.c_str(), i,
                  static_cast<long long>(a.id), t);
    }
  }
  for (int32_t idx : s.tracks_to_predict) {
    ITRAJ_CHECK(idx >= 0 && idx < static_cast<int32_t>(s.agents.size()),
                "%s: tracks_to_predict index %d out of range [0, %zu)", where.c_str(), idx, s.agents.size());
  }
}

}  // namespace itraj::scene
