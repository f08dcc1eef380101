#include "interacttraj/metrics/mmd.h"

#include <cmath>

#include "interacttraj/core/error.h"
#include "interacttraj/geometry/vec2.h"

namespace itraj::metrics {

namespace {
double sq_dist(const double* a, const double* b, int dim) {
  double s = 0.0;
  for (int k = 0; k < dim; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return s;
}
}  // namespace

double mmd_squared(const double* x, int n, const double* y, int m, int dim, const MmdOptions& o) {
  const int need = o.unbiased ? 2 : 1;
  ITRAJ_CHECK(n >= need && m >= need,
              "mmd_squared: the %s estimator needs >= %d samples per side, found n = %d, m = %d",
              o.unbiased ? "unbiased" : "biased", need, n, m);
  ITRAJ_CHECK(dim >= 1, "mmd_squared: dim must be >= 1, found %d", dim);
  const size_t d = static_cast<size_t>(dim);
  // Sums of kernel values over unordered pairs i < j within X and Y, and over X x Y.
  double bw = o.bandwidth;
  if (!(bw > 0.0)) {
    // Mean squared distance over the distinct ordered pairs of the pooled sample.
    double s = 0.0;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) s += sq_dist(x + i * d, x + j * d, dim);
      for (int j = 0; j < m; ++j) s += sq_dist(x + i * d, y + j * d, dim);
    }
    for (int i = 0; i < m; ++i) {
      for (int j = i + 1; j < m; ++j) s += sq_dist(y + i * d, y + j * d, dim);
    }
    const double N = n + m;
    bw = 2.0 * s / (N * N - N);
    if (bw <= 0.0) return 0.0;  // every point coincides
  }
  const double inv_bw = 1.0 / bw;
  double kxx = 0.0, kyy = 0.0, kxy = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) kxx += std::exp(-sq_dist(x + i * d, x + j * d, dim) * inv_bw);
    for (int j = 0; j < m; ++j) kxy += std::exp(-sq_dist(x + i * d, y + j * d, dim) * inv_bw);
  }
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) kyy += std::exp(-sq_dist(y + i * d, y + j * d, dim) * inv_bw);
  }
  const double dn = n, dm = m;
  double xx, yy;
  if (o.unbiased) {
    xx = 2.0 * kxx / (dn * (dn - 1.0));
    yy = 2.0 * kyy / (dm * (dm - 1.0));
  } else {
    xx = (dn + 2.0 * kxx) / (dn * dn);  // the diagonal k(x_i, x_i) = 1 counted n times
    yy = (dm + 2.0 * kyy) / (dm * dm);
  }
  return xx + yy - 2.0 * kxy / (dn * dm);
}

const char* to_string(InitialFeature f) {
  switch (f) {
    case InitialFeature::kPosition:
      return "position";
    case InitialFeature::kVelocity:
      return "speed";
    case InitialFeature::kHeading:
      return "heading";
    case InitialFeature::kSize:
      return "size";
  }
  return "invalid";
}

int feature_dim(InitialFeature f) { return f == InitialFeature::kHeading ? 1 : 2; }

int append_initial_features(const scene::TrajectorySet& s, InitialFeature f, std::vector<double>* out) {
  ITRAJ_ASSERT(out != nullptr);
  if (s.num_steps == 0) return 0;
  int count = 0;
  for (int a = 0; a < s.num_agents; ++a) {
    const size_t k = s.at(a, 0);
    if (!s.valid[k]) continue;
    ++count;
    switch (f) {
      case InitialFeature::kPosition:
        out->push_back(s.x[k]);
        out->push_back(s.y[k]);
        break;
      case InitialFeature::kVelocity:
        out->push_back(s.vx[k]);
        out->push_back(s.vy[k]);
        break;
      case InitialFeature::kHeading: {
        double h = std::fmod(s.heading[k], 2.0 * geometry::kPi);
        if (h < 0) h += 2.0 * geometry::kPi;
        out->push_back(h);
        break;
      }
      case InitialFeature::kSize:
        out->push_back(s.length[static_cast<size_t>(a)]);
        out->push_back(s.width[static_cast<size_t>(a)]);
        break;
    }
  }
  return count;
}

std::optional<double> initial_state_mmd(const scene::TrajectorySet& real, const scene::TrajectorySet& gen,
                                        InitialFeature f, const MmdOptions& o, std::vector<double>* scratch) {
  std::vector<double> local;
  std::vector<double>& buf = scratch ? *scratch : local;
  buf.clear();
  const int n = append_initial_features(real, f, &buf);
  const int m = append_initial_features(gen, f, &buf);
  const int need = o.unbiased ? 2 : 1;
  if (n < need || m < need) return std::nullopt;
  const int dim = feature_dim(f);
  return mmd_squared(buf.data(), n, buf.data() + static_cast<size_t>(n) * dim, m, dim, o);
}

std::optional<double> initial_state_mmd(const std::vector<const scene::TrajectorySet*>& real,
                                        const std::vector<const scene::TrajectorySet*>& gen, InitialFeature f,
                                        const MmdOptions& o) {
  std::vector<double> buf;
  int n = 0, m = 0;
  for (const scene::TrajectorySet* s : real) n += append_initial_features(*s, f, &buf);
  for (const scene::TrajectorySet* s : gen) m += append_initial_features(*s, f, &buf);
  const int need = o.unbiased ? 2 : 1;
  if (n < need || m < need) return std::nullopt;
  const int dim = feature_dim(f);
  return mmd_squared(buf.data(), n, buf.data() + static_cast<size_t>(n) * dim, m, dim, o);
}

}  // namespace itraj::metrics
