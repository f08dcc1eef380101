// MetricOptions: every knob of the metric suite, and the named variants (docs/metrics.md).
//
// | variant            | frame       | error          | HD                        | SCR                     | reduction         | agents            |
// |--------------------|-------------|----------------|---------------------------|-------------------------|-------------------|-------------------|
// | "paper" (default)  | scene       | ||.||, mean_t  | symmetric, Euclidean      | pairs, EXISTS t, 0.15   | per scene         | vehicles          |
// | "reference"        | agent-local | ||.||, mean_t, | directed real->gen, 10 m  | agents, EXISTS t, 0.15  | batches of 16     | all typed agents  |
// |                    |             | step 0 skipped | cap, signed 100 m bound   |                         |                   | valid at t0, <=32 |
// | "lctgen"           | as "reference" with SCR delta = 0.1 (LCTGen's threshold)                                                            |
// | "appendix_literal" | scene       | ||.||^2,sum_t  | symmetric, squared        | pairs, FOR ALL t, 0.15  | per scene         | vehicles          |
//
// Every variant matches generated to real agents by Hungarian on the initial positions (the
// reference code) and computes the MMD of initial states the reference's way.
// Reductions over scenes (g = scene, i = matched scored agent of g, N_g their number):
//   kPerScene:  mADE = mean_g (1/N_g) sum_i ADE_gi;  minADE = mean_g min_i ADE_gi;  same for FDE;
//               HD = mean_g (1/N_g) sum_i HD_gi;  SCR, MMD = mean_g over scenes where defined.
//               Scenes with no scored agent are left out of the displacement means.
//   kReferenceBatches: BatchedAccumulator (accumulator.h) over agent values for mADE/mFDE/HD
//               (mean per batch) and minADE/minFDE (min per batch); SCR and MMD per scene as above
//               (the batch weighting makes those equal to the per-scene mean).
#pragma once

#include <string>
#include <vector>

#include "interacttraj/metrics/collision.h"
#include "interacttraj/metrics/displacement.h"
#include "interacttraj/metrics/matching.h"
#include "interacttraj/metrics/mmd.h"
#include "interacttraj/scene/trajectory_set.h"

namespace itraj::metrics {

enum class Reduction : int8_t { kPerScene = 0, kReferenceBatches = 1 };

struct MetricOptions {
  std::string name = "paper";              ///< the variant these options came from (reported, checked by merge)
  scene::TrajectoryExtractOptions agents;  ///< which agents of each Scene are compared (both sides)
  MatchOptions matching;
  DisplacementOptions displacement;
  HausdorffOptions hausdorff;
  CollisionOptions collision;
  MmdOptions mmd;
  bool compute_mmd = true;
  Reduction reduction = Reduction::kPerScene;
  int reference_batch_size = 16;  ///< kReferenceBatches: the reference's inference batch size
};

/// "paper", "reference", "lctgen", "appendix_literal".
[[nodiscard]] std::vector<std::string> metric_variant_names();
/// The options of a named variant; itraj::Error listing the known names for any other name.
[[nodiscard]] MetricOptions metric_variant(const std::string& name);

}  // namespace itraj::metrics
