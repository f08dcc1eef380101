#include "interacttraj/geometry/polygon.h"

#include <algorithm>
#include <cmath>

namespace itraj::geometry {

std::array<Vec2, 4> OrientedBox::corners() const {
  const Vec2 f = Vec2(std::cos(heading_rad), std::sin(heading_rad)) * (0.5 * length_m);
  const Vec2 l = Vec2(-std::sin(heading_rad), std::cos(heading_rad)) * (0.5 * width_m);
  return {center + f - l, center + f + l, center - f + l, center - f - l};
}

double signed_area(const std::vector<Vec2>& polygon) {
  double a = 0.0;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) a += cross(polygon[i], polygon[(i + 1) % n]);
  return 0.5 * a;
}

std::vector<Vec2> convex_intersection(const std::vector<Vec2>& subject, const std::vector<Vec2>& clip) {
  std::vector<Vec2> out = subject;
  const size_t m = clip.size();
  for (size_t j = 0; j < m && !out.empty(); ++j) {
    const Vec2 a = clip[j], b = clip[(j + 1) % m];
    const Vec2 edge = b - a;
    std::vector<Vec2> in;
    in.swap(out);
    const size_t n = in.size();
    for (size_t i = 0; i < n; ++i) {
      const Vec2 p = in[i], q = in[(i + 1) % n];
      const double sp = cross(edge, p - a), sq = cross(edge, q - a);  // >= 0: inside (left)
      if (sp >= 0) out.push_back(p);
      if ((sp >= 0) != (sq >= 0)) {
        const double t = sp / (sp - sq);
        out.push_back(p + (q - p) * t);
      }
    }
  }
  if (out.size() < 3) out.clear();
  return out;
}

double box_iou(const OrientedBox& a, const OrientedBox& b) {
  const double area_a = a.length_m * a.width_m, area_b = b.length_m * b.width_m;
  if (area_a <= 0 || area_b <= 0) return 0.0;
  const auto ca = a.corners(), cb = b.corners();
  const std::vector<Vec2> pa(ca.begin(), ca.end()), pb(cb.begin(), cb.end());
  const double inter = std::max(0.0, signed_area(convex_intersection(pa, pb)));
  const double uni = area_a + area_b - inter;
  return uni > 0 ? std::clamp(inter / uni, 0.0, 1.0) : 0.0;
}

bool point_in_convex(const std::vector<Vec2>& polygon, Vec2 p) {
  const size_t n = polygon.size();
  if (n < 3) return false;
  for (size_t i = 0; i < n; ++i) {
    if (cross(polygon[(i + 1) % n] - polygon[i], p - polygon[i]) < 0) return false;
  }
  return true;
}

}  // namespace itraj::geometry
