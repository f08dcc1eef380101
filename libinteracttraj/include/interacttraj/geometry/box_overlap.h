// Whether two oriented boxes overlap: the separating-axis test, with a bounding-circle rejection
// first. Shared by the collision metric (as a filter before the exact IoU) and the baseline
// generator (as its overlap test). Metres, one Cartesian frame.
#pragma once

#include "interacttraj/geometry/polygon.h"
#include "interacttraj/geometry/vec2.h"

namespace itraj::geometry {

/// An oriented box prepared for repeated overlap tests: its unit axis and half extents.
struct BoxAxes {
  Vec2 center;
  Vec2 axis;                 ///< unit vector along the heading: (cos, sin)
  double half_length = 0.0;  ///< along axis
  double half_width = 0.0;   ///< across it
  double radius = 0.0;       ///< half the diagonal (the circumscribed circle)
};

/// The axes of a box of length_m x width_m at `center` heading `heading_rad`.
[[nodiscard]] BoxAxes box_axes(Vec2 center, double heading_rad, double length_m, double width_m);
[[nodiscard]] BoxAxes box_axes(const OrientedBox& box);

/// True when the interiors of a and b overlap by more than `tolerance_m`: false when the
/// circumscribed circles are apart or touch, or when the projections onto one of the four edge
/// normals are apart, touch, or overlap by no more than tolerance_m (boxes that only touch do
/// not overlap: their IoU is 0). tolerance_m >= 0.
[[nodiscard]] bool interiors_overlap(const BoxAxes& a, const BoxAxes& b, double tolerance_m = 0.0);

}  // namespace itraj::geometry
