// TrajectorySet: the array form of a scene's trajectories, what the metric kernels read (and any
// other consumer that wants plain arrays rather than Agent objects). Plain row-major arrays with a
// validity mask, so the kernels that read them are pure functions that know nothing about Scene.
//
// Shapes (A = num_agents, T = num_steps):
//   x, y, heading, vx, vy, valid : [A * T], row-major [agent][step]; element (a, t) at a * T + t
//   length, width, id, source    : [A]
// Units: metres, radians (CCW from +x), m/s. Frame: the frame of the scene the set came from
// (for windows the ego frame at step 0, scene/scene.h); real and generated sets that are compared
// must share it. When valid[a*T+t] == 0 the other fields of (a, t) are meaningless.
#pragma once

#include <cstdint>
#include <vector>

#include "interacttraj/scene/scene.h"

namespace itraj::scene {

/// One agent's rows of a TrajectorySet (pointers into the set; T = num_steps entries each).
struct TrajectoryView {
  const double* x = nullptr;
  const double* y = nullptr;
  const double* heading = nullptr;
  const uint8_t* valid = nullptr;
  int num_steps = 0;
};

struct TrajectorySet {
  int num_agents = 0;
  int num_steps = 0;
  std::vector<double> x, y, heading, vx, vy;  ///< [A * T]
  std::vector<uint8_t> valid;                 ///< [A * T], 1 = valid
  std::vector<double> length, width;          ///< [A] box size in metres
  std::vector<int64_t> id;                    ///< [A] the source agent id (Agent::id), 0 if none
  std::vector<int32_t> source;                ///< [A] index into Scene::agents, -1 if none

  /// Sets the shape and zero-fills every array (keeps the capacity: no allocation on reuse).
  void resize(int agents, int steps);
  [[nodiscard]] size_t at(int agent, int step) const {
    return static_cast<size_t>(agent) * static_cast<size_t>(num_steps) + static_cast<size_t>(step);
  }
  [[nodiscard]] TrajectoryView view(int agent) const;
  /// Throws itraj::Error naming `where`, the array and the expected/found size on a shape mismatch,
  /// or the agent/step of a non-finite value in a valid state or a negative box size.
  void validate(const char* where) const;
};

/// Which agents of a Scene become rows.
struct TrajectoryExtractOptions {
  bool vehicles_only = true;            ///< false: every agent whose type is not kUnset
  bool require_valid_at_step0 = false;  ///< true: only agents valid at step 0 (the reference's t0 agents)
  int max_agents = 0;                   ///< > 0: keep the first max_agents rows (ego first), like the
                                        ///< reference's truncation to 32 slots; 0: no limit
};

/// Rows of `scene` in this order: the ego first (when it passes the filter), then the other
/// agents in Scene::agents order. Agents with no valid step are dropped. `source` records each
/// row's index into scene.agents. Reuses out's capacity.
void extract_trajectories(const Scene& scene, const TrajectoryExtractOptions& options, TrajectorySet* out);
[[nodiscard]] TrajectorySet extract_trajectories(const Scene& scene, const TrajectoryExtractOptions& options = {});

}  // namespace itraj::scene
