#include "interacttraj/geometry/box_overlap.h"

#include <cmath>

namespace itraj::geometry {

BoxAxes box_axes(Vec2 center, double heading_rad, double length_m, double width_m) {
  return {center,
          {std::cos(heading_rad), std::sin(heading_rad)},
          0.5 * length_m,
          0.5 * width_m,
          0.5 * std::hypot(length_m, width_m)};
}

BoxAxes box_axes(const OrientedBox& box) { return box_axes(box.center, box.heading_rad, box.length_m, box.width_m); }

bool interiors_overlap(const BoxAxes& a, const BoxAxes& b, double tolerance_m) {
  const Vec2 d = b.center - a.center;
  if (d.squared_norm() >= (a.radius + b.radius) * (a.radius + b.radius)) return false;
  // Two rectangles are disjoint iff their projections onto one of the four edge normals are.
  const Vec2 across_a{-a.axis.y, a.axis.x}, across_b{-b.axis.y, b.axis.x};
  for (const Vec2& u : {a.axis, across_a, b.axis, across_b}) {
    const double pa = a.half_length * std::fabs(dot(a.axis, u)) + a.half_width * std::fabs(dot(across_a, u));
    const double pb = b.half_length * std::fabs(dot(b.axis, u)) + b.half_width * std::fabs(dot(across_b, u));
    if (std::fabs(dot(d, u)) >= pa + pb - tolerance_m) return false;
  }
  return true;
}

}  // namespace itraj::geometry
