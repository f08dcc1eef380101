#include "generate/route.h"

#include <algorithm>
#include <cmath>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/core/error.h"

namespace itraj::generate::detail {

Route lane_route(const LaneGraph& g, const std::vector<size_t>& seq, double from_m, double to_m) {
  Route r;
  std::vector<std::pair<double, Vec2>> pts;  // arc from the first lane's start, point
  double at = 0.0;
  for (const size_t l : seq) {
    r.lanes.push_back(l);
    r.lane_start.push_back(at);
    const auto& c = g.lane(l).centerline;
    for (size_t k = 0; k < c.size(); ++k) pts.emplace_back(at + g.arc(l)[k], c[k]);
    at += g.length(l);
  }
  size_t lo = 0, hi = pts.size();
  while (lo + 1 < pts.size() && pts[lo + 1].first <= from_m) ++lo;  // last vertex at or before from
  for (size_t k = lo; k < pts.size(); ++k) {
    if (pts[k].first >= to_m) {
      hi = k + 1;
      break;
    }
  }
  lo = lo >= 2 ? lo - 2 : 0;
  hi = std::min(pts.size(), hi + 2);
  for (size_t k = lo; k < hi; ++k) r.path.add(pts[k].second);
  if (r.path.size() < 2) {  // a window inside a run of repeated points: the whole sequence
    r.path = Path();
    lo = 0;
    for (const auto& q : pts) r.path.add(q.second);
  }
  ITRAJ_ASSERT(r.path.size() >= 2);  // the first lane is usable: >= 2 distinct points
  r.path.finish();
  r.origin = pts[lo].first;
  for (double& x : r.lane_start) x -= r.origin;
  return r;
}

Route straight_route(Vec2 p, double heading, double length) {
  Route r;
  r.path.add(p);
  r.path.add(p + unit(heading) * std::max(1.0, length));
  r.path.finish();
  return r;
}

std::optional<double> neighbor_offset(const Plan& plan, const Motion& m, const LaneGraph& g, double sign, double dt,
                                      const BaselineOptions& bo) {
  const int32_t T = static_cast<int32_t>(m.s.size());
  const int32_t mid =
      std::clamp<int32_t>(static_cast<int32_t>(std::lround((m.lc_start + 0.5 * m.lc_duration) / dt)), 0, T - 1);
  const double arc = plan.s0 + m.s[static_cast<size_t>(mid)];
  const Path& path = plan.route->path;
  const double h = path.tangent(arc);
  const Vec2 tan = unit(h);
  const Vec2 p = path.point(arc) + Vec2{-tan.y, tan.x} * plan.offset0;
  const Map& map = *g.map;
  // A qualifying foot lies within 2 m along and neighbor_max_offset_m across: the lane passes
  // within hypot(2, max offset) of p.
  const double reach = std::hypot(2.0, bo.neighbor_max_offset_m);
  auto offset_to = [&](size_t i) -> std::optional<double> {
    const auto proj = g.project(i, p, reach);
    if (!proj || std::fabs(geometry::wrap_angle(proj->heading_rad - h)) > kPi / 6) return std::nullopt;
    const Vec2 d = g.pose_at(i, proj->arc_length_m).point - p;
    if (std::fabs(dot(d, tan)) > 2.0) return std::nullopt;  // p lies beyond that lane's end
    const double off = cross(tan, d);
    if (off * sign < bo.neighbor_min_offset_m || off * sign > bo.neighbor_max_offset_m) return std::nullopt;
    return off;
  };
  if (plan.on_lane) {
    size_t at = 0;
    for (size_t i = 0; i < plan.route->lanes.size(); ++i) {
      if (plan.route->lane_start[i] <= arc) at = i;
    }
    const Lane& l = map.lanes[plan.route->lanes[at]];
    for (const int64_t id : sign > 0 ? l.left_neighbors : l.right_neighbors) {
      const int j = g.find(id);
      if (j < 0) continue;
      if (const auto off = offset_to(static_cast<size_t>(j))) return off;
    }
  }
  std::optional<double> best;
  for (size_t i = 0; i < map.lanes.size(); ++i) {
    if (!g.usable(i)) continue;
    const auto& rl = plan.route->lanes;
    if (std::find(rl.begin(), rl.end(), i) != rl.end()) continue;
    const auto off = offset_to(i);
    if (off && (!best || std::fabs(*off) < std::fabs(*best))) best = off;
  }
  return best;
}

Vec2 position_at(const Plan& plan, const Motion& m, int32_t t, double dt, bool is_ego, double* tangent) {
  const size_t i = static_cast<size_t>(t);
  double lateral = plan.offset0;
  if (plan.lc_offset != 0.0) lateral += plan.lc_offset * smooth_step5((t * dt - m.lc_start) / m.lc_duration);
  Vec2 p;
  double h;
  plan.route->path.pose(plan.s0 + m.s[i], &p, &h);
  if (lateral != 0.0) p = p + Vec2{-std::sin(h), std::cos(h)} * lateral;
  if (tangent) *tangent = plan.on_lane ? h : plan.still_heading;
  if (is_ego && t == 0) p = {0.0, 0.0};
  return p;
}

void sample(const Plan& plan, const Motion& m, bool is_ego, double dt, std::vector<scene::AgentState>* out,
            std::vector<std::pair<Vec2, double>>* buffer) {
  const int32_t T = static_cast<int32_t>(m.s.size());
  auto& pt = *buffer;  // position, route tangent
  pt.resize(static_cast<size_t>(T));
  for (int32_t t = 0; t < T; ++t) {
    auto& e = pt[static_cast<size_t>(t)];
    e.first = position_at(plan, m, t, dt, is_ego, &e.second);
  }
  out->assign(static_cast<size_t>(T), scene::AgentState{});
  for (int32_t t = 0; t < T; ++t) {
    const size_t i = static_cast<size_t>(t);
    if (!m.valid[i]) continue;
    const Vec2 d =
        pt[static_cast<size_t>(std::min(T - 1, t + 1))].first - pt[static_cast<size_t>(std::max(0, t - 1))].first;
    double h = d.norm() > 1e-4 ? std::atan2(d.y, d.x) : pt[i].second;
    if (is_ego && t == 0) h = 0.0;
    scene::AgentState& st = (*out)[i];
    st.x_m = pt[i].first.x;
    st.y_m = pt[i].first.y;
    st.heading_rad = geometry::wrap_angle(h);
    st.vx_mps = m.v[i] * std::cos(st.heading_rad);
    st.vy_mps = m.v[i] * std::sin(st.heading_rad);
    st.valid = true;
  }
}

int classify(const std::vector<scene::AgentState>& states, double dt, const CodeOptions& o, const Map* map,
             scene::Agent* scratch) {
  scratch->states = states;
  const codes::TrajectoryFeatures f =
      codes::trajectory_features(*scratch, dt, o, map && !map->lanes.empty() ? map : nullptr);
  return static_cast<int>(codes::classify_trajectory(f, o));
}
}  // namespace itraj::generate::detail
