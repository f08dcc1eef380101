// Maximum mean discrepancy (MMD) of initial states, computed as the reference code does
// (reference-implementation.md section 5.4; the paper does not define it).
//
// Samples X = {x_1..x_n}, Y = {y_1..y_m} in R^dim. Gaussian kernel k(a, b) = exp(-||a-b||^2 / bw).
// Bandwidth: options.bandwidth when > 0; otherwise the reference's data-driven value, the mean
// squared distance over the distinct ordered pairs of the pooled sample Z = X u Y (size n+m):
//   bw = sum_{i != j} ||z_i - z_j||^2 / ((n+m)^2 - (n+m))
// (KERNEL_MUL = 1, KERNEL_NUM = 1: one kernel). When bw == 0 every point coincides and MMD^2 = 0.
// Estimators of MMD^2 (the value returned; no square root is taken):
//   biased (default, the reference):  mean_{i,j} k(x_i,x_j) + mean_{i,j} k(y_i,y_j) - 2 mean_{i,j} k(x_i,y_j)
//   unbiased: the XX and YY means exclude i == j (needs n, m >= 2); may be slightly negative.
// The reference's mean(XX + YY - XY - YX) equals the biased form for n == m, the only case it runs.
//
// Initial-state features, per agent valid at step 0, in the set's frame (the reference's t0 agents):
//   kPosition (x, y) m;  kVelocity (vx, vy) m/s (the reference's "speed" attribute is the velocity
//   vector);  kHeading: heading wrapped to [0, 2 pi) (1-d, as the reference);  kSize (length, width) m.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "interacttraj/scene/trajectory_set.h"

namespace itraj::metrics {

struct MmdOptions {
  double bandwidth = 0.0;  ///< > 0: fixed bw (units of the feature squared); <= 0: data-driven
  bool unbiased = false;
};

/// x: [n * dim], y: [m * dim] row-major. n, m >= 1 (>= 2 for unbiased), else itraj::Error.
[[nodiscard]] double mmd_squared(const double* x, int n, const double* y, int m, int dim,
                                 const MmdOptions& options = {});

enum class InitialFeature : int8_t { kPosition = 0, kVelocity = 1, kHeading = 2, kSize = 3 };
inline constexpr int kNumInitialFeatures = 4;
inline constexpr std::array<InitialFeature, kNumInitialFeatures> kAllInitialFeatures = {
    InitialFeature::kPosition, InitialFeature::kVelocity, InitialFeature::kHeading, InitialFeature::kSize};
/// "position", "speed", "heading", "size" (the reference's attribute names).
[[nodiscard]] const char* to_string(InitialFeature f);
[[nodiscard]] int feature_dim(InitialFeature f);

/// Appends the feature rows of the agents valid at step 0 to *out; returns how many were appended.
int append_initial_features(const scene::TrajectorySet& set, InitialFeature feature, std::vector<double>* out);

/// Per-scene MMD^2 between the real and generated initial states (the reference computes this per
/// scene and averages over scenes). nullopt when either side has too few agents valid at step 0.
/// `scratch` (optional) is reused.
[[nodiscard]] std::optional<double> initial_state_mmd(const scene::TrajectorySet& real,
                                                      const scene::TrajectorySet& generated, InitialFeature feature,
                                                      const MmdOptions& options = {},
                                                      std::vector<double>* scratch = nullptr);

/// Dataset-level MMD^2: the initial states of all real sets pooled against those of all generated
/// sets (O((n+m)^2) time: meant for a few thousand agents). nullopt as above.
[[nodiscard]] std::optional<double> initial_state_mmd(const std::vector<const scene::TrajectorySet*>& real,
                                                      const std::vector<const scene::TrajectorySet*>& generated,
                                                      InitialFeature feature, const MmdOptions& options = {});

}  // namespace itraj::metrics
