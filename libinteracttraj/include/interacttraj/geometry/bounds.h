// Axis-aligned bounds of points (a lane's centreline, a trajectory), for cheap rejections before
// an exact test. Metres, any single Cartesian frame.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "interacttraj/geometry/vec2.h"

namespace itraj::geometry {

/// [x0, x1] x [y0, y1]; empty (inverted: x0 > x1) until a point is added.
struct Bounds {
  double x0 = std::numeric_limits<double>::infinity(), y0 = std::numeric_limits<double>::infinity();
  double x1 = -std::numeric_limits<double>::infinity(), y1 = -std::numeric_limits<double>::infinity();

  [[nodiscard]] bool empty() const { return !(x0 <= x1 && y0 <= y1); }
  void add(Vec2 p) {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  void add(const Bounds& b) {
    x0 = std::min(x0, b.x0);
    y0 = std::min(y0, b.y0);
    x1 = std::max(x1, b.x1);
    y1 = std::max(y1, b.y1);
  }
  /// True when b, grown by m on every side, meets these bounds (touching counts).
  [[nodiscard]] bool near(const Bounds& b, double m) const {
    return x0 - m <= b.x1 && b.x0 - m <= x1 && y0 - m <= b.y1 && b.y0 - m <= y1;
  }
  /// Distance from p to the bounds (0 inside): std::hypot of the two axis gaps. With a gap of 0
  /// (p level with the bounds on one axis, or inside) hypot is the other gap's magnitude (C
  /// Annex F: hypot(x, +-0) = |x|), given without the call.
  [[nodiscard]] double distance_to(Vec2 p) const {
    const double dx = std::max({x0 - p.x, 0.0, p.x - x1});
    const double dy = std::max({y0 - p.y, 0.0, p.y - y1});
    if (dx == 0) return std::fabs(dy);
    if (dy == 0) return std::fabs(dx);
    return std::hypot(dx, dy);
  }
  /// Squared distance from p to the bounds (dx * dx + dy * dy; its square root may differ from
  /// distance_to in the last bit).
  [[nodiscard]] double squared_distance_to(Vec2 p) const {
    const double dx = std::max({x0 - p.x, 0.0, p.x - x1});
    const double dy = std::max({y0 - p.y, 0.0, p.y - y1});
    return dx * dx + dy * dy;
  }
  /// Distance from p to the farthest corner (an upper bound of the distance to any point inside).
  [[nodiscard]] double farthest_distance_to(Vec2 p) const {
    return std::hypot(std::max(std::fabs(x0 - p.x), std::fabs(x1 - p.x)),
                      std::max(std::fabs(y0 - p.y), std::fabs(y1 - p.y)));
  }
  [[nodiscard]] Vec2 center() const { return {0.5 * (x0 + x1), 0.5 * (y0 + y1)}; }
};

}  // namespace itraj::geometry
