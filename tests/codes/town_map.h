// A synthetic town for the lane-index tests and bench_codes_metrics: a square grid of two-way
// roads (two lanes each way) with a four-way junction at every crossing, each junction with
// straight, left and right movements from its approach lanes, centrelines sampled every 0.5 m
// (as WOMD's), and 32 vehicles driving its lane graph (some changing lanes, some turning),
// the ego first. The scene is returned in the ego's frame (a window). Header-only; depends on
// scene and geometry only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include "interacttraj/geometry/vec2.h"
#include "interacttraj/scene/scene.h"
#include "interacttraj/scene/window.h"

namespace itraj::test::town {

using geometry::Vec2;

struct TownOptions {
  int roads = 5;            ///< roads per direction (roads x roads junctions)
  double spacing_m = 40.0;  ///< between parallel roads
  double junction_half_m = 8.0;
  int vehicles = 32;
  uint32_t seed = 1;
};

namespace detail {

inline Vec2 rot(Vec2 v, int quarter) {  // rotate by quarter * 90 deg
  for (int q = 0; q < (quarter % 4 + 4) % 4; ++q) v = {-v.y, v.x};
  return v;
}

inline std::vector<Vec2> sample_segment(Vec2 a, Vec2 b) {
  std::vector<Vec2> pts;
  const int n = std::max(1, static_cast<int>(std::ceil(distance(a, b) / 0.5)));
  for (int k = 0; k <= n; ++k) pts.push_back(a + (b - a) * (static_cast<double>(k) / n));
  return pts;
}

// A quarter circle from a (heading h0) turning by sign * 90 deg with radius r.
inline std::vector<Vec2> sample_quarter(Vec2 a, Vec2 h0, int sign, double r) {
  const Vec2 n = sign > 0 ? Vec2{-h0.y, h0.x} : Vec2{h0.y, -h0.x};
  const Vec2 c = a + n * r;
  std::vector<Vec2> pts;
  const int k = std::max(2, static_cast<int>(std::ceil(0.5 * geometry::kPi * r / 0.5)));
  for (int i = 0; i <= k; ++i) {
    const double phi = 0.5 * geometry::kPi * i / k;
    pts.push_back(c - n * (r * std::cos(phi)) + h0 * (r * std::sin(phi)));
  }
  return pts;
}

// Arc-length walk along a chain of lanes.
struct Chain {
  std::vector<Vec2> pts;
  std::vector<double> arc;
  void add(const std::vector<Vec2>& p) {
    for (const Vec2& q : p) {
      if (!pts.empty() && distance(pts.back(), q) < 1e-9) continue;
      arc.push_back(pts.empty() ? 0.0 : arc.back() + distance(pts.back(), q));
      pts.push_back(q);
    }
  }
  // Point and unit direction at arc s (clamped).
  void at(double s, Vec2* p, Vec2* d) const {
    s = std::clamp(s, 0.0, arc.back());
    size_t k = static_cast<size_t>(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
    k = std::clamp<size_t>(k, 1, pts.size() - 1);
    const double seg = arc[k] - arc[k - 1];
    const double t = seg > 0 ? (s - arc[k - 1]) / seg : 0.0;
    *p = pts[k - 1] + (pts[k] - pts[k - 1]) * t;
    const Vec2 e = pts[k] - pts[k - 1];
    *d = e / std::max(1e-12, e.norm());
  }
};

}  // namespace detail

/// The town and its traffic, in the frame of the ego (agent 0) at step 0.
inline scene::Scene make_town(const TownOptions& o = {}) {
  using detail::rot;
  scene::Scene s;
  s.num_steps = 50;
  s.dt_s = 0.1;
  s.provenance.scenario_id = "synthetic-town";
  const int n = o.roads;
  const double h = o.junction_half_m, half = 0.5 * (n - 1) * o.spacing_m;
  auto centre = [&](int i, int j) { return Vec2{-half + i * o.spacing_m, -half + j * o.spacing_m}; };
  int64_t next_id = 1;
  auto add = [&](std::vector<Vec2> pts, bool junction) {
    scene::Lane l;
    l.id = next_id++;
    l.type = scene::LaneType::kSurfaceStreet;
    l.speed_limit_mps = 13.9;
    l.centerline = std::move(pts);
    l.interpolating = junction;
    s.map.lanes.push_back(std::move(l));
    return static_cast<int>(s.map.lanes.size()) - 1;
  };
  auto link = [&](int from, int to) {
    s.map.lanes[static_cast<size_t>(from)].exit_lanes.push_back(s.map.lanes[static_cast<size_t>(to)].id);
    s.map.lanes[static_cast<size_t>(to)].entry_lanes.push_back(s.map.lanes[static_cast<size_t>(from)].id);
  };
  // Direction q (0 east, 1 north, 2 west, 3 south); lane k (0 inner, 1 outer) lies at
  // rot((0, -(1.75 + 3.5 k)), q) from the road's axis. in_lane[(i, j, q, k)]: the road lane
  // arriving at junction (i, j) travelling in direction q; out_lane: leaving it.
  std::map<std::tuple<int, int, int, int>, int> in_lane, out_lane;
  const int di[4] = {1, 0, -1, 0}, dj[4] = {0, 1, 0, -1};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int q = 0; q < 4; ++q) {
        // The road lanes leaving junction (i, j) in direction q, to the next junction (or 60 m
        // beyond the edge).
        const int ni = i + di[q], nj = j + dj[q];
        const bool edge = ni < 0 || nj < 0 || ni >= n || nj >= n;
        for (int k = 0; k < 2; ++k) {
          const Vec2 off = rot({0, -(1.75 + 3.5 * k)}, q), u = rot({1, 0}, q);
          const Vec2 a = centre(i, j) + u * h + off;
          const Vec2 b = edge ? centre(i, j) + u * (h + 60) + off : centre(ni, nj) - u * h + off;
          const int lane = add(detail::sample_segment(a, b), false);
          out_lane[{i, j, q, k}] = lane;
          if (!edge) in_lane[{ni, nj, q, k}] = lane;
        }
        // Lanes entering from beyond the edge (direction q arriving at (i, j) from outside).
        const int pi = i - di[q], pj = j - dj[q];
        if (pi < 0 || pj < 0 || pi >= n || pj >= n) {
          for (int k = 0; k < 2; ++k) {
            const Vec2 off = rot({0, -(1.75 + 3.5 * k)}, q), u = rot({1, 0}, q);
            in_lane[{i, j, q, k}] =
                add(detail::sample_segment(centre(i, j) - u * (h + 60) + off, centre(i, j) - u * h + off), false);
          }
        }
      }
    }
  }
  // Junction movements: straight from both lanes, left from the inner lane into the inner lane
  // of direction q + 1, right from the outer lane into the outer lane of direction q - 1.
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int q = 0; q < 4; ++q) {
        const Vec2 u = rot({1, 0}, q);
        for (int k = 0; k < 2; ++k) {
          const int from = in_lane.at({i, j, q, k});
          const Vec2 a = s.map.lanes[static_cast<size_t>(from)].centerline.back();
          const int st = add(detail::sample_segment(a, a + u * (2 * h)), true);
          link(from, st);
          link(st, out_lane.at({i, j, q, k}));
        }
        const int inner = in_lane.at({i, j, q, 0}), outer = in_lane.at({i, j, q, 1});
        const int left = add(
            detail::sample_quarter(s.map.lanes[static_cast<size_t>(inner)].centerline.back(), u, +1, h + 1.75), true);
        link(inner, left);
        link(left, out_lane.at({i, j, (q + 1) % 4, 0}));
        const int right = add(
            detail::sample_quarter(s.map.lanes[static_cast<size_t>(outer)].centerline.back(), u, -1, h - 5.25), true);
        link(outer, right);
        link(right, out_lane.at({i, j, (q + 3) % 4, 1}));
      }
    }
  }
  // Traffic: each vehicle starts on a random road lane and follows random exits at its speed;
  // every fourth changes to the other lane of its road (when it has one) between 1 s and 4 s.
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<int> roads;
  for (const auto& [key, lane] : out_lane) roads.push_back(lane);
  std::sort(roads.begin(), roads.end());
  auto index_of = [&](int64_t id) {
    for (size_t i = 0; i < s.map.lanes.size(); ++i) {
      if (s.map.lanes[i].id == id) return static_cast<int>(i);
    }
    return -1;
  };
  for (int v = 0; v < o.vehicles; ++v) {
    const int start =
        v == 0 ? out_lane.at({n / 2, n / 2, 0, 0}) : roads[static_cast<size_t>(u01(rng) * roads.size()) % roads.size()];
    detail::Chain c;
    int lane = start;
    for (int hop = 0; hop < 8 && lane >= 0; ++hop) {
      const auto& l = s.map.lanes[static_cast<size_t>(lane)];
      c.add(l.centerline);
      if (l.exit_lanes.empty()) break;
      lane = index_of(l.exit_lanes[static_cast<size_t>(u01(rng) * l.exit_lanes.size()) % l.exit_lanes.size()]);
    }
    const double speed = v == 0 ? 10.0 : 3.0 + 11.0 * u01(rng);
    const double s0 = v == 0 ? 4.0 : u01(rng) * std::max(0.0, c.arc.back() - speed * 5.0);
    const double shift = (v % 4 == 3) ? 3.5 : 0.0;  // to the left (the inner lane of the other pair)
    scene::Agent a;
    a.id = v;
    a.type = scene::AgentType::kVehicle;
    a.length_m = 4.5;
    a.width_m = 1.9;
    for (int t = 0; t < s.num_steps; ++t) {
      const double tt = t * s.dt_s;
      Vec2 p, d;
      c.at(s0 + speed * tt, &p, &d);
      const double f = std::clamp((tt - 1.0) / 3.0, 0.0, 1.0), g = f * f * (3 - 2 * f);
      p = p + Vec2{-d.y, d.x} * (shift * g);
      scene::AgentState st;
      st.x_m = p.x;
      st.y_m = p.y;
      st.heading_rad = std::atan2(d.y, d.x);
      st.vx_mps = speed * d.x;
      st.vy_mps = speed * d.y;
      st.valid = true;
      a.states.push_back(st);
    }
    s.agents.push_back(std::move(a));
  }
  s.ego_index = 0;
  const scene::AgentState& e = s.agents[0].states[0];
  scene::Scene w = scene::transform_scene(s, geometry::Transform2d::into_frame(e.position(), e.heading_rad));
  w.agents[0].states[0].x_m = w.agents[0].states[0].y_m = w.agents[0].states[0].heading_rad = 0.0;
  w.frame = scene::FrameKind::kEgoAtWindowStart;
  return w;
}

}  // namespace itraj::test::town
