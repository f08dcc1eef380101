// Matching generated agents to real agents when their order is unknown.
//
// hungarian(): the minimum-cost assignment of a rows x cols cost matrix (row-major), rectangular
// allowed: min(rows, cols) pairs are assigned, each row and column at most once, minimising the
// sum of their costs. Shortest augmenting paths with dual potentials (Kuhn-Munkres, O(n^2 m) for
// n = min(rows, cols), m = max), own implementation.
//
// match_agents(): pairs rows of a real and a generated scene::TrajectorySet:
//   kByIndex                  real row i <-> generated row i, i < min(A_real, A_gen)
//   kById                     rows with equal scene::TrajectorySet::id (first occurrence wins)
//   kHungarianInitialPosition Hungarian on ||r_{t0} - g_{t0'}||_2, each agent's position at its
//                             own first valid step (the reference code's t0 matching)
//   kHungarianAde             Hungarian on the pair's ADE (displacement.h, with the given options);
//                             pairs with no common valid step cost kNoOverlapCost
// Unmatched rows (counts differ) are left out of the result.
#pragma once

#include <cstdint>
#include <vector>

#include "interacttraj/metrics/displacement.h"
#include "interacttraj/scene/trajectory_set.h"

namespace itraj::metrics {

/// Reusable buffers for hungarian() (no allocation once warm).
struct HungarianWorkspace {
  std::vector<double> u, v, minv, transposed;
  std::vector<int> p, way;
  std::vector<uint8_t> used;
};

/// cost: [rows * cols] row-major, finite (itraj::Error otherwise). row_to_col[r] = assigned column
/// or -1 (only when rows > cols). Returns the total cost of the assignment. rows or cols 0: no pairs.
double hungarian(const double* cost, int rows, int cols, std::vector<int>* row_to_col,
                 HungarianWorkspace* workspace = nullptr);
[[nodiscard]] std::vector<int> hungarian(const std::vector<double>& cost, int rows, int cols);

enum class MatchMode : int8_t {
  kByIndex = 0,
  kById = 1,
  kHungarianInitialPosition = 2,
  kHungarianAde = 3,
};
[[nodiscard]] const char* to_string(MatchMode m);

inline constexpr double kNoOverlapCost = 1e6;  ///< ADE cost of a pair with no common valid step

struct MatchOptions {
  MatchMode mode = MatchMode::kHungarianInitialPosition;
  DisplacementOptions ade_cost;  ///< the ADE definition used by kHungarianAde
};

struct AgentMatch {
  int real = 0;       ///< row of the real set
  int generated = 0;  ///< row of the generated set
};

struct MatchWorkspace {
  HungarianWorkspace hungarian;
  std::vector<double> cost;
  std::vector<int> assignment;
};

/// Pairs sorted by real row. Reuses out's capacity.
void match_agents(const scene::TrajectorySet& real, const scene::TrajectorySet& generated, const MatchOptions& options,
                  std::vector<AgentMatch>* out, MatchWorkspace* workspace = nullptr);

}  // namespace itraj::metrics
