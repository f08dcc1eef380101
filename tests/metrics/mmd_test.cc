// MMD of initial states; expected values derived in the comments.
#include "interacttraj/metrics/mmd.h"

#include <gtest/gtest.h>

#include <cmath>

#include "interacttraj/core/error.h"
#include "test_sets.h"

namespace itraj::metrics {
namespace {

using test::fill_agent;
using test::Pose;

TEST(Mmd, OnePointEachSideByHand) {
  // X = {0}, Y = {1} in 1-d. Data-driven bw: pooled {0, 1}, distinct ordered pairs (0,1), (1,0),
  // sum of squared distances 2, divided by 2^2 - 2 = 2: bw = 1. k(0,1) = e^-1.
  // Biased MMD^2 = k(0,0) + k(1,1) - 2 k(0,1) = 2 - 2/e.
  const double x[] = {0.0}, y[] = {1.0};
  EXPECT_NEAR(mmd_squared(x, 1, y, 1, 1), 2.0 - 2.0 * std::exp(-1.0), 1e-12);
  // Fixed bandwidth 2: 2 - 2 e^-1/2.
  MmdOptions o;
  o.bandwidth = 2.0;
  EXPECT_NEAR(mmd_squared(x, 1, y, 1, 1, o), 2.0 - 2.0 * std::exp(-0.5), 1e-12);
}

TEST(Mmd, IdenticalSetsGiveZeroBiasedAndNegativeUnbiased) {
  // X = Y = {0, 1}. Biased: mean K_XX = mean K_YY = mean K_XY, so MMD^2 = 0.
  const double x[] = {0.0, 1.0};
  EXPECT_NEAR(mmd_squared(x, 2, x, 2, 1), 0.0, 1e-15);
  // Unbiased: pooled {0,1,0,1}: of the 12 distinct ordered pairs, 8 join a 0 and a 1 (d^2 = 1):
  // bw = 8/12 = 2/3, k(0,1) = e^-1.5. XX and YY without the diagonal: e^-1.5 each.
  // XY over all 4 pairs: (1 + e^-1.5 + e^-1.5 + 1)/4. MMD^2 = 2e^-1.5 - (1 + e^-1.5) = e^-1.5 - 1.
  MmdOptions u;
  u.unbiased = true;
  EXPECT_NEAR(mmd_squared(x, 2, x, 2, 1, u), std::exp(-1.5) - 1.0, 1e-12);
  // All points at one place: bw = 0, defined as MMD^2 = 0.
  const double z[] = {3.0, 3.0};
  EXPECT_DOUBLE_EQ(mmd_squared(z, 2, z, 1, 1), 0.0);
}

TEST(Mmd, RejectsTooFewSamples) {
  const double x[] = {0.0};
  MmdOptions u;
  u.unbiased = true;
  EXPECT_THROW((void)mmd_squared(x, 1, x, 1, 1, u), itraj::Error);
  EXPECT_THROW((void)mmd_squared(x, 0, x, 1, 1), itraj::Error);
}

scene::TrajectorySet parked(const std::vector<Pose>& poses) {
  scene::TrajectorySet s;
  s.resize(static_cast<int>(poses.size()), 3);
  for (size_t i = 0; i < poses.size(); ++i) {
    fill_agent(&s, static_cast<int>(i), [&](int) { return poses[i]; });
  }
  return s;
}

TEST(InitialStateMmd, ZeroForIdenticalScenesPositiveOtherwise) {
  const scene::TrajectorySet real = parked({{0, 0, 0.1}, {10, 3, 1.0}, {-5, 7, -2.0}});
  for (InitialFeature f : kAllInitialFeatures) {
    EXPECT_NEAR(*initial_state_mmd(real, real, f), 0.0, 1e-12) << to_string(f);
  }
  const scene::TrajectorySet moved = parked({{4, 0, 0.1}, {14, 3, 1.0}, {-1, 7, -2.0}});
  EXPECT_GT(*initial_state_mmd(real, moved, InitialFeature::kPosition), 0.05);
  EXPECT_NEAR(*initial_state_mmd(real, moved, InitialFeature::kHeading), 0.0, 1e-12);
}

TEST(InitialStateMmd, HeadingIsWrappedToZeroTwoPi) {
  // -pi/2 and 3 pi/2 are the same direction: wrapped to [0, 2 pi) both read 3 pi/2, MMD^2 = 0.
  const double pi = std::acos(-1.0);
  const scene::TrajectorySet a = parked({{0, 0, -pi / 2}}), b = parked({{0, 0, 1.5 * pi}});
  EXPECT_NEAR(*initial_state_mmd(a, b, InitialFeature::kHeading), 0.0, 1e-12);
  std::vector<double> f;
  EXPECT_EQ(append_initial_features(a, InitialFeature::kHeading, &f), 1);
  EXPECT_NEAR(f[0], 1.5 * pi, 1e-12);
}

TEST(InitialStateMmd, OnlyAgentsValidAtStepZeroCountAndEmptySidesGiveNothing) {
  scene::TrajectorySet a = parked({{0, 0, 0}, {100, 0, 0}});
  a.valid[a.at(1, 0)] = 0;  // the far agent appears at step 1: not a t0 agent
  const scene::TrajectorySet b = parked({{0, 0, 0}});
  EXPECT_NEAR(*initial_state_mmd(a, b, InitialFeature::kPosition), 0.0, 1e-12);
  scene::TrajectorySet none = b;
  none.valid[none.at(0, 0)] = 0;
  EXPECT_FALSE(initial_state_mmd(a, none, InitialFeature::kPosition).has_value());
  // Pooled over scenes equals the single-scene value when there is one scene each.
  EXPECT_NEAR(*initial_state_mmd({&a}, {&b}, InitialFeature::kPosition), 0.0, 1e-12);
}

}  // namespace
}  // namespace itraj::metrics
