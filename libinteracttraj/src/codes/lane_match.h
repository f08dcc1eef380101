// Lane matching and lane-relative offsets shared by the map code and the trajectory types.
// Internal (not installed).
#pragma once

#include <unordered_map>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/scene/scene.h"

namespace itraj::codes::detail {

/// Flagged by the source as inside a junction (WOMD interpolating, SUMO/nuPlan internal).
[[nodiscard]] inline bool junction_flagged(const scene::Lane& l) {
  return l.interpolating || l.is_junction_internal;
}

/// Lane ids -> indices, lengths and bounding boxes of a map (built once per scene).
class LaneIndex {
 public:
  explicit LaneIndex(const scene::Map& map);
  [[nodiscard]] const scene::Map& map() const { return map_; }
  [[nodiscard]] const scene::Lane& lane(int i) const { return map_.lanes[static_cast<size_t>(i)]; }
  [[nodiscard]] int size() const { return static_cast<int>(map_.lanes.size()); }
  /// -1 when the id is not in the map.
  [[nodiscard]] int index_of(int64_t id) const;
  [[nodiscard]] double length(int i) const { return lengths_[static_cast<size_t>(i)]; }
  /// Distance from p to lane i's bounding box (a lower bound of the distance to the lane).
  [[nodiscard]] double box_distance(int i, geometry::Vec2 p) const;

 private:
  const scene::Map& map_;
  std::unordered_map<int64_t, int> by_id_;
  std::vector<double> lengths_;
  std::vector<double> x0_, y0_, x1_, y1_;
};

struct LaneMatch {
  int lane = -1;       ///< index into map.lanes, -1 when none fits
  double arc_m = 0.0;  ///< arc length of the foot point
};

/// The lane a vehicle at (p, heading) is on: the centreline nearest to p within
/// options.lane_match_max_distance_m whose direction there is within
/// options.lane_match_max_heading_rad of heading, p not more than 0.5 m beyond either end; score =
/// distance + 2 m/rad * heading mismatch + 0.5 m for junction lanes (`junction`, per lane;
/// nullptr: the source's flags).
[[nodiscard]] LaneMatch match_lane(const LaneIndex& index, geometry::Vec2 p, double heading_rad,
                                   const CodeOptions& options, const std::vector<bool>* junction = nullptr);

/// Signed perpendicular offset of p from lane i (> 0 to the left of its direction); beyond either
/// end, from the straight extension of the end segment.
[[nodiscard]] double lane_offset(const LaneIndex& index, int lane, geometry::Vec2 p);

/// How far the agent moved sideways relative to its lanes: the offset of its last valid position
/// from the lane it started on, followed through exit links (at a fork, the exit nearest to the
/// agent when it passes the lane's end), minus its starting offset. NaN when no lane matches
/// its first valid state.
[[nodiscard]] double route_lateral_change(const LaneIndex& index, const scene::Agent& agent,
                                          const CodeOptions& options);

/// Unit direction of the first (front) or last non-degenerate segment of a polyline; false when
/// every segment is shorter than 1e-9 m.
bool end_direction(const std::vector<geometry::Vec2>& pts, bool front, geometry::Vec2* dir);

}  // namespace itraj::codes::detail
