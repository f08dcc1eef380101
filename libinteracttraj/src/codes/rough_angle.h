// A cheap bearing for decisions that an exact atan2 would only confirm (Psi's regions, the lane
// match's heading test, the map code's perpendicular arms). Internal.
#pragma once

#include <cmath>

#include "interacttraj/geometry/vec2.h"

namespace itraj::codes::detail {

/// atan2(y, x) in radians within kRoughAtan2ErrorRad, for x != 0 and y != 0: the polynomial of
/// Abramowitz & Stegun 4.4.49 for arctan z on [0, 1] (its error is at most 1.15e-5 there, on a
/// grid of 2e6 points) on the octant's ratio, then placed by the signs.
inline constexpr double kRoughAtan2ErrorRad = 1.2e-5;
/// A rough angle this far (radians) from a decision's edge decides it as the exact one would.
inline constexpr double kRoughMarginRad = 1e-4;
[[nodiscard]] inline double rough_atan2(double y, double x) {
  const double ax = std::fabs(x), ay = std::fabs(y);
  const bool steep = ay > ax;
  const double z = steep ? ax / ay : ay / ax, z2 = z * z;
  double r = z * (0.9998660 + z2 * (-0.3302995 + z2 * (0.1801410 + z2 * (-0.0851330 + z2 * 0.0208351))));
  if (steep) r = 0.5 * geometry::kPi - r;
  if (x < 0) r = geometry::kPi - r;
  return y < 0 ? -r : r;
}

}  // namespace itraj::codes::detail
