// A polyline measured once for many queries (a lane centreline searched by a generator): the arc
// length at each vertex, the heading of each segment, its bounds, and projection and
// interpolation from those tables. Metres and radians, the polyline's own frame.
#pragma once

#include <vector>

#include "interacttraj/geometry/bounds.h"
#include "interacttraj/geometry/polyline.h"
#include "interacttraj/geometry/vec2.h"

namespace itraj::geometry {

/// What measure() computes of a polyline. The polyline is not copied: it must outlive this and
/// be passed again, unchanged, to project() and pose_at().
struct MeasuredPolyline {
  /// [points] distance along the polyline from its first point (summed as polyline_length sums
  /// it, so arc.back() == polyline_length(points) bit for bit).
  std::vector<double> arc;
  /// [points - 1] atan2 of each segment (empty for fewer than 2 points).
  std::vector<double> segment_heading;
  Bounds bounds;  ///< of every point
  /// Heading of the first / last segment longer than kMinEndSegmentM (0 when none is).
  double start_heading_rad = 0.0, end_heading_rad = 0.0;

  static constexpr double kMinEndSegmentM = 1e-6;

  [[nodiscard]] double length() const { return arc.empty() ? 0.0 : arc.back(); }

  /// The closest point of `points` to p (>= 2 points): the nearest segment by squared distance
  /// (the first of equals), distance_m its square root, arc_length_m and heading_rad from the
  /// tables. The same foot as project_onto; the numbers may differ from it in the last bits.
  [[nodiscard]] PolylineProjection project(const std::vector<Vec2>& points, Vec2 p) const;

  /// The point at arc s (clamped to the polyline) and the heading of its segment, as
  /// interpolate_at gives them, found by binary search on the arcs (>= 2 points).
  [[nodiscard]] PolylinePose pose_at(const std::vector<Vec2>& points, double s_m) const;
};

/// Measures `points` (any number of them; fewer than 2 give one arc entry or none and no headings).
[[nodiscard]] MeasuredPolyline measure(const std::vector<Vec2>& points);

}  // namespace itraj::geometry
