#include "interacttraj/metrics/displacement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "interacttraj/core/error.h"

namespace itraj::metrics {

const char* to_string(Frame f) {
  switch (f) {
    case Frame::kScene:
      return "scene";
    case Frame::kAgentLocal:
      return "agent_local";
  }
  return "invalid";
}

namespace {

// p' = R(-h)(p - o): identity for the scene frame.
struct LocalFrame {
  double ox = 0.0, oy = 0.0, c = 1.0, s = 0.0;
  LocalFrame() = default;
  LocalFrame(const scene::TrajectoryView& v, int anchor) {
    ox = v.x[anchor];
    oy = v.y[anchor];
    c = std::cos(v.heading[anchor]);
    s = std::sin(v.heading[anchor]);
  }
  void apply(double x, double y, double* px, double* py) const {
    const double dx = x - ox, dy = y - oy;
    *px = c * dx + s * dy;
    *py = -s * dx + c * dy;
  }
};

int first_common_step(const scene::TrajectoryView& r, const scene::TrajectoryView& g) {
  for (int t = 0; t < r.num_steps; ++t) {
    if (r.valid[t] && g.valid[t]) return t;
  }
  return -1;
}

// The compared steps: common valid steps from `begin` on.
struct Pair {
  LocalFrame fr, fg;
  int begin = 0;  // first compared step (S after the optional skip); -1 when S is empty
};

Pair prepare(const scene::TrajectoryView& r, const scene::TrajectoryView& g, Frame frame, bool skip_first) {
  ITRAJ_ASSERT(r.num_steps == g.num_steps);
  Pair p;
  const int anchor = first_common_step(r, g);
  if (anchor < 0) {
    p.begin = -1;
    return p;
  }
  if (frame == Frame::kAgentLocal) {
    p.fr = LocalFrame(r, anchor);
    p.fg = LocalFrame(g, anchor);
  }
  p.begin = skip_first ? anchor + 1 : anchor;
  return p;
}

}  // namespace

AgentDisplacement displacement(const scene::TrajectoryView& r, const scene::TrajectoryView& g,
                               const DisplacementOptions& o) {
  AgentDisplacement out;
  const Pair p = prepare(r, g, o.frame, o.skip_first_step);
  if (p.begin < 0) return out;
  double sum = 0.0, last = 0.0;
  int n = 0;
  for (int t = p.begin; t < r.num_steps; ++t) {
    if (!r.valid[t] || !g.valid[t]) continue;
    double rx, ry, gx, gy;
    p.fr.apply(r.x[t], r.y[t], &rx, &ry);
    p.fg.apply(g.x[t], g.y[t], &gx, &gy);
    const double d2 = (rx - gx) * (rx - gx) + (ry - gy) * (ry - gy);
    last = o.squared ? d2 : std::sqrt(d2);
    sum += last;
    ++n;
  }
  if (n == 0) return out;
  out.num_steps = n;
  out.ade = o.sum_over_steps ? sum : sum / n;
  out.fde = last;
  return out;
}

namespace {

// The compared points of one trajectory, in its frame, packed: [x0, y0, x1, y1, ...].
void pack(const scene::TrajectoryView& v, const LocalFrame& f, const scene::TrajectoryView& other, int begin,
          double bound, std::vector<double>* out) {
  out->clear();
  for (int t = begin; t < v.num_steps; ++t) {
    if (!v.valid[t] || !other.valid[t]) continue;
    double px, py;
    f.apply(v.x[t], v.y[t], &px, &py);
    if (px > bound || py > bound) continue;  // the reference's signed test
    out->push_back(px);
    out->push_back(py);
  }
}

// max over a in A of (min over b in B of |a - b|^2), leaving out the a whose nearest distance
// exceeds cap_sq; `best` is the running maximum (-1: none yet). The inner scan starts at the
// time-aligned point (usually the nearest) and stops as soon as it cannot raise the maximum.
double directed_sq(const std::vector<double>& A, const std::vector<double>& B, double cap_sq, double best) {
  const size_t na = A.size() / 2, nb = B.size() / 2;
  if (nb == 0) return best;  // every nearest distance is infinite: all points dropped or HD = inf
  for (size_t i = 0; i < na; ++i) {
    const double ax = A[2 * i], ay = A[2 * i + 1];
    const size_t start = i < nb ? i : nb - 1;
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < nb; ++k) {
      size_t j = start + k;
      if (j >= nb) j -= nb;
      const double dx = ax - B[2 * j], dy = ay - B[2 * j + 1];
      nearest = std::min(nearest, dx * dx + dy * dy);
      if (nearest <= best) break;  // this point cannot raise the maximum
    }
    if (nearest > cap_sq) continue;
    best = std::max(best, nearest);
  }
  return best;
}

}  // namespace

std::optional<double> hausdorff(const scene::TrajectoryView& r, const scene::TrajectoryView& g,
                                const HausdorffOptions& o) {
  const Pair p = prepare(r, g, o.frame, o.skip_first_step);
  if (p.begin < 0) return std::nullopt;
  bool any = false;
  for (int t = p.begin; t < r.num_steps && !any; ++t) any = r.valid[t] && g.valid[t];
  if (!any) return std::nullopt;
  // Per-thread point buffers: no allocation once they have grown to the longest trajectory.
  thread_local std::vector<double> R, G;
  pack(r, p.fr, g, p.begin, o.bound_m, &R);
  pack(g, p.fg, r, p.begin, o.bound_m, &G);
  const double cap_sq =
      std::isinf(o.outlier_cap_m) ? std::numeric_limits<double>::infinity() : o.outlier_cap_m * o.outlier_cap_m;
  if (R.empty() && G.empty()) return 0.0;  // every point removed by the bound
  if (std::isinf(cap_sq) && (R.empty() || G.empty()) && (o.symmetric || !R.empty())) {
    return std::numeric_limits<double>::infinity();  // one side emptied by the bound, no cap
  }
  double d = directed_sq(R, G, cap_sq, -1.0);
  if (o.symmetric) d = directed_sq(G, R, cap_sq, d);
  if (d < 0) return 0.0;  // every point removed by the cap (the reference's running max is 0)
  return o.squared ? d : std::sqrt(d);
}

}  // namespace itraj::metrics
