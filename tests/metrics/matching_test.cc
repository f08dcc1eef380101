// Hungarian assignment on small matrices with known optima, and agent matching.
#include "interacttraj/metrics/matching.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "interacttraj/core/error.h"
#include "test_sets.h"

namespace itraj::metrics {
namespace {

using test::fill_agent;
using test::Pose;

double cost_of(const std::vector<double>& c, int cols, const std::vector<int>& a) {
  double s = 0;
  for (size_t r = 0; r < a.size(); ++r) {
    if (a[r] >= 0) s += c[r * static_cast<size_t>(cols) + static_cast<size_t>(a[r])];
  }
  return s;
}

TEST(Hungarian, SquareKnownOptimum) {
  // Rows pick columns {1, 0, 2}: 1 + 2 + 2 = 5. The other five permutations cost
  // {0,1,2}: 4+0+2 = 6, {0,2,1}: 4+5+2 = 11, {1,2,0}: 1+5+3 = 9, {2,0,1}: 3+2+2 = 7, {2,1,0}: 3+0+3 = 6.
  const std::vector<double> c = {4, 1, 3,  //
                                 2, 0, 5,  //
                                 3, 2, 2};
  const auto a = hungarian(c, 3, 3);
  EXPECT_EQ(a, (std::vector<int>{1, 0, 2}));
  EXPECT_DOUBLE_EQ(cost_of(c, 3, a), 5.0);
}

TEST(Hungarian, GreedyIsNotOptimal) {
  // Greedy takes row 0 -> col 0 (cost 1) and then row 1 must take col 1 (cost 100): 101.
  // Optimum: row 0 -> col 1 (2), row 1 -> col 0 (3): 5.
  const std::vector<double> c = {1, 2,  //
                                 3, 100};
  EXPECT_EQ(hungarian(c, 2, 2), (std::vector<int>{1, 0}));
}

TEST(Hungarian, WideMatrixAssignsEveryRow) {
  // 2 rows, 3 columns. r0->c1 (1) + r1->c2 (1) = 2 beats r0->c1 + r1->c0 = 3.
  const std::vector<double> c = {10, 1, 5,  //
                                 2,  8, 1};
  EXPECT_EQ(hungarian(c, 2, 3), (std::vector<int>{1, 2}));
}

TEST(Hungarian, TallMatrixLeavesARowUnassigned) {
  // 3 rows, 2 columns: r1->c0 (1) + r2->c1 (1) = 2; row 0 (costs 10, 2) is left out (-1).
  const std::vector<double> c = {10, 2,  //
                                 1,  8,  //
                                 5,  1};
  EXPECT_EQ(hungarian(c, 3, 2), (std::vector<int>{-1, 0, 1}));
}

TEST(Hungarian, EmptyAndNonFinite) {
  EXPECT_TRUE(hungarian(std::vector<double>{}, 0, 3).empty());
  EXPECT_EQ(hungarian(std::vector<double>{}, 2, 0), (std::vector<int>{-1, -1}));
  const std::vector<double> bad = {1, std::numeric_limits<double>::infinity(), 2, 3};
  EXPECT_THROW((void)hungarian(bad, 2, 2), itraj::Error);
}

// Exhaustive minimum over injective maps from the smaller side into the larger one.
double brute_force(const std::vector<double>& c, int rows, int cols) {
  const bool t = rows > cols;
  const int n = t ? cols : rows, m = t ? rows : cols;
  std::vector<int> perm(static_cast<size_t>(m));
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {  // every permutation; its first n entries are the assignment (repeats are harmless)
    double s = 0;
    for (int i = 0; i < n; ++i) {
      const int r = t ? perm[static_cast<size_t>(i)] : i, col = t ? i : perm[static_cast<size_t>(i)];
      s += c[static_cast<size_t>(r) * cols + col];
    }
    best = std::min(best, s);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

TEST(Hungarian, MatchesBruteForceOnRandomMatrices) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-5.0, 20.0);
  std::uniform_int_distribution<int> size(1, 6);
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = size(rng), cols = size(rng);
    std::vector<double> c(static_cast<size_t>(rows * cols));
    for (double& v : c) v = trial % 3 == 0 ? std::round(u(rng)) : u(rng);  // integers: many ties
    const auto a = hungarian(c, rows, cols);
    // Every column used at most once, exactly min(rows, cols) rows assigned.
    std::vector<int> used(static_cast<size_t>(cols), 0);
    int assigned = 0;
    for (int col : a) {
      if (col < 0) continue;
      ++assigned;
      ASSERT_EQ(used[static_cast<size_t>(col)]++, 0);
    }
    ASSERT_EQ(assigned, std::min(rows, cols));
    ASSERT_NEAR(cost_of(c, cols, a), brute_force(c, rows, cols), 1e-9)
        << "trial " << trial << " " << rows << "x" << cols;
  }
}

TEST(MatchAgents, HungarianOnInitialPositionsRecoversAPermutation) {
  // Real rows start at x = 0, 10, 20; the generated set holds the same agents in the order
  // 20, 0, 10 (plus 0.5 m of noise). Matching by initial position pairs real 0 <-> gen 1,
  // real 1 <-> gen 2, real 2 <-> gen 0.
  scene::TrajectorySet real, gen;
  real.resize(3, 5);
  gen.resize(3, 5);
  for (int i = 0; i < 3; ++i) fill_agent(&real, i, [=](int t) { return Pose{10.0 * i + t, 0, 0}; });
  const int order[3] = {2, 0, 1};
  for (int j = 0; j < 3; ++j) {
    fill_agent(&gen, j, [=](int t) { return Pose{10.0 * order[j] + t, 0.5, 0}; });
    gen.id[static_cast<size_t>(j)] = order[j];
  }
  std::vector<AgentMatch> m;
  match_agents(real, gen, {}, &m);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].generated, 1);
  EXPECT_EQ(m[1].generated, 2);
  EXPECT_EQ(m[2].generated, 0);
  // By id gives the same pairs (gen ids were set to the real row they copy); by index pairs i, i.
  MatchOptions by_id;
  by_id.mode = MatchMode::kById;
  std::vector<AgentMatch> mi;
  match_agents(real, gen, by_id, &mi);
  ASSERT_EQ(mi.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(mi[static_cast<size_t>(i)].generated, m[static_cast<size_t>(i)].generated);
  MatchOptions by_index;
  by_index.mode = MatchMode::kByIndex;
  match_agents(real, gen, by_index, &mi);
  EXPECT_EQ(mi[2].generated, 2);
}

