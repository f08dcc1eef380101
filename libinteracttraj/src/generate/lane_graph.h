// The lane graph of one map as the baseline searches it (internal to generate; docs/baseline.md):
// usable lanes by id, their measured centrelines (scene::LaneTable), successors and turns, and the
// route search.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "generate/detail_names.h"
#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"
#include "interacttraj/geometry/measured_polyline.h"
#include "interacttraj/geometry/polyline.h"
#include "interacttraj/scene/lane_table.h"
#include "interacttraj/scene/scene.h"

namespace itraj::generate::detail {

using LanePose = geometry::PolylinePose;

// The lanes as the baseline reads them: their tables (scene::LaneTable, the ones Psi's lane index
// reads too) and the baseline's own view of them, the usable lanes (>= 2 points, longer than
// 1e-6 m, every point finite; of lanes sharing an id, the first usable one) and their end
// headings.
struct LaneGraph {
  const Map* map = nullptr;
  scene::LaneTable table;

  explicit LaneGraph(const Map& m);
  [[nodiscard]] bool usable(size_t i) const { return usable_[i] != 0; }
  // The usable lane with the id; -1 when none has it.
  [[nodiscard]] int find(int64_t id) const {
    for (int j = table.index_of(id); j >= 0; j = table.next_with_same_id(j)) {
      if (usable_[static_cast<size_t>(j)]) return j;
    }
    return -1;
  }
  [[nodiscard]] const Lane& lane(size_t i) const { return map->lanes[i]; }
  [[nodiscard]] double length(size_t i) const { return table.length(static_cast<int>(i)); }
  [[nodiscard]] const std::vector<double>& arc(size_t i) const { return table.arc(static_cast<int>(i)); }
  [[nodiscard]] std::vector<size_t> successors(size_t i) const {
    std::vector<size_t> out;
    for (const int64_t id : lane(i).exit_lanes) {
      const int j = find(id);
      if (j >= 0 && std::find(out.begin(), out.end(), static_cast<size_t>(j)) == out.end()) {
        out.push_back(static_cast<size_t>(j));
      }
    }
    return out;
  }
  // Heading change from the end of lane a to the end of lane b (a successor of a).
  [[nodiscard]] double turn(size_t a, size_t b) const {
    return geometry::wrap_angle(end_heading_[b] - end_heading_[a]);
  }
  // Distance from p to lane i's bounding box (a lower bound of the distance to the lane).
  [[nodiscard]] double box_distance(size_t i, Vec2 p) const {
    return std::sqrt(table.box(static_cast<int>(i)).squared_distance_to(p));
  }
  // Farthest distance from p to lane i's bounding box (an upper bound of the distance to any of
  // its points).
  [[nodiscard]] double box_far(size_t i, Vec2 p) const {
    return table.box(static_cast<int>(i)).farthest_distance_to(p);
  }
  // The projection of p onto lane i when the lane may pass within `reach` of p. Usable lanes only.
  [[nodiscard]] std::optional<geometry::PolylineProjection> project(size_t i, Vec2 p, double reach) const {
    if (box_distance(i, p) > reach) return std::nullopt;
    return table.measured(static_cast<int>(i)).project(p);
  }
  // The point at arc s of lane i (clamped to the lane) and the heading of its segment. Usable
  // lanes only.
  [[nodiscard]] LanePose pose_at(size_t i, double s) const { return table.measured(static_cast<int>(i)).pose_at(s); }

 private:
  std::vector<int8_t> usable_;       // [lanes]
  std::vector<double> end_heading_;  // [lanes] geometry::end_heading(centreline, back)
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
