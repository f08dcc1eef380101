#include "interacttraj/geometry/polyline.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "interacttraj/core/error.h"

namespace itraj::geometry {

double polyline_length(const std::vector<Vec2>& pts) {
  double len = 0.0;
  for (size_t i = 1; i < pts.size(); ++i) len += distance(pts[i - 1], pts[i]);
  return len;
}

bool all_finite(const std::vector<Vec2>& pts) {
  // v - v is +0 for a finite v and NaN otherwise: the sums stay 0 exactly when every one is
  // (with SSE2, four points a pass into two sums of (x, y) pairs).
  const Vec2* p = pts.data();
  const size_t n = pts.size();
  size_t i = 0;
  double z = 0.0;
#if defined(__SSE2__)
  static_assert(sizeof(Vec2) == 2 * sizeof(double) && offsetof(Vec2, y) == sizeof(double),
                "a Vec2 is loaded as two adjacent doubles");
  __m128d za = _mm_setzero_pd(), zb = _mm_setzero_pd();
  for (; i + 4 <= n; i += 4) {
    const __m128d a = _mm_loadu_pd(&p[i].x), b = _mm_loadu_pd(&p[i + 1].x);
    const __m128d c = _mm_loadu_pd(&p[i + 2].x), d = _mm_loadu_pd(&p[i + 3].x);
    za = _mm_add_pd(za, _mm_add_pd(_mm_sub_pd(a, a), _mm_sub_pd(c, c)));
    zb = _mm_add_pd(zb, _mm_add_pd(_mm_sub_pd(b, b), _mm_sub_pd(d, d)));
  }
  double zs[2];
  _mm_storeu_pd(zs, _mm_add_pd(za, zb));
  z = zs[0] + zs[1];
#endif
  for (; i < n; ++i) z += (p[i].x - p[i].x) + (p[i].y - p[i].y);
  return z == 0.0;
}

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double l2 = ab.squared_norm();
  double t = l2 > 0 ? dot(p - a, ab) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return distance(p, a + ab * t);
}

bool segments_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

double segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (segments_cross(a, b, c, d)) return 0.0;
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d), point_segment_distance(c, a, b),
                   point_segment_distance(d, a, b)});
}

std::vector<double> arc_lengths(const std::vector<Vec2>& pts) {
  std::vector<double> arc(pts.size(), 0.0);
  for (size_t i = 1; i < pts.size(); ++i) arc[i] = arc[i - 1] + distance(pts[i - 1], pts[i]);
  return arc;
}

std::optional<PolylineProjection> project_onto(const std::vector<Vec2>& pts, Vec2 p) {
  if (pts.size() < 2) return std::nullopt;
  PolylineProjection best;
  best.distance_m = std::numeric_limits<double>::infinity();
  double s0 = 0.0;
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec2 a = pts[i], d = pts[i + 1] - pts[i];
    const double len2 = d.squared_norm();
    const double len = d.norm();  // as polyline_length sums it
    const double t = len2 > 0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
    const Vec2 foot = a + d * t;
    const double dist = distance(p, foot);
    if (dist < best.distance_m) {
      best.distance_m = dist;
      best.arc_length_m = s0 + t * len;
      best.heading_rad = std::atan2(d.y, d.x);
      const double side = len > 0 ? cross(d, p - a) / len : 0.0;
      best.lateral_m = side >= 0 ? dist : -dist;
      best.segment = static_cast<int>(i);
    }
    s0 += len;
  }
  return best;
}

PolylinePose interpolate_at(const std::vector<Vec2>& pts, double s_m) {
  ITRAJ_ASSERT(pts.size() >= 2);
  double s0 = 0.0;
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec2 d = pts[i + 1] - pts[i];
    const double len = d.norm();
    const bool last = i + 2 == pts.size();
    if (s_m <= s0 + len || last) {
      const double t = len > 0 ? std::clamp((s_m - s0) / len, 0.0, 1.0) : 0.0;
      return {pts[i] + d * t, std::atan2(d.y, d.x)};
    }
    s0 += len;
  }
  return {pts.back(), 0.0};
}

std::vector<Vec2> offset_polyline(const std::vector<Vec2>& pts, double offset_m) {
  const size_t n = pts.size();
  if (n < 2) return pts;
  auto left_normal = [&](size_t i) {  // of segment [i, i+1]
    const Vec2 t = pts[i + 1] - pts[i];
    const double len = t.norm();
    return len > 0 ? Vec2{-t.y / len, t.x / len} : Vec2{0, 0};
  };
  std::vector<Vec2> out;
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    Vec2 normal;
    if (i == 0) {
      normal = left_normal(0);
    } else if (i == n - 1) {
      normal = left_normal(n - 2);
    } else {
      const Vec2 a = left_normal(i - 1), b = left_normal(i);
      const Vec2 sum = a + b;
      const double len = sum.norm();
      if (len < 1e-9) {
        normal = b;
      } else {
        const Vec2 mitre = sum / len;
        normal = mitre / std::max(0.5, dot(mitre, b));
      }
    }
    out.push_back(pts[i] + normal * offset_m);
  }
  return out;
}

}  // namespace itraj::geometry
