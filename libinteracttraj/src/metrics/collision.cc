#include "interacttraj/metrics/collision.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "interacttraj/core/error.h"
#include "interacttraj/geometry/box_overlap.h"

namespace itraj::metrics {

namespace {

// IoU(a, b) > threshold for boxes whose interiors overlap (threshold >= 0).
bool iou_above(const geometry::OrientedBox& a, const geometry::OrientedBox& b, double threshold) {
  // IoU <= min(area) / max(area) (intersection <= the smaller box, union >= the larger).
  const double area_a = a.length_m * a.width_m, area_b = b.length_m * b.width_m;
  const double hi = std::max(area_a, area_b);
  if (hi <= 0.0 || std::min(area_a, area_b) / hi <= threshold) return false;
  return geometry::box_iou(a, b) > threshold;
}

}  // namespace

bool boxes_overlap_above(const geometry::OrientedBox& a, const geometry::OrientedBox& b, double iou_threshold) {
  if (iou_threshold < 0.0) return true;  // IoU >= 0 > threshold
  if (!geometry::interiors_overlap(geometry::box_axes(a), geometry::box_axes(b))) return false;
  return iou_above(a, b, iou_threshold);
}

geometry::OrientedBox box_at(const scene::TrajectorySet& s, int agent, int step) {
  const size_t k = s.at(agent, step);
  geometry::OrientedBox b;
  b.center = {s.x[k], s.y[k]};
  b.heading_rad = s.heading[k];
  b.length_m = s.length[static_cast<size_t>(agent)];
  b.width_m = s.width[static_cast<size_t>(agent)];
  return b;
}

CollisionResult collisions(const scene::TrajectorySet& s, const CollisionOptions& o, CollisionWorkspace* workspace) {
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
  auto axes_at = [&](const geometry::OrientedBox& b, size_t k, int agent) {
    const size_t ua = static_cast<size_t>(agent);
    return geometry::BoxAxes{b.center, {ws.cos[k], ws.sin[k]}, 0.5 * s.length[ua], 0.5 * s.width[ua], ws.radius[ua]};
  };
  auto overlap = [&](int i, int j, int t) {
    const size_t ki = s.at(i, t), kj = s.at(j, t);
    if (!s.valid[ki] || !s.valid[kj]) return false;
    const geometry::OrientedBox a = box_at(s, i, t), b = box_at(s, j, t);
    return geometry::interiors_overlap(axes_at(a, ki, i), axes_at(b, kj, j)) && iou_above(a, b, o.iou_threshold);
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
