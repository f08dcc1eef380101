// Polylines (lane centrelines, road lines): length, projection of a point, interpolation, offset.
// Units are metres; the polyline and the query point share one frame.
#pragma once

#include <optional>
#include <vector>

#include "interacttraj/geometry/vec2.h"

namespace itraj::geometry {

/// Total length of the polyline in metres (0 for fewer than two points): the segment lengths
/// distance(pts[i], pts[i + 1]) summed in order. Every arc length of this header and of
/// measured_polyline.h is summed this way, so they agree bit for bit.
[[nodiscard]] double polyline_length(const std::vector<Vec2>& pts);

/// [points] the arc length at each vertex (metres from the first point), summed as
/// polyline_length sums it: arc_lengths(pts).back() == polyline_length(pts) bit for bit. Empty for
/// no points. The one arc-length table of the library (MeasuredPolyline, Psi's lane index).
[[nodiscard]] std::vector<double> arc_lengths(const std::vector<Vec2>& pts);

/// Is every coordinate of every point finite? (true for no points)
[[nodiscard]] bool all_finite(const std::vector<Vec2>& pts);

/// Distance from p to the segment [a, b] (to a when a == b).
[[nodiscard]] double point_segment_distance(Vec2 p, Vec2 a, Vec2 b);

/// Do the segments [a, b] and [c, d] cross properly (each one's ends strictly on both sides of
/// the other's line; touching, collinear and shared end points do not count)?
[[nodiscard]] bool segments_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// Distance between the segments [a, b] and [c, d]: 0 when they cross properly, else the least
/// distance from an end of one to the other.
[[nodiscard]] double segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// Where a point projects onto a polyline.
struct PolylineProjection {
  double distance_m = 0.0;    ///< Euclidean distance from the point to the polyline.
  double arc_length_m = 0.0;  ///< distance along the polyline from its first point to the foot.
  double lateral_m = 0.0;     ///< signed offset: > 0 when the point is left of the polyline direction.
  double heading_rad = 0.0;   ///< direction of the segment containing the foot.
  int segment = 0;            ///< index i of the segment [i, i+1].
};

/// Closest point on the polyline to p (the first of equally near segments); nullopt for fewer
/// than two points. arc_length_m = arc_lengths(pts)[segment] + t * (segment length).
[[nodiscard]] std::optional<PolylineProjection> project_onto(const std::vector<Vec2>& pts, Vec2 p);

/// Point and heading at arc length s (clamped to [0, length]); requires >= 2 points.
struct PolylinePose {
  Vec2 point;
  double heading_rad = 0.0;
};
[[nodiscard]] PolylinePose interpolate_at(const std::vector<Vec2>& pts, double s_m);

/// The polyline shifted sideways by offset_m (> 0: to the left of its direction, i.e.
/// counter-clockwise of it): one output point per input point. An end point moves along its
/// segment's left normal; an interior point along the mitre of its two segments' normals,
/// lengthened by 1 / cos(half the turn) so that the shifted segments stay parallel to the
/// originals, at most 2x (sharp corners keep short spikes); at a reversal (the two normals cancel
/// to within 1e-9) along the next segment's normal. A zero-length segment has a zero normal.
/// Fewer than 2 points come back unchanged.
[[nodiscard]] std::vector<Vec2> offset_polyline(const std::vector<Vec2>& pts, double offset_m);

}  // namespace itraj::geometry