TEST(MatchAgents, AdeCostPrefersTheWholeTrajectory) {
  // Two real agents start at the same point (0, 0); one goes +x, the other +y. The generated
  // agents (in the other order) also start there. Initial positions tie; ADE picks the right
  // pairs: real 0 (+x) <-> gen 1 (+x), real 1 (+y) <-> gen 0 (+y).
  scene::TrajectorySet real, gen;
  real.resize(2, 6);
  gen.resize(2, 6);
  fill_agent(&real, 0, [](int t) { return Pose{1.0 * t, 0, 0}; });
  fill_agent(&real, 1, [](int t) { return Pose{0, 1.0 * t, 0}; });
  fill_agent(&gen, 0, [](int t) { return Pose{0, 1.0 * t, 0}; });
  fill_agent(&gen, 1, [](int t) { return Pose{1.0 * t, 0, 0}; });
  MatchOptions o;
  o.mode = MatchMode::kHungarianAde;
  std::vector<AgentMatch> m;
  match_agents(real, gen, o, &m);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].generated, 1);
  EXPECT_EQ(m[1].generated, 0);
}

TEST(MatchAgents, UnequalCountsLeaveAgentsUnmatched) {
  scene::TrajectorySet real, gen;
  real.resize(3, 4);
  gen.resize(2, 4);
  for (int i = 0; i < 3; ++i) fill_agent(&real, i, [=](int) { return Pose{10.0 * i, 0, 0}; });
  fill_agent(&gen, 0, [](int) { return Pose{20.2, 0, 0}; });
  fill_agent(&gen, 1, [](int) { return Pose{0.3, 0, 0}; });
  std::vector<AgentMatch> m;
  match_agents(real, gen, {}, &m);
  ASSERT_EQ(m.size(), 2u);  // real 1 (x = 10) is left out
  EXPECT_EQ(m[0].real, 0);
  EXPECT_EQ(m[0].generated, 1);
  EXPECT_EQ(m[1].real, 2);
  EXPECT_EQ(m[1].generated, 0);
}

}  // namespace
}  // namespace itraj::metrics
