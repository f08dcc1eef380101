#include "interacttraj/scene/trajectory_set.h"

#include <cmath>

#include "interacttraj/core/error.h"

namespace itraj::scene {

void TrajectorySet::resize(int agents, int steps) {
  ITRAJ_CHECK(agents >= 0 && steps >= 0, "TrajectorySet: shape must be non-negative, found %d x %d", agents, steps);
  num_agents = agents;
  num_steps = steps;
  const size_t n = static_cast<size_t>(agents) * static_cast<size_t>(steps);
  for (auto* v : {&x, &y, &heading, &vx, &vy}) v->assign(n, 0.0);
  valid.assign(n, 0);
  length.assign(static_cast<size_t>(agents), 0.0);
  width.assign(static_cast<size_t>(agents), 0.0);
  id.assign(static_cast<size_t>(agents), 0);
  source.assign(static_cast<size_t>(agents), -1);
}

TrajectoryView TrajectorySet::view(int agent) const {
  ITRAJ_ASSERT(agent >= 0 && agent < num_agents);
  const size_t o = at(agent, 0);
  return {x.data() + o, y.data() + o, heading.data() + o, valid.data() + o, num_steps};
}

void TrajectorySet::validate(const char* where) const {
  ITRAJ_CHECK(num_agents >= 0 && num_steps >= 0, "%s: TrajectorySet shape %d x %d is negative", where, num_agents,
              num_steps);
  const size_t n = static_cast<size_t>(num_agents) * static_cast<size_t>(num_steps);
  const struct {
    const char* name;
    size_t size;
  } per_step[] = {{"x", x.size()},   {"y", y.size()},   {"heading", heading.size()},
                  {"vx", vx.size()}, {"vy", vy.size()}, {"valid", valid.size()}};
  for (const auto& f : per_step) {
    ITRAJ_CHECK(f.size == n, "%s: TrajectorySet.%s has %zu elements, expected num_agents*num_steps = %d*%d = %zu",
                where, f.name, f.size, num_agents, num_steps, n);
  }
  const struct {
    const char* name;
    size_t size;
  } per_agent[] = {{"length", length.size()}, {"width", width.size()}, {"id", id.size()}, {"source", source.size()}};
  for (const auto& f : per_agent) {
    ITRAJ_CHECK(f.size == static_cast<size_t>(num_agents),
                "%s: TrajectorySet.%s has %zu elements, expected num_agents = %d", where, f.name, f.size, num_agents);
  }
  for (int a = 0; a < num_agents; ++a) {
    const size_t ua = static_cast<size_t>(a);
    ITRAJ_CHECK(std::isfinite(length[ua]) && std::isfinite(width[ua]) && length[ua] >= 0 && width[ua] >= 0,
                "%s: agent row %d: box size must be finite and >= 0, found length %g width %g", where, a, length[ua],
                width[ua]);
    for (int t = 0; t < num_steps; ++t) {
      const size_t i = at(a, t);
      if (!valid[i]) continue;
      if (std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(heading[i]) && std::isfinite(vx[i]) &&
          std::isfinite(vy[i])) {
        continue;
      }
      const struct {
        const char* name;
        double value;
      } fields[] = {{"x", x[i]}, {"y", y[i]}, {"heading", heading[i]}, {"vx", vx[i]}, {"vy", vy[i]}};
      for (const auto& f : fields) {
        ITRAJ_CHECK(std::isfinite(f.value),
                    "%s: agent row %d (scene agent %d) step %d: valid state has a non-finite %s (%g)", where, a,
                    source[ua], t, f.name, f.value);
      }
    }
  }
}

namespace {
bool passes(const Agent& a, const TrajectoryExtractOptions& o) {
  if (o.vehicles_only ? !a.is_vehicle() : a.type == AgentType::kUnset) return false;
  if (o.require_valid_at_step0) return !a.states.empty() && a.states[0].valid;
  for (const auto& s : a.states) {
    if (s.valid) return true;
  }
  return false;
}
}  // namespace

void extract_trajectories(const Scene& scene, const TrajectoryExtractOptions& options, TrajectorySet* out) {
  ITRAJ_ASSERT(out != nullptr);
  const int n_agents = static_cast<int>(scene.agents.size());
  const int T = scene.num_steps;
  ITRAJ_CHECK(T >= 0, "metrics: scene %s has num_steps %d", scene.provenance.scenario_id.c_str(), T);
  // Count the rows first so every array is sized once.
  const bool ego_ok = scene.ego_index >= 0 && scene.ego_index < n_agents;
  int rows = 0;
  for (int i = 0; i < n_agents; ++i) rows += passes(scene.agents[static_cast<size_t>(i)], options) ? 1 : 0;
  if (options.max_agents > 0 && rows > options.max_agents) rows = options.max_agents;
  out->resize(rows, T);
  int r = 0;
  auto put = [&](int i) {
    const Agent& a = scene.agents[static_cast<size_t>(i)];
    ITRAJ_CHECK(static_cast<int>(a.states.size()) == T,
                "metrics: scene %s agent %d (id %lld) has %zu states, expected num_steps = %d",
                scene.provenance.scenario_id.c_str(), i, static_cast<long long>(a.id), a.states.size(), T);
    const size_t ur = static_cast<size_t>(r);
    out->length[ur] = a.length_m;
    out->width[ur] = a.width_m;
    out->id[ur] = a.id;
    out->source[ur] = i;
    for (int t = 0; t < T; ++t) {
      const AgentState& s = a.states[static_cast<size_t>(t)];
      if (!s.valid) continue;
      const size_t k = out->at(r, t);
      out->x[k] = s.x_m;
      out->y[k] = s.y_m;
      out->heading[k] = s.heading_rad;
      out->vx[k] = s.vx_mps;
      out->vy[k] = s.vy_mps;
      out->valid[k] = 1;
    }
    ++r;
  };
  if (ego_ok && r < rows && passes(scene.ego(), options)) put(scene.ego_index);
  for (int i = 0; i < n_agents && r < rows; ++i) {
    if (ego_ok && i == scene.ego_index) continue;
    if (passes(scene.agents[static_cast<size_t>(i)], options)) put(i);
  }
  ITRAJ_ASSERT(r == rows);
}

TrajectorySet extract_trajectories(const Scene& scene, const TrajectoryExtractOptions& options) {
  TrajectorySet s;
  extract_trajectories(scene, options, &s);
  return s;
}

}  // namespace itraj::scene
