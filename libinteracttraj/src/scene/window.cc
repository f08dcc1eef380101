#include "interacttraj/scene/window.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "interacttraj/core/error.h"

namespace itraj::scene {

using geometry::Transform2d;

void WindowOptions::validate() const {
  ITRAJ_CHECK(window_s > 0 && std::isfinite(window_s), "window options: window_s must be > 0, found %g", window_s);
  ITRAJ_CHECK(stride_s > 0 && std::isfinite(stride_s), "window options: stride_s must be > 0, found %g", stride_s);
  ITRAJ_CHECK(max_vehicles >= 1, "window options: max_vehicles must be >= 1, found %d", max_vehicles);
  ITRAJ_CHECK(range_m > 0 && std::isfinite(range_m), "window options: range_m must be > 0, found %g", range_m);
  ITRAJ_CHECK(start_s >= 0, "window options: start_s must be >= 0, found %g", start_s);
}

namespace {

int32_t steps_of(double seconds, double dt) { return static_cast<int32_t>(std::lround(seconds / dt)); }

std::vector<Vec2> transform_points(const std::vector<Vec2>& pts, const Transform2d& tf) {
  std::vector<Vec2> out;
  out.reserve(pts.size());
  for (const Vec2& p : pts) out.push_back(tf.apply_point(p));
  return out;
}

// True when the segment [a, b] meets the box |x| <= r, |y| <= r (Liang-Barsky clipping).
bool segment_meets_box(Vec2 a, Vec2 b, double r) {
  double t0 = 0.0, t1 = 1.0;
  const Vec2 d = b - a;
  const double p[4] = {-d.x, d.x, -d.y, d.y};
  const double q[4] = {a.x + r, r - a.x, a.y + r, r - a.y};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;  // parallel to this edge and outside it
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  return true;
}

// A feature is in range when one of its points, or one of its segments, touches the box: a long
// straight lane (SUMO nets store two points for it) crossing the box counts.
bool any_inside(const std::vector<Vec2>& pts, double range) {
  for (const Vec2& p : pts) {
    if (std::fabs(p.x) <= range && std::fabs(p.y) <= range) return true;
  }
  for (size_t i = 1; i < pts.size(); ++i) {
    if (segment_meets_box(pts[i - 1], pts[i], range)) return true;
  }
  return false;
}

}  // namespace

Scene transform_scene(const Scene& scene, const Transform2d& tf) {
  Scene out = scene;
  for (Agent& a : out.agents) {
    for (AgentState& s : a.states) {
      if (!s.valid) continue;
      const Vec2 p = tf.apply_point(s.position());
      const Vec2 v = tf.apply_vector(s.velocity());
      s.x_m = p.x;
      s.y_m = p.y;
      s.vx_mps = v.x;
      s.vy_mps = v.y;
      s.heading_rad = tf.apply_heading(s.heading_rad);
    }
  }
  for (Lane& l : out.map.lanes) l.centerline = transform_points(l.centerline, tf);
  for (RoadLine& l : out.map.road_lines) l.polyline = transform_points(l.polyline, tf);
  for (RoadEdge& e : out.map.road_edges) e.polyline = transform_points(e.polyline, tf);
  for (Area& a : out.map.areas) a.polygon = transform_points(a.polygon, tf);
  for (StopSign& s : out.map.stop_signs) s.position = tf.apply_point(s.position);
  for (auto& step : out.signals) {
    for (SignalLaneState& s : step) s.stop_point = tf.apply_point(s.stop_point);
  }
  return out;
}

std::vector<int32_t> window_starts(const Scene& source, const WindowOptions& options) {
  options.validate();
  const int32_t len = steps_of(options.window_s, source.dt_s);
  const int32_t stride = std::max<int32_t>(1, steps_of(options.stride_s, source.dt_s));
  const int32_t first = steps_of(options.start_s, source.dt_s);
  std::vector<int32_t> starts;
  if (source.agents.empty()) return starts;
  const Agent& ego = source.ego();
  for (int32_t s = first; s + len <= source.num_steps; s += stride) {
    if (ego.states[static_cast<size_t>(s)].valid) starts.push_back(s);
  }
  return starts;
}

Scene cut_window(const Scene& source, int32_t start, const WindowOptions& options, int32_t ego) {
  options.validate();
  if (ego < 0) ego = source.ego_index;
  const int32_t len = steps_of(options.window_s, source.dt_s);
  ITRAJ_CHECK(len >= 1, "window: window_s %g is shorter than one step of %g s", options.window_s, source.dt_s);
  ITRAJ_CHECK(start >= 0 && start + len <= source.num_steps, "scenario '%s': window [%d, %d) does not fit in %d steps",
              source.provenance.scenario_id.c_str(), start, start + len, source.num_steps);
  ITRAJ_CHECK(ego >= 0 && ego < static_cast<int32_t>(source.agents.size()),
              "scenario '%s': ego index %d out of range [0, %zu)", source.provenance.scenario_id.c_str(), ego,
              source.agents.size());
  const AgentState& e0 = source.agents[static_cast<size_t>(ego)].states[static_cast<size_t>(start)];
  ITRAJ_CHECK(e0.valid, "scenario '%s': ego (agent %d) is not valid at window start step %d",
              source.provenance.scenario_id.c_str(), ego, start);
  const Transform2d tf = Transform2d::into_frame(e0.position(), e0.heading_rad);
  const double range = options.range_m;

  // Select agents by their step-0 position in the ego frame.
  struct Candidate {
    int32_t index;
    double dist2;
  };
  std::vector<Candidate> vehicles, others;
  for (int32_t i = 0; i < static_cast<int32_t>(source.agents.size()); ++i) {
    if (i == ego) continue;
    const Agent& a = source.agents[static_cast<size_t>(i)];
    const AgentState& s = a.states[static_cast<size_t>(start)];
    if (!s.valid) continue;
    const Vec2 p = tf.apply_point(s.position());
    if (std::fabs(p.x) > range || std::fabs(p.y) > range) continue;
    (a.is_vehicle() ? vehicles : others).push_back({i, p.squared_norm()});
  }
  auto nearest_first = [](const Candidate& a, const Candidate& b) {
    return a.dist2 != b.dist2 ? a.dist2 < b.dist2 : a.index < b.index;
  };
  std::stable_sort(vehicles.begin(), vehicles.end(), nearest_first);
  std::stable_sort(others.begin(), others.end(), nearest_first);
  if (static_cast<int>(vehicles.size()) > options.max_vehicles - 1) {
    vehicles.resize(static_cast<size_t>(options.max_vehicles - 1));
  }
  std::vector<int32_t> picked = {ego};
  for (const auto& c : vehicles) picked.push_back(c.index);
  for (const auto& c : others) picked.push_back(c.index);
  std::vector<int32_t> source_to_window(source.agents.size(), -1);
  for (size_t k = 0; k < picked.size(); ++k) source_to_window[static_cast<size_t>(picked[k])] = static_cast<int32_t>(k);

  Scene w;
  w.dt_s = source.dt_s;
  w.num_steps = len;
  if (!source.timestamps_s.empty()) {
    w.timestamps_s.assign(source.timestamps_s.begin() + start, source.timestamps_s.begin() + start + len);
  }
  w.ego_index = 0;
  w.current_time_index = 0;
  for (int32_t idx : picked) {
    const Agent& a = source.agents[static_cast<size_t>(idx)];
    Agent b = a;
    b.states.assign(a.states.begin() + start, a.states.begin() + start + len);
    w.agents.push_back(std::move(b));
  }
  for (int32_t idx : source.tracks_to_predict) {
    const int32_t k = source_to_window[static_cast<size_t>(idx)];
    if (k >= 0) w.tracks_to_predict.push_back(k);
  }
  w.objects_of_interest = source.objects_of_interest;
  if (!source.signals.empty()) {
    w.signals.assign(source.signals.begin() + start, source.signals.begin() + start + len);
  }

  // Labels: keep those that touch the window and whose agents are in it; shift steps.
  auto in_window = [&](int32_t step) { return step >= start && step < start + len; };
  auto map_agent = [&](int32_t a) {
    return a >= 0 && a < static_cast<int32_t>(source_to_window.size()) ? source_to_window[static_cast<size_t>(a)] : -1;
  };
  for (const auto& l : source.labels.lane_changes) {
    const int32_t a = map_agent(l.agent);
    if (a < 0 || !in_window(l.step)) continue;
    LaneChangeLabel m = l;
    m.agent = a;
    m.step -= start;
    w.labels.lane_changes.push_back(m);
  }
  for (const auto& l : source.labels.junction_passages) {
    const int32_t a = map_agent(l.agent);
    if (a < 0 || l.exit_step < start || l.enter_step >= start + len) continue;
    JunctionPassageLabel m = l;
    m.agent = a;
    m.enter_step -= start;
    m.exit_step -= start;
    w.labels.junction_passages.push_back(m);
  }
  for (const auto& l : source.labels.follows) {
    const int32_t f = map_agent(l.follower), ld = map_agent(l.leader);
    if (f < 0 || ld < 0 || l.end_step < start || l.start_step >= start + len) continue;
    FollowLabel m = l;
    m.follower = f;
    m.leader = ld;
    m.start_step = std::max(l.start_step, start) - start;
    m.end_step = std::min(l.end_step, start + len - 1) - start;
    w.labels.follows.push_back(m);
  }
  for (const auto& l : source.labels.conflicts) {
    const int32_t a = map_agent(l.agent_a), b = map_agent(l.agent_b);
    if (a < 0 || b < 0 || !in_window(l.step)) continue;
    ConflictLabel m = l;
    m.agent_a = a;
    m.agent_b = b;
    m.first_agent = l.first_agent >= 0 ? map_agent(l.first_agent) : -1;
    m.step -= start;
    w.labels.conflicts.push_back(m);
  }

  // Map features that touch the box (tested in the ego frame). Each feature's points are moved
  // into a scratch buffer for the test and only the kept features are copied (a WOMD or SUMO
  // source map is far larger than one window's box).
  std::vector<Vec2> moved_pts;
  auto touches = [&](const std::vector<Vec2>& pts) {
    moved_pts.clear();
    for (const Vec2& p : pts) moved_pts.push_back(tf.apply_point(p));
    return any_inside(moved_pts, range);
  };
  auto keep = [&](const auto& features, auto points, auto* out) {
    for (const auto& f : features) {
      if (!touches(f.*points)) continue;
      out->push_back(f);
      out->back().*points = moved_pts;
    }
  };
  keep(source.map.lanes, &Lane::centerline, &w.map.lanes);
  keep(source.map.road_lines, &RoadLine::polyline, &w.map.road_lines);
  keep(source.map.road_edges, &RoadEdge::polyline, &w.map.road_edges);
  keep(source.map.areas, &Area::polygon, &w.map.areas);
  for (const StopSign& s : source.map.stop_signs) {
    if (!touches({s.position})) continue;
    w.map.stop_signs.push_back(s);
    w.map.stop_signs.back().position = moved_pts[0];
  }

  // Agents and signals into the ego frame (the map is already there).
  Scene moved = transform_scene(
      [&] {
        Scene t = w;
        t.map = Map{};
        return t;
      }(),
      tf);
  moved.map = std::move(w.map);
  moved.labels = std::move(w.labels);
  moved.frame = FrameKind::kEgoAtWindowStart;
  moved.provenance = source.provenance;
  moved.provenance.window_start = start;
  // The ego sits exactly at the origin heading +x at step 0 (remove rounding noise).
  AgentState& s0 = moved.agents[0].states[0];
  s0.x_m = 0.0;
  s0.y_m = 0.0;
  s0.heading_rad = 0.0;
  return moved;
}

std::vector<Scene> make_windows(const Scene& source, const WindowOptions& options) {
  std::vector<Scene> out;
  for (int32_t s : window_starts(source, options)) out.push_back(cut_window(source, s, options));
  return out;
}

const Scene& in_ego_frame(const Scene& s, Scene* storage) {
  const AgentState& e0 = s.ego().states.at(0);
  if (!e0.valid || (e0.x_m == 0.0 && e0.y_m == 0.0 && e0.heading_rad == 0.0)) return s;
  *storage = transform_scene(s, Transform2d::into_frame(e0.position(), e0.heading_rad));
  AgentState& z = storage->agents[static_cast<size_t>(storage->ego_index)].states[0];
  z.x_m = z.y_m = z.heading_rad = 0.0;
  storage->frame = FrameKind::kEgoAtWindowStart;
  return *storage;
}

Scene in_ego_frame(Scene s) {
  Scene storage;
  if (&in_ego_frame(s, &storage) == &storage) return storage;
  return s;
}

}  // namespace itraj::scene
