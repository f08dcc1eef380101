#include "interacttraj/geometry/measured_polyline.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "interacttraj/core/error.h"

namespace itraj::geometry {

std::vector<double> segment_headings(const std::vector<Vec2>& c) {
  if (c.size() < 2) return {};
  std::vector<double> h(c.size() - 1);
  for (size_t k = 0; k + 1 < c.size(); ++k) {
    const Vec2 d = c[k + 1] - c[k];
    h[k] = std::atan2(d.y, d.x);
  }
  return h;
}

double end_heading(const std::vector<Vec2>& c, bool front) {
  const size_t n = c.size();
  for (size_t j = 1; j < n; ++j) {
    const size_t k = front ? j : n - j;  // segment [k - 1, k]
    const Vec2 d = c[k] - c[k - 1];
    if (d.norm() > kMinEndSegmentM) return std::atan2(d.y, d.x);
  }
  return 0.0;
}

MeasuredPolyline::MeasuredPolyline(const std::vector<Vec2>& points, const std::vector<double>& arc,
                                   const std::vector<double>& heading)
    : points_(&points), arc_(&arc), heading_(&heading) {
  ITRAJ_ASSERT(arc.size() == points.size() && heading.size() == (points.size() < 2 ? 0 : points.size() - 1));
}

PolylineProjection MeasuredPolyline::project(Vec2 p) const {
  const std::vector<Vec2>& c = *points_;
  const std::vector<double>& arc = *arc_;
  ITRAJ_ASSERT(c.size() >= 2);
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
  out.heading_rad = (*heading_)[best_k];
  const Vec2 d = c[best_k + 1] - c[best_k];
  out.lateral_m = cross(d, p - c[best_k]) >= 0 ? out.distance_m : -out.distance_m;
  out.segment = static_cast<int>(best_k);
  return out;
}

PolylinePose MeasuredPolyline::pose_at(double s) const {
  const std::vector<Vec2>& c = *points_;
  const std::vector<double>& arc = *arc_;
  ITRAJ_ASSERT(c.size() >= 2);
  // The first segment k whose end arc is >= s (the last one beyond the polyline).
  size_t k = static_cast<size_t>(std::lower_bound(arc.begin() + 1, arc.end(), s) - arc.begin());
  k = std::min(k, arc.size() - 1) - 1;
  const Vec2 d = c[k + 1] - c[k];
  const double len = arc[k + 1] - arc[k];
  const double t = len > 0 ? std::clamp((s - arc[k]) / len, 0.0, 1.0) : 0.0;
  return {c[k] + d * t, (*heading_)[k]};
}

}  // namespace itraj::geometry
