// ADE / FDE / Hausdorff on hand-made trajectory pairs; every expected value is derived in the
// comment above its check.
#include "interacttraj/metrics/displacement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "test_sets.h"

namespace itraj::metrics {
namespace {

using test::one_agent;
using test::Pose;

TEST(Displacement, ConstantOffsetOfOneMetreGivesAdeAndFdeOne) {
  // Real drives along +x at 1 m/step; generated is the same shifted 1 m to the left (y + 1).
  // e_t = 1 at every step, so ADE = mean(1) = 1 and FDE = e_49 = 1.
  const auto real = one_agent(50, [](int t) { return Pose{1.0 * t, 0.0, 0.0}; });
  const auto gen = one_agent(50, [](int t) { return Pose{1.0 * t, 1.0, 0.0}; });
  const AgentDisplacement d = displacement(real.view(0), gen.view(0));
  EXPECT_EQ(d.num_steps, 50);
  EXPECT_DOUBLE_EQ(d.ade, 1.0);
  EXPECT_DOUBLE_EQ(d.fde, 1.0);
}

TEST(Displacement, LinearlyGrowingErrorGivesMeanAdeAndLastFde) {
  // Generated lags behind by 0.1 m per step: e_t = 0.1 t for t = 0..9.
  // ADE = 0.1 * (0+1+...+9) / 10 = 0.1 * 45 / 10 = 0.45; FDE = e_9 = 0.9.
  const auto real = one_agent(10, [](int t) { return Pose{1.0 * t, 0.0, 0.0}; });
  const auto gen = one_agent(10, [](int t) { return Pose{0.9 * t, 0.0, 0.0}; });
  const AgentDisplacement d = displacement(real.view(0), gen.view(0));
  EXPECT_NEAR(d.ade, 0.45, 1e-12);
  EXPECT_NEAR(d.fde, 0.9, 1e-12);
}

TEST(Displacement, StepsInvalidInEitherTrajectoryAreIgnored) {
  // Error 1 m everywhere except steps 3..5 where the generated position is 1000 m off; those steps
  // are invalid in the real trajectory, and step 9 (also off) is invalid in the generated one.
  // Compared steps S = {0,1,2,6,7,8}: ADE = 1, FDE = e_8 = 1 (not the invalid step 9).
  auto real = one_agent(10, [](int t) { return Pose{1.0 * t, 0.0, 0.0}; });
  auto gen = one_agent(10, [](int t) { return Pose{1.0 * t, (t >= 3 && t <= 5) || t == 9 ? 1000.0 : 1.0, 0.0}; });
  for (int t = 3; t <= 5; ++t) real.valid[real.at(0, t)] = 0;
  gen.valid[gen.at(0, 9)] = 0;
  const AgentDisplacement d = displacement(real.view(0), gen.view(0));
  EXPECT_EQ(d.num_steps, 6);
  EXPECT_DOUBLE_EQ(d.ade, 1.0);
  EXPECT_DOUBLE_EQ(d.fde, 1.0);
}

TEST(Displacement, NoCommonValidStepIsNotScored) {
  auto real = one_agent(4, [](int t) { return Pose{1.0 * t, 0.0, 0.0}; });
  auto gen = real;
  real.valid[0] = real.valid[1] = 0;
  gen.valid[2] = gen.valid[3] = 0;
  EXPECT_FALSE(displacement(real.view(0), gen.view(0)).scored());
  EXPECT_FALSE(hausdorff(real.view(0), gen.view(0)).has_value());
}

TEST(Displacement, AgentLocalFrameEqualsSceneFrameForTrajectoriesStartingAtOriginHeadingX) {
  // Both start at (0,0) heading +x, so R(-0)(p - 0) = p: the agent-local errors equal the
  // scene-frame errors. Real: (t, 0); generated: (t, 0.05 t^2) (curving left, heading kept 0).
  const auto real = one_agent(20, [](int t) { return Pose{1.0 * t, 0.0, 0.0}; });
  const auto gen = one_agent(20, [](int t) { return Pose{1.0 * t, 0.05 * t * t, 0.0}; });
  DisplacementOptions local;
  local.frame = Frame::kAgentLocal;
  const AgentDisplacement a = displacement(real.view(0), gen.view(0));
  const AgentDisplacement b = displacement(real.view(0), gen.view(0), local);
  EXPECT_DOUBLE_EQ(a.ade, b.ade);
  EXPECT_DOUBLE_EQ(a.fde, b.fde);
  EXPECT_NEAR(a.fde, 0.05 * 19 * 19, 1e-12);
}

TEST(Displacement, AgentLocalFrameIgnoresInitialPositionAndHeadingErrors) {
  // Generated = real moved by (5, -3) and rotated by 90 degrees about the origin: heading +y,
  // positions (5, -3 + t). In the scene frame e_t = |(t,0) - (5,-3+t)| = sqrt((t-5)^2 + (t-3)^2),
  // at t=0: sqrt(34). In each agent's own start frame both read (t, 0): ADE = FDE = 0.
  const double half_pi = std::acos(0.0);
  const auto real = one_agent(10, [](int t) { return Pose{1.0 * t, 0.0, 0.0}; });
  const auto gen = one_agent(10, [&](int t) { return Pose{5.0, -3.0 + t, half_pi}; });
  DisplacementOptions local;
  local.frame = Frame::kAgentLocal;
  const AgentDisplacement l = displacement(real.view(0), gen.view(0), local);
  EXPECT_NEAR(l.ade, 0.0, 1e-12);
  EXPECT_NEAR(l.fde, 0.0, 1e-12);
  const AgentDisplacement s = displacement(real.view(0), gen.view(0));
  EXPECT_NEAR(s.fde, std::sqrt(16.0 + 36.0), 1e-12);  // t = 9: (9-5)^2 + (9-3)^2
  // ADE = (1/10) sum_t sqrt((t-5)^2 + (t-3)^2), t = 0..9:
  //   sqrt34 + sqrt20 + sqrt10 + 2 + sqrt2 + 2 + sqrt10 + sqrt20 + sqrt34 + sqrt52 = 39.556...
  const double sum =
      2 * std::sqrt(34.0) + 2 * std::sqrt(20.0) + 2 * std::sqrt(10.0) + 4.0 + std::sqrt(2.0) + std::sqrt(52.0);
  EXPECT_NEAR(s.ade, sum / 10.0, 1e-12);
}

TEST(Displacement, SkipFirstStepDropsTheAnchor) {
  // Constant 2 m offset; with e_0 removed the mean is still 2 but over 9 steps instead of 10.
  // Agent-local + skip (the reference): the offset vanishes in local frames: ADE 0 over 9 steps.
  const auto real = one_agent(10, [](int t) { return Pose{1.0 * t, 0.0, 0.0}; });
  const auto gen = one_agent(10, [](int t) { return Pose{1.0 * t, 2.0, 0.0}; });
  DisplacementOptions o;
  o.skip_first_step = true;
  const AgentDisplacement d = displacement(real.view(0), gen.view(0), o);
  EXPECT_EQ(d.num_steps, 9);
  EXPECT_DOUBLE_EQ(d.ade, 2.0);
  // Growing error e_t = 0.1 t: with skip, ADE = 0.1 * (1+..+9)/9 = 0.5 (0.45 without).
  const auto lag = one_agent(10, [](int t) { return Pose{0.9 * t, 0.0, 0.0}; });
  EXPECT_NEAR(displacement(real.view(0), lag.view(0), o).ade, 0.5, 1e-12);
}

TEST(Displacement, AppendixLiteralSquaresAndSumsOverSteps) {
  // Constant offset 2 m over 10 steps. Paper: ADE = 2, FDE = 2.
  // Appendix as written: ADE = sum_t ||.||^2 = 10 * 4 = 40, FDE = ||.||^2 = 4.
  const auto real = one_agent(10, [](int t) { return Pose{1.0 * t, 0.0, 0.0}; });
  const auto gen = one_agent(10, [](int t) { return Pose{1.0 * t, 2.0, 0.0}; });
  DisplacementOptions lit;
  lit.squared = true;
  lit.sum_over_steps = true;
  const AgentDisplacement d = displacement(real.view(0), gen.view(0), lit);
  EXPECT_DOUBLE_EQ(d.ade, 40.0);
  EXPECT_DOUBLE_EQ(d.fde, 4.0);
  EXPECT_DOUBLE_EQ(displacement(real.view(0), gen.view(0)).ade, 2.0);
}

TEST(Hausdorff, ParallelSegmentsAtTwoMetresGiveTwo) {
  // Real (t, 0), generated (t, 2), t = 0..10: every point's nearest point on the other segment
  // is straight across, 2 m away. Symmetric and directed HD = 2; squared = 4.
  const auto real = one_agent(11, [](int t) { return Pose{1.0 * t, 0.0, 0.0}; });
  const auto gen = one_agent(11, [](int t) { return Pose{1.0 * t, 2.0, 0.0}; });
  EXPECT_DOUBLE_EQ(*hausdorff(real.view(0), gen.view(0)), 2.0);
  HausdorffOptions o;
  o.squared = true;
  EXPECT_DOUBLE_EQ(*hausdorff(real.view(0), gen.view(0), o), 4.0);
}

TEST(Hausdorff, SymmetricDiffersFromDirectedWhenOneSegmentIsShorter) {
  // Real: (t/2, 0) for t = 0..10 (x in 0..5 in 0.5 m steps); generated: (t, 2) (x in 0..10).
  // real -> gen: each real point (x, 0) has a generated point with |dx| <= 0.5:
  //   integer x: distance 2; half-integer x: sqrt(0.25 + 4). Directed = sqrt(4.25).
  // gen -> real: (10, 2) is farthest from the real segment, nearest real point (5, 0):
  //   sqrt(25 + 4) = sqrt(29). Symmetric = max = sqrt(29).
  const auto real = one_agent(11, [](int t) { return Pose{0.5 * t, 0.0, 0.0}; });
  const auto gen = one_agent(11, [](int t) { return Pose{1.0 * t, 2.0, 0.0}; });
  EXPECT_NEAR(*hausdorff(real.view(0), gen.view(0)), std::sqrt(29.0), 1e-12);
  HausdorffOptions directed;
  directed.symmetric = false;
  EXPECT_NEAR(*hausdorff(real.view(0), gen.view(0), directed), std::sqrt(4.25), 1e-12);
}

TEST(Hausdorff, ReferenceCapDropsPointsFartherThanTenMetres) {
  // Parallel segments 12 m apart: every real point is 12 m from the generated set, above the
  // 10 m cap, so all are dropped and the reference's running max stays 0. Paper HD = 12.
  const auto real = one_agent(11, [](int t) { return Pose{1.0 * t, 0.0, 0.0}; });
  const auto gen = one_agent(11, [](int t) { return Pose{1.0 * t, 12.0, 0.0}; });
  HausdorffOptions ref;
  ref.symmetric = false;
  ref.outlier_cap_m = 10.0;
  EXPECT_DOUBLE_EQ(*hausdorff(real.view(0), gen.view(0), ref), 0.0);
  EXPECT_DOUBLE_EQ(*hausdorff(real.view(0), gen.view(0)), 12.0);
  // At 3 m apart the cap keeps everything: 3.
  const auto near = one_agent(11, [](int t) { return Pose{1.0 * t, 3.0, 0.0}; });
  EXPECT_DOUBLE_EQ(*hausdorff(real.view(0), near.view(0), ref), 3.0);
}

TEST(Hausdorff, SignedBoundDropsPointsBeyondPlusHundredOnly) {
  // Real (20 t, 0), t = 0..10 (x up to 200); generated (20 t, 1) and the last generated point
  // moved to (200, 8). Without a bound (directed real -> gen): (200, 0) is nearest to (200, 8) at
  // 8 m ((180, 1) is sqrt(401) away); every other real point is 1 m from its partner: HD = 8.
  // With the signed 100 m bound, points with x > 100 leave both sets, so (200, 0) and (200, 8) are
  // gone and every remaining real point is 1 m from its partner: HD = 1.
  const auto real = one_agent(11, [](int t) { return Pose{20.0 * t, 0.0, 0.0}; });
  const auto gen = one_agent(11, [](int t) { return Pose{20.0 * t, t == 10 ? 8.0 : 1.0, 0.0}; });
  HausdorffOptions o;
  o.symmetric = false;
  EXPECT_DOUBLE_EQ(*hausdorff(real.view(0), gen.view(0), o), 8.0);
  o.bound_m = 100.0;
  EXPECT_DOUBLE_EQ(*hausdorff(real.view(0), gen.view(0), o), 1.0);
  // The test is signed: a trajectory going to x = -200 keeps every point.
  const auto real_neg = one_agent(11, [](int t) { return Pose{-20.0 * t, 0.0, 0.0}; });
  const auto gen_neg = one_agent(11, [](int t) { return Pose{-20.0 * t, t == 10 ? 8.0 : 1.0, 0.0}; });
  EXPECT_DOUBLE_EQ(*hausdorff(real_neg.view(0), gen_neg.view(0), o), 8.0);
}

// Textbook O(n^2) Hausdorff over the steps valid in both (scene frame), for checking the
// early-exit scan.
double naive_hausdorff(const scene::TrajectorySet& r, const scene::TrajectorySet& g, bool symmetric, double cap) {
  std::vector<int> S;
  for (int t = 0; t < r.num_steps; ++t) {
    if (r.valid[r.at(0, t)] && g.valid[g.at(0, t)]) S.push_back(t);
  }
  auto directed = [&](const scene::TrajectorySet& a, const scene::TrajectorySet& b) {
    double best = 0.0;
    for (int t : S) {
      double nearest = std::numeric_limits<double>::infinity();
      for (int u : S) {
        nearest = std::min(nearest, std::hypot(a.x[a.at(0, t)] - b.x[b.at(0, u)], a.y[a.at(0, t)] - b.y[b.at(0, u)]));
      }
      if (nearest <= cap) best = std::max(best, nearest);
    }
    return best;
  };
  const double d = directed(r, g);
  return symmetric ? std::max(d, directed(g, r)) : d;
}

TEST(Hausdorff, EarlyExitScanEqualsTheTextbookDefinition) {
  // Random walks with random gaps; symmetric, directed and capped variants against the naive
  // double loop.
  std::mt19937 rng(2024);
  std::normal_distribution<double> step(0.0, 1.0);
  std::bernoulli_distribution gap(0.15);
  for (int trial = 0; trial < 200; ++trial) {
    const int T = 5 + trial % 40;
    scene::TrajectorySet r, g;
    r.resize(1, T);
    g.resize(1, T);
    double rx = 0, ry = 0, gx = step(rng), gy = step(rng);
    for (int t = 0; t < T; ++t) {
      rx += step(rng) + 1.0;
      ry += step(rng);
      gx += step(rng) + 1.0;
      gy += step(rng);
      r.x[r.at(0, t)] = rx;
      r.y[r.at(0, t)] = ry;
      g.x[g.at(0, t)] = gx;
      g.y[g.at(0, t)] = gy;
      r.valid[r.at(0, t)] = gap(rng) ? 0 : 1;
      g.valid[g.at(0, t)] = gap(rng) ? 0 : 1;
    }
    const auto sym = hausdorff(r.view(0), g.view(0));
    if (!sym) continue;
    HausdorffOptions directed;
    directed.symmetric = false;
    HausdorffOptions capped = directed;
    capped.outlier_cap_m = 2.0;
    const double inf = std::numeric_limits<double>::infinity();
    ASSERT_NEAR(*sym, naive_hausdorff(r, g, true, inf), 1e-9) << trial;
    ASSERT_NEAR(*hausdorff(r.view(0), g.view(0), directed), naive_hausdorff(r, g, false, inf), 1e-9) << trial;
    ASSERT_NEAR(*hausdorff(r.view(0), g.view(0), capped), naive_hausdorff(r, g, false, 2.0), 1e-9) << trial;
  }
}

}  // namespace
}  // namespace itraj::metrics
