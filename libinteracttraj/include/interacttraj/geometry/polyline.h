// Polylines (lane centrelines, road lines): length, projection of a point, interpolation.
// Units are metres; the polyline and the query point share one frame.
#pragma once

#include <optional>
#include <vector>

#include "interacttraj/geometry/vec2.h"

namespace itraj::geometry {

/// Total length of the polyline in metres (0 for fewer than two points).
[[nodiscard]] double polyline_length(const std::vector<Vec2>& pts);

/// Where a point projects onto a polyline.
struct PolylineProjection {
  double distance_m = 0.0;   ///< Euclidean distance from the point to the polyline.
  double arc_length_m = 0.0; ///< distance along the polyline from its first point to the foot.
  double lateral_m = 0.0;    ///< signed offset: > 0 when the point is left of the polyline direction.
  double heading_rad = 0.0;  ///< direction of the segment containing the foot.
  int segment = 0;           ///< index i of the segment [i, i+1].
};

/// Closest point on the polyline to p; nullopt for fewer than two points.
[[nodiscard]] std::optional<PolylineProjection> project_onto(const std::vector<Vec2>& pts, Vec2 p);

/// Point and heading at arc length s (clamped to [0, length]); requires >= 2 points.
struct PolylinePose {
  Vec2 point;
  double heading_rad = 0.0;
};
[[nodiscard]] PolylinePose interpolate_at(const std::vector<Vec2>& pts, double s_m);

}  // namespace itraj::geometry
