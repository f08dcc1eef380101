// Scenario collision rate (SCR) of one scene's trajectories (normally the generated scene).
//
// box_i^t: the oriented box of agent i at step t (centre (x, y), heading, length, width).
// IoU: exact polygon intersection over union (geometry::box_iou, convex clipping).
// Pair (i, j), i < j, collides when
//   kAnyStep:  EXISTS t with both valid and IoU(box_i^t, box_j^t) > delta      (default)
//   kAllSteps: FOR ALL t of the grid, both valid and IoU(box_i^t, box_j^t) > delta
//              (the appendix's formula as literally written; almost surely a typo for EXISTS)
// Scene rate:
//   kPairs:  SCR = (#colliding pairs) / (N(N-1)/2)        (the appendix; nullopt when N < 2)
//   kAgents: SCR = (#agents in >= 1 colliding pair) / N   (the reference code; nullopt when N = 0)
// delta is iou_threshold (strict >). Default 0.15, the value of the reference code that produced
// the paper's tables (the paper gives none); LCTGen uses 0.1.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "interacttraj/geometry/polygon.h"
#include "interacttraj/scene/trajectory_set.h"

namespace itraj::metrics {

enum class CollisionCount : int8_t { kPairs = 0, kAgents = 1 };
enum class CollisionQuantifier : int8_t { kAnyStep = 0, kAllSteps = 1 };

inline constexpr double kDefaultIouThreshold = 0.15;
inline constexpr double kLctgenIouThreshold = 0.1;

struct CollisionOptions {
  double iou_threshold = kDefaultIouThreshold;
  CollisionCount count = CollisionCount::kPairs;
  CollisionQuantifier quantifier = CollisionQuantifier::kAnyStep;
};

struct CollisionResult {
  int num_agents = 0;
  int64_t num_pairs = 0;  ///< N(N-1)/2
  int64_t colliding_pairs = 0;
  int colliding_agents = 0;
  std::optional<double> rate;  ///< by options.count, see above
};

/// IoU(a, b) > threshold, with a bounding-circle rejection first (exact: boxes whose circumscribed
/// circles are disjoint have IoU 0, and only overlapping candidates reach geometry::box_iou).
[[nodiscard]] bool boxes_overlap_above(const geometry::OrientedBox& a, const geometry::OrientedBox& b,
                                       double iou_threshold);

/// The box of row `agent` at `step` (the caller checks validity).
[[nodiscard]] geometry::OrientedBox box_at(const scene::TrajectorySet& set, int agent, int step);

/// Buffers reused across calls; after a call `colliding[a]` is 1 when row a is in a colliding pair.
struct CollisionWorkspace {
  std::vector<uint8_t> colliding;  ///< [A]
  std::vector<double> cos, sin;    ///< [A * T] of each state's heading
  std::vector<double> radius;      ///< [A] half box diagonals
  std::vector<double> bounds;      ///< [A * 4] trajectory bounds (min x, min y, max x, max y)
};

/// Pairs whose whole-trajectory bounds never meet are skipped; the others get O(T) bounding-circle
/// and separating-axis tests (precomputed headings); only boxes that truly intersect reach the
/// exact clipper. No allocation once the workspace is warm.
[[nodiscard]] CollisionResult collisions(const scene::TrajectorySet& set, const CollisionOptions& options = {},
                                         CollisionWorkspace* workspace = nullptr);

}  // namespace itraj::metrics
