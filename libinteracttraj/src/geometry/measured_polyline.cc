#include "interacttraj/geometry/measured_polyline.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "interacttraj/core/error.h"

namespace itraj::geometry {

MeasuredPolyline measure(const std::vector<Vec2>& c) {
  MeasuredPolyline m;
  m.arc = arc_lengths(c);
  for (const Vec2& p : c) m.bounds.add(p);
  if (c.size() < 2) return m;
  m.segment_heading.resize(c.size() - 1);
  for (size_t k = 0; k + 1 < c.size(); ++k) {
    const Vec2 d = c[k + 1] - c[k];
    m.segment_heading[k] = std::atan2(d.y, d.x);
  }
  for (size_t k = c.size() - 1; k > 0; --k) {
    const Vec2 d = c[k] - c[k - 1];
    if (d.norm() > MeasuredPolyline::kMinEndSegmentM) {
      m.end_heading_rad = std::atan2(d.y, d.x);
      break;
    }
  }
  for (size_t k = 1; k < c.size(); ++k) {
    const Vec2 d = c[k] - c[k - 1];
    if (d.norm() > MeasuredPolyline::kMinEndSegmentM) {
      m.start_heading_rad = std::atan2(d.y, d.x);
      break;
    }
  }
  return m;
}

PolylineProjection MeasuredPolyline::project(const std::vector<Vec2>& c, Vec2 p) const {
  ITRAJ_ASSERT(c.size() >= 2 && arc.size() == c.size());
  double best = std::numeric_limits<double>::infinity(), best_t = 0.0;
  size_t best_k = 0;
  for (size_t k = 0; k + 1 < c.size(); ++k) {
    const Vec2 a = c[k], d = c[k + 1] - c[k];
    const double len2 = d.squared_norm();
    const double t = len2 > 0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
    const double d2 = (p - (a + d * t)).squared_norm();
    if (d2 < best) {
      best = d2;
      best_k = k;
      best_t = t;
    }
  }
  PolylineProjection out;
  out.distance_m = std::sqrt(best);
  out.arc_length_m = arc[best_k] + best_t * (arc[best_k + 1] - arc[best_k]);
  out.heading_rad = segment_heading[best_k];
  const Vec2 d = c[best_k + 1] - c[best_k];
  out.lateral_m = cross(d, p - c[best_k]) >= 0 ? out.distance_m : -out.distance_m;
  out.segment = static_cast<int>(best_k);
  return out;
}

PolylinePose MeasuredPolyline::pose_at(const std::vector<Vec2>& c, double s) const {
  ITRAJ_ASSERT(c.size() >= 2 && arc.size() == c.size());
  // The first segment k whose end arc is >= s (the last one beyond the polyline).
  size_t k = static_cast<size_t>(std::lower_bound(arc.begin() + 1, arc.end(), s) - arc.begin());
  k = std::min(k, arc.size() - 1) - 1;
  const Vec2 d = c[k + 1] - c[k];
  const double len = arc[k + 1] - arc[k];
  const double t = len > 0 ? std::clamp((s - arc[k]) / len, 0.0, 1.0) : 0.0;
  return {c[k] + d * t, segment_heading[k]};
}

}  // namespace itraj::geometry
