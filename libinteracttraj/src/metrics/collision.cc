#include "interacttraj/metrics/collision.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "interacttraj/core/error.h"

namespace itraj::metrics {

namespace {

double circumradius(const geometry::OrientedBox& b) {
  return 0.5 * std::sqrt(b.length_m * b.length_m + b.width_m * b.width_m);
}

// The rejection tests shared by boxes_overlap_above and collisions(): false when the boxes are
// certainly disjoint (circumscribed circles apart, or a separating edge normal).
// (ca, sa), (cb, sb): cos and sin of the headings; ra, rb: circumradii (half diagonals).
bool may_intersect(const geometry::OrientedBox& a, double ca, double sa, double ra,
                   const geometry::OrientedBox& b, double cb, double sb, double rb) {
  const double dx = a.center.x - b.center.x, dy = a.center.y - b.center.y;
  if (dx * dx + dy * dy > (ra + rb) * (ra + rb)) return false;
  // Separating axes: two rectangles are disjoint iff their projections onto one of the four
  // edge normals do not overlap. Adjacent-lane neighbours stop here.
  const double axes[4][2] = {{ca, sa}, {-sa, ca}, {cb, sb}, {-sb, cb}};
  for (const auto& u : axes) {
    const double pa = 0.5 * a.length_m * std::abs(ca * u[0] + sa * u[1]) +
                      0.5 * a.width_m * std::abs(-sa * u[0] + ca * u[1]);
    const double pb = 0.5 * b.length_m * std::abs(cb * u[0] + sb * u[1]) +
                      0.5 * b.width_m * std::abs(-sb * u[0] + cb * u[1]);
    if (std::abs(dx * u[0] + dy * u[1]) > pa + pb) return false;
  }
  return true;
}

// IoU(a, b) > threshold for boxes that passed may_intersect (threshold >= 0).
bool iou_above(const geometry::OrientedBox& a, const geometry::OrientedBox& b, double threshold) {
  // IoU <= min(area) / max(area) (intersection <= the smaller box, union >= the larger).
  const double area_a = a.length_m * a.width_m, area_b = b.length_m * b.width_m;
  const double hi = std::max(area_a, area_b);
  if (hi <= 0.0 || std::min(area_a, area_b) / hi <= threshold) return false;
  return geometry::box_iou(a, b) > threshold;
}

}  // namespace

bool boxes_overlap_above(const geometry::OrientedBox& a, const geometry::OrientedBox& b,
                         double iou_threshold) {
  if (iou_threshold < 0.0) return true;  // IoU >= 0 > threshold
  if (!may_intersect(a, std::cos(a.heading_rad), std::sin(a.heading_rad), circumradius(a), b,
                     std::cos(b.heading_rad), std::sin(b.heading_rad), circumradius(b))) {
    return false;
  }
  return iou_above(a, b, iou_threshold);
}

geometry::OrientedBox box_at(const TrajectorySet& s, int agent, int step) {
  const size_t k = s.at(agent, step);
  geometry::OrientedBox b;
  b.center = {s.x[k], s.y[k]};
  b.heading_rad = s.heading[k];
  b.length_m = s.length[static_cast<size_t>(agent)];
  b.width_m = s.width[static_cast<size_t>(agent)];
  return b;
}

CollisionResult collisions(const TrajectorySet& s, const CollisionOptions& o,
                           CollisionWorkspace* workspace) {
  ITRAJ_CHECK(o.iou_threshold >= 0.0, "collisions: iou_threshold must be >= 0, found %g", o.iou_threshold);
  CollisionWorkspace local;
  CollisionWorkspace& ws = workspace ? *workspace : local;
  const int N = s.num_agents, T = s.num_steps;
  ws.colliding.assign(static_cast<size_t>(N), 0);
  ws.cos.resize(s.heading.size());
  ws.sin.resize(s.heading.size());
  ws.radius.resize(static_cast<size_t>(N));
  // Per agent: circumradius and the axis-aligned bounds of its whole trajectory grown by it, so
  // pairs that never come near each other are skipped without a per-step test.
  ws.bounds.resize(4 * static_cast<size_t>(N));
  for (int a = 0; a < N; ++a) {
    const size_t ua = static_cast<size_t>(a);
    const double rad = 0.5 * std::sqrt(s.length[ua] * s.length[ua] + s.width[ua] * s.width[ua]);
    ws.radius[ua] = rad;
    double* bb = &ws.bounds[4 * ua];
    bb[0] = bb[1] = std::numeric_limits<double>::infinity();
    bb[2] = bb[3] = -std::numeric_limits<double>::infinity();
    for (int t = 0; t < T; ++t) {
      const size_t k = s.at(a, t);
      if (!s.valid[k]) continue;
      bb[0] = std::min(bb[0], s.x[k] - rad);
      bb[1] = std::min(bb[1], s.y[k] - rad);
      bb[2] = std::max(bb[2], s.x[k] + rad);
      bb[3] = std::max(bb[3], s.y[k] + rad);
    }
  }
  for (size_t k = 0; k < s.heading.size(); ++k) {
    if (!s.valid[k]) continue;
    ws.cos[k] = std::cos(s.heading[k]);
    ws.sin[k] = std::sin(s.heading[k]);
  }
  auto overlap = [&](int i, int j, int t) {
    const size_t ki = s.at(i, t), kj = s.at(j, t);
    if (!s.valid[ki] || !s.valid[kj]) return false;
    const geometry::OrientedBox a = box_at(s, i, t), b = box_at(s, j, t);
    return may_intersect(a, ws.cos[ki], ws.sin[ki], ws.radius[static_cast<size_t>(i)], b, ws.cos[kj],
                         ws.sin[kj], ws.radius[static_cast<size_t>(j)]) &&
           iou_above(a, b, o.iou_threshold);
  };
  CollisionResult r;
  r.num_agents = N;
  r.num_pairs = static_cast<int64_t>(N) * (N - 1) / 2;
  for (int i = 0; i < N; ++i) {
    const double* bi = &ws.bounds[4 * static_cast<size_t>(i)];
    for (int j = i + 1; j < N; ++j) {
      const double* bj = &ws.bounds[4 * static_cast<size_t>(j)];
      // Never near each other (also true when either is never valid: its bounds are empty).
      if (bi[0] > bj[2] || bj[0] > bi[2] || bi[1] > bj[3] || bj[1] > bi[3]) continue;
      bool hit;
      if (o.quantifier == CollisionQuantifier::kAnyStep) {
        hit = false;
        for (int t = 0; t < T && !hit; ++t) hit = overlap(i, j, t);
      } else {
        hit = T > 0;
        for (int t = 0; t < T && hit; ++t) hit = overlap(i, j, t);
      }
      if (hit) {
        ++r.colliding_pairs;
        ws.colliding[static_cast<size_t>(i)] = ws.colliding[static_cast<size_t>(j)] = 1;
      }
    }
  }
  for (uint8_t f : ws.colliding) r.colliding_agents += f;
  if (o.count == CollisionCount::kPairs) {
    if (r.num_pairs > 0) r.rate = static_cast<double>(r.colliding_pairs) / static_cast<double>(r.num_pairs);
  } else if (N > 0) {
    r.rate = static_cast<double>(r.colliding_agents) / N;
  }
  return r;
}

}  // namespace itraj::metrics
