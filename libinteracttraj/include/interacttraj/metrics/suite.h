// MetricSuite: accumulates every metric over (real scene, generated scene) pairs.
//
//   metrics::MetricSuite suite(metrics::metric_variant("paper"));
//   for (...) suite.add(real, generated, {/*groups=*/{"interaction:merge"}, /*agent_groups=*/{}});
//   metrics::MetricResults r = suite.results();   // r.values["mADE"], r.scene_groups["interaction:merge"]
//
// Per pair: extract both TrajectorySets (options.agents), match generated rows to real rows
// (options.matching), then per matched pair ADE, FDE, HD (displacement.h); per scene their mean and
// min over pairs (variants.h gives the reductions), SCR of the generated scene and of the real one
// ("SCR_real", the data's own rate under the same definition), and the per-scene initial-state MMD
// for each feature (mmd.h). Metric definitions: the headers named above and docs/metrics.md.
//
// Threads: a suite is not thread-safe; give each thread its own suite and merge() them. With
// Reduction::kReferenceBatches pass each scene's dataset index so batches do not depend on which
// thread saw which scene (without one, a suite numbers its scenes 0, 1, 2, ... in add() order).
// Steady state does no allocation per scene except for new group keys.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "interacttraj/metrics/accumulator.h"
#include "interacttraj/metrics/variants.h"
#include "interacttraj/scene/scene.h"

namespace itraj::metrics {

/// Result keys (MetricResults::values). Also "MMD_<feature>" for each InitialFeature.
inline constexpr const char* kMade = "mADE";
inline constexpr const char* kMinAde = "minADE";
inline constexpr const char* kMfde = "mFDE";
inline constexpr const char* kMinFde = "minFDE";
inline constexpr const char* kHd = "HD";
inline constexpr const char* kScr = "SCR";
inline constexpr const char* kScrReal = "SCR_real";
inline constexpr const char* kNumScenes = "n_scenes";
inline constexpr const char* kNumMatched = "n_matched_agents";
inline constexpr const char* kNumUnmatchedReal = "n_unmatched_real";
inline constexpr const char* kNumUnmatchedGenerated = "n_unmatched_generated";

/// Optional breakdown keys of one scene pair.
struct SceneKeys {
  /// Scene-level groups (e.g. "interaction:merge"): every scene metric is also accumulated per key
  /// (always with the per-scene reduction).
  std::vector<std::string> groups;
  /// Agent-level groups (e.g. a trajectory type "left_turn"), indexed by the REAL row's `source`
  /// (its Scene::agents index; the row index for sets not made from a scene). Empty vector or ""
  /// entries: no group. ADE, FDE and HD are pooled over the group's matched agents.
  std::vector<std::string> agent_groups;
};

/// One matched, scored pair of a scene.
struct AgentResult {
  int real_row = 0, generated_row = 0;
  int real_source = -1, generated_source = -1;  ///< Scene::agents indices (-1 if none)
  double ade = 0.0, fde = 0.0;
  std::optional<double> hd;
  int num_steps = 0;  ///< steps compared
};

/// The metrics of one scene pair (what add() accumulated).
struct SceneResult {
  int num_real = 0, num_generated = 0, num_matched = 0;
  std::vector<AgentResult> agents;  ///< scored pairs only
  std::optional<double> ade_mean, ade_min, fde_mean, fde_min, hd_mean;
  std::optional<double> scr, scr_real;
  std::array<std::optional<double>, kNumInitialFeatures> mmd;
};

/// name -> value. NaN means "no data" (JSON writers should emit null). Counts are stored as doubles.
struct MetricResults {
  std::string variant;
  std::map<std::string, double> values;
  std::map<std::string, std::map<std::string, double>> scene_groups;  ///< key -> name -> value
  std::map<std::string, std::map<std::string, double>> agent_groups;  ///< key -> {ADE, FDE, HD, n_agents}
};

class MetricSuite {
 public:
  explicit MetricSuite(MetricOptions options = {});

  /// Throws itraj::Error when the scenes do not share num_steps and dt_s, or when either set fails
  /// scene::TrajectorySet::validate (a non-finite value in a valid state, a negative box size); nothing
  /// is accumulated then. scene_index: the scene's dataset index (kReferenceBatches batching), -1 = next in add() order.
  /// The reference stays valid until the next add().
  const SceneResult& add(const scene::Scene& real, const scene::Scene& generated, const SceneKeys& keys = {},
                         int64_t scene_index = -1);
  const SceneResult& add(const scene::TrajectorySet& real, const scene::TrajectorySet& generated,
                         const SceneKeys& keys = {}, int64_t scene_index = -1);

  /// An extra per-scene metric computed elsewhere (e.g. code consistency per field): averaged over
  /// the calls, reported under `name`, and under scene_groups[g][name] for each g in `groups`.
  /// Throws itraj::Error on a non-finite value.
  void add_value(const std::string& name, double value, const std::vector<std::string>& groups = {});

  /// Throws itraj::Error when the other suite was built from a different variant name or reduction.
  void merge(const MetricSuite& other);
  [[nodiscard]] MetricResults results() const;
  [[nodiscard]] int64_t num_scenes() const { return num_scenes_; }
  [[nodiscard]] const MetricOptions& options() const { return options_; }

 private:
  // Per-scene means, one slot per scene-level metric.
  enum Slot {
    kSlotMade,
    kSlotMinAde,
    kSlotMfde,
    kSlotMinFde,
    kSlotHd,
    kSlotScr,
    kSlotScrReal,
    kSlotMmd0,
    kNumSlots = kSlotMmd0 + kNumInitialFeatures
  };
  struct SceneStats {
    std::array<MeanAccumulator, kNumSlots> slots;
    int64_t scenes = 0;
    std::map<std::string, MeanAccumulator> extra;
    void merge(const SceneStats& o);
  };
  struct AgentStats {
    MeanAccumulator ade, fde, hd;
    void merge(const AgentStats& o);
  };
  void accumulate(SceneStats* stats) const;
  static void write(const SceneStats& stats, std::map<std::string, double>* out);

  MetricOptions options_;
  SceneStats total_;
  std::map<std::string, SceneStats> scene_groups_;
  std::map<std::string, AgentStats> agent_groups_;
  BatchedAccumulator batched_ade_, batched_fde_, batched_hd_;
  int64_t num_scenes_ = 0, next_index_ = 0;
  int64_t matched_ = 0, unmatched_real_ = 0, unmatched_generated_ = 0;

  // Workspaces reused across add() calls.
  scene::TrajectorySet real_set_, generated_set_;
  MatchWorkspace match_ws_;
  std::vector<AgentMatch> matches_;
  CollisionWorkspace collision_ws_;
  std::vector<double> mmd_scratch_;
  SceneResult last_;
};

}  // namespace itraj::metrics
