// Displacement metrics of one real/generated trajectory pair: ADE, FDE and the Hausdorff distance.
// Pure functions on scene::TrajectoryView (scene/trajectory_set.h). Units: metres (m² for squared variants).
//
// Notation. r_t, g_t: real and generated positions at step t. The compared steps are
//   S = { t : real valid at t AND generated valid at t }                (steps valid in BOTH)
// minus its first element k = min S when skip_first_step is set. The frame is either
//   * Frame::kScene:      positions as stored (the scene frame; the ego frame for windows), or
//   * Frame::kAgentLocal: each trajectory in its OWN frame at the anchor step k = min S (before the
//     skip): r'_t = R(-h^r_k)(r_t - r_k), g'_t = R(-h^g_k)(g_t - g_k). Both start at the origin
//     heading +x, so errors in initial position and heading are not counted (the reference code).
// e_t = ||r_t - g_t||_2 (or e_t = ||r_t - g_t||_2^2 with `squared`).
//
//   ADE = (1/|S|) sum_{t in S} e_t         (or sum_{t in S} e_t with sum_over_steps)
//   FDE = e_{max S}                         (the last step valid in both)
//   HD  = max( max_{p in R} min_{q in G} d(p,q), max_{q in G} min_{p in R} d(p,q) )
//         with R = {r_t : t in S}, G = {g_t : t in S}, d Euclidean (or squared);
//         directed (symmetric = false): only the first term, real -> generated.
//   Reference filters (HausdorffOptions): points with x > bound_m or y > bound_m (signed test, as
//   the reference code does) leave both sets; real points whose nearest distance exceeds
//   outlier_cap_m leave the outer max (the reference's "HD <= 10 m"). When every point is
//   removed, HD = 0 (the reference's running maximum starts at 0); when the bound empties only one
//   set and there is no cap, HD = +inf.
// Cost: O(|S|^2) worst case; the nearest-point scan starts at the time-aligned point and stops
// once it cannot raise the maximum, so similar trajectories cost close to O(|S|).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>

#include "interacttraj/scene/trajectory_set.h"

namespace itraj::metrics {

enum class Frame : int8_t { kScene = 0, kAgentLocal = 1 };
[[nodiscard]] const char* to_string(Frame f);

struct DisplacementOptions {
  Frame frame = Frame::kScene;
  bool squared = false;          ///< e_t = ||.||^2 (the appendix as written)
  bool sum_over_steps = false;   ///< ADE = sum_t e_t instead of the mean (the appendix as written)
  bool skip_first_step = false;  ///< drop the anchor step min S (the reference compares traj[1:])
};

/// ADE/FDE of one pair; num_steps = |S| after the skip. num_steps == 0: not scored (ade/fde 0).
struct AgentDisplacement {
  double ade = 0.0;
  double fde = 0.0;
  int num_steps = 0;
  [[nodiscard]] bool scored() const { return num_steps > 0; }
};

/// Requires real.num_steps == generated.num_steps (ITRAJ_ASSERT: callers check shapes).
[[nodiscard]] AgentDisplacement displacement(const scene::TrajectoryView& real, const scene::TrajectoryView& generated,
                                             const DisplacementOptions& options = {});

struct HausdorffOptions {
  Frame frame = Frame::kScene;
  bool symmetric = true;         ///< false: directed real -> generated (the reference code)
  bool squared = false;          ///< d = ||.||^2 (the appendix's "MSE(x, Y)")
  bool skip_first_step = false;  ///< drop the anchor step, as DisplacementOptions
  double outlier_cap_m = std::numeric_limits<double>::infinity();  ///< reference: 10 m
  double bound_m = std::numeric_limits<double>::infinity();        ///< reference: 100 m (signed)
};

/// nullopt when the pair shares no step (S empty). No allocation once its per-thread buffers have
/// grown to the longest trajectory.
[[nodiscard]] std::optional<double> hausdorff(const scene::TrajectoryView& real, const scene::TrajectoryView& generated,
                                              const HausdorffOptions& options = {});

}  // namespace itraj::metrics
