// Oriented boxes and convex polygons: corners, area, exact intersection and IoU.
// Units are metres; any single Cartesian frame (both operands must share it).
#pragma once

#include <array>
#include <vector>

#include "interacttraj/geometry/vec2.h"

namespace itraj::geometry {

/// A rectangle of length_m along heading_rad and width_m across it, centred at `center`.
struct OrientedBox {
  Vec2 center;
  double heading_rad = 0.0;
  double length_m = 0.0;
  double width_m = 0.0;
  /// Corners in counter-clockwise order: front-right, front-left, rear-left, rear-right.
  [[nodiscard]] std::array<Vec2, 4> corners() const;
};

/// Signed area (> 0 for counter-clockwise vertex order), shoelace formula.
[[nodiscard]] double signed_area(const std::vector<Vec2>& polygon);

/// Intersection of two convex polygons given counter-clockwise (Sutherland-Hodgman clipping,
/// exact up to floating point). Returns an empty vector when they do not overlap.
[[nodiscard]] std::vector<Vec2> convex_intersection(const std::vector<Vec2>& subject, const std::vector<Vec2>& clip);

/// Exact intersection-over-union of two oriented boxes, in [0, 1]. 0 when either has zero area.
[[nodiscard]] double box_iou(const OrientedBox& a, const OrientedBox& b);

/// True when the point lies inside or on the convex counter-clockwise polygon.
[[nodiscard]] bool point_in_convex(const std::vector<Vec2>& polygon, Vec2 p);

}  // namespace itraj::geometry
