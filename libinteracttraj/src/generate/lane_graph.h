// The lane graph of one map as the baseline searches it (internal to generate; docs/baseline.md):
// usable lanes by id, their measured centrelines, successors and turns, and the route search.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "generate/detail_names.h"
#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"
#include "interacttraj/geometry/measured_polyline.h"
#include "interacttraj/geometry/polyline.h"
#include "interacttraj/scene/scene.h"

namespace itraj::generate::detail {

using LanePose = geometry::PolylinePose;

struct LaneGraph {
  const Map* map = nullptr;
  std::unordered_map<int64_t, size_t> by_id;      // usable lanes only (>= 2 distinct points)
  std::vector<geometry::MeasuredPolyline> lanes;  // [lanes] arc lengths, headings, bounds
  std::vector<double> length;                     // [lanes]

  explicit LaneGraph(const Map& m) : map(&m) {
    const size_t n = m.lanes.size();
    lanes.reserve(n);
    length.assign(n, 0.0);
    for (size_t i = 0; i < n; ++i) {
      const auto& c = m.lanes[i].centerline;
      lanes.push_back(geometry::measure(c));
      length[i] = lanes[i].length();
      if (c.size() < 2 || !(length[i] > 1e-6)) continue;
      bool finite = true;
      for (const Vec2& p : c) finite = finite && std::isfinite(p.x) && std::isfinite(p.y);
      if (!finite) continue;
      by_id.emplace(m.lanes[i].id, i);  // first lane wins on duplicate ids
    }
  }
  [[nodiscard]] bool usable(size_t i) const {
    const auto it = by_id.find(map->lanes[i].id);
    return it != by_id.end() && it->second == i;
  }
  [[nodiscard]] const Lane& lane(size_t i) const { return map->lanes[i]; }
  [[nodiscard]] const std::vector<double>& arc(size_t i) const { return lanes[i].arc; }
  [[nodiscard]] std::vector<size_t> successors(size_t i) const {
    std::vector<size_t> out;
    for (const int64_t id : lane(i).exit_lanes) {
      const auto it = by_id.find(id);
      if (it != by_id.end() && std::find(out.begin(), out.end(), it->second) == out.end()) {
        out.push_back(it->second);
      }
    }
    return out;
  }
  // Heading change from the end of lane a to the end of lane b (a successor of a).
  [[nodiscard]] double turn(size_t a, size_t b) const {
    return geometry::wrap_angle(lanes[b].end_heading_rad - lanes[a].end_heading_rad);
  }
  // Distance from p to lane i's bounding box (a lower bound of the distance to the lane).
  [[nodiscard]] double box_distance(size_t i, Vec2 p) const {
    return std::sqrt(lanes[i].bounds.squared_distance_to(p));
  }
  // Farthest distance from p to lane i's bounding box (an upper bound of the distance to any of
  // its points).
  [[nodiscard]] double box_far(size_t i, Vec2 p) const { return lanes[i].bounds.farthest_distance_to(p); }
  // The projection of p onto lane i when the lane may pass within `reach` of p. Usable lanes only.
  [[nodiscard]] std::optional<geometry::PolylineProjection> project(size_t i, Vec2 p, double reach) const {
    if (box_distance(i, p) > reach) return std::nullopt;
    return lanes[i].project(lane(i).centerline, p);
  }
  // The point at arc s of lane i (clamped to the lane) and the heading of its segment. Usable
  // lanes only.
  [[nodiscard]] LanePose pose_at(size_t i, double s) const { return lanes[i].pose_at(lane(i).centerline, s); }
};

// +1 left, -1 right, 0 straight (wanted or measured).
int turn_class(double dh, double threshold);

int wanted_turn(int type);

// Lane sequences from `start` that are at least `needed_m` long (or end where the graph ends),
// the preferred first: at each fork the successor whose turn class is `want` (nearest +-90 deg)
// while that turn has not been taken, else the smallest |heading change|. Depth-first, at most
// max_routes sequences, no lane twice in one sequence.
std::vector<std::vector<size_t>> enumerate_routes(const LaneGraph& g, size_t start, double first_len, double needed_m,
                                                  int want, double threshold, size_t max_routes);
}  // namespace itraj::generate::detail
