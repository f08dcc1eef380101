// The evaluation loop behind `evaluate` (docs/evaluation.md): for every real scene,
//   Psi(real) -> codes -> generator(codes, real map) -> generated scene,
// then the metrics of the generated scene against the real one (metrics::MetricSuite), the
// breakdowns per trajectory type and per interaction, and the code consistency
// Psi(generated) vs codes.
//
// Matching: row i of the codes IS real agent agent_indices[i] (Psi's evidence), and the generator
// contract makes generated agent i that row, so the primary figures pair exactly those
// (MatchMode::kById on relabelled ids). Optionally the same figures with Hungarian matching on the
// initial positions (the reference code's way, for generators whose order is unknown).
//
// Threads: a SceneEvaluator is not thread-safe; evaluate() gives each worker its own evaluator
// and generator and merges them. HDF5 reads are serialised under one mutex.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/eval/breakdown.h"
#include "interacttraj/generate/generator.h"
#include "interacttraj/metrics/suite.h"
#include "interacttraj/scene/scene.h"

namespace itraj::eval {

struct EvaluatorOptions {
  std::string variant = "paper";  ///< metrics::metric_variant name
  bool hungarian = false;         ///< also the figures with Hungarian matching
  codes::CodeOptions codes;       ///< Psi of real and generated scenes (and the generator's)
  InteractionOptions interactions;
};

/// ADE/FDE/HD pooled over the matched agents of one group (metres; NaN when n_agents == 0).
struct GroupSummary {
  double ade = 0.0, fde = 0.0, hd = 0.0;
  int64_t n_agents = 0;
  int64_t n_scenes = 0;                 ///< scenes with at least one agent of the group (scored or not)
  std::map<std::string, double> scene;  ///< per_interaction only: the suite's scene-level metrics
};

struct SkippedShard {
  std::string file;    ///< the shard's path
  std::string reason;  ///< why it could not be read (the reader's message)
};

struct DataInfo {
  std::string path, split;
  std::vector<std::string> shards;    ///< every shard found (the skipped ones included)
  std::vector<SkippedShard> skipped;  ///< shards (or unreadable scenes of shards) left out by on_bad_shard = "skip"
  std::vector<std::string> sources;   ///< ShardInfo::source values seen ("sumo", "womd", ...)
  std::string converter_version;      ///< of the first shard
  int64_t scenes_available = 0;
};

struct EvaluationResult {
  std::string generator, variant;
  metrics::MetricResults metrics;                       ///< matched by code row
  std::optional<metrics::MetricResults> hungarian;      ///< when EvaluatorOptions::hungarian
  std::map<std::string, GroupSummary> per_type;         ///< by Psi's type of the real vehicle
  std::map<std::string, GroupSummary> per_type_label;   ///< by label_types() (labelled scenes)
  std::map<std::string, GroupSummary> per_interaction;  ///< by InteractionType name (actors)
  Consistency consistency;
  std::map<std::string, int64_t> generator_counters;  ///< summed Generator::last_counters()
  int64_t n_scenes = 0;                               ///< scenes evaluated
  int64_t n_failed = 0;                               ///< scenes that raised an itraj::Error (left out of every figure)
  std::vector<std::string> failures;                  ///< the first messages
  DataInfo data;
  double seconds = 0.0;
};

class SceneEvaluator {
 public:
  explicit SceneEvaluator(EvaluatorOptions options = {});

  /// Evaluates one real scene (a window: the ego valid at step 0) with `generator`.
  /// scene_index: its dataset index (the reference reduction batches by it), -1 = add() order.
  /// Throws itraj::Error (nothing is accumulated then) on a scene Psi rejects, a generated scene
  /// that breaks the generator contract (agent count, time grid, a non-finite x, y, heading, vx or
  /// vy in a valid state, a box size not finite and > 0; the message names the scenario, the
  /// generator, the agent, the step and the field) or a scene pair the metric suite rejects (a
  /// non-finite value in a valid state of a real agent Psi did not read).
  void add(const scene::Scene& real, generate::Generator& generator, int64_t scene_index = -1);
  /// Records a scene that could not be evaluated (kept: the first 20 messages).
  void add_failure(const std::string& message);
  /// Throws itraj::Error when the other evaluator uses another variant.
  void merge(const SceneEvaluator& other);
  [[nodiscard]] EvaluationResult result() const;

 private:
  struct Group {
    metrics::MeanAccumulator ade, fde, hd;
    int64_t scenes = 0;
    void merge(const Group& o);
  };
  EvaluatorOptions options_;
  metrics::MetricSuite suite_;
  std::optional<metrics::MetricSuite> hungarian_;
  std::map<std::string, Group> per_type_, per_type_label_, per_interaction_;
  Consistency consistency_;
  std::map<std::string, int64_t> counters_;
  int64_t failed_ = 0;
  std::vector<std::string> failures_;
  std::string generator_name_;
};

struct EvaluateOptions {
  /// DIR with DIR/<split>/*.h5 when split is set; otherwise a directory of shards or one shard.
  std::string data;
  std::string split;
  std::string generator = "baseline";
  std::map<std::string, std::string> generator_params;
  EvaluatorOptions evaluator;
  int64_t max_scenes = 0;  ///< > 0: only the first N scenes (shard order; after `every`)
  int64_t every = 1;       ///< >= 1: only every N-th scene in shard order (the 1st, (N+1)-th, ...)
  int threads = 1;
  bool progress = true;  ///< itraj::ProgressBar on stderr (drawn only on a terminal)
  /// A shard that cannot be opened, or a scene that cannot be read from it (a checksum mismatch,
  /// a corrupt layout): "error" stops the evaluation with an itraj::Error naming the file (and
  /// the scene); "skip" leaves the shard (or its unreadable scenes) out, lists it in
  /// DataInfo::skipped and evaluates the rest.
  std::string on_bad_shard = "error";
};

/// The shard files of `data` / `split` (sorted). Throws itraj::Error naming the path when it does
/// not exist (listing the splits found in `data`) or holds no shard.
[[nodiscard]] std::vector<std::string> resolve_shards(const std::string& data, const std::string& split);

/// The whole loop. Throws itraj::Error on bad options, an unknown generator (listing the
/// registered names), an unknown variant or unreadable data; a scene that fails is counted in
/// n_failed and listed in failures.
[[nodiscard]] EvaluationResult evaluate(const EvaluateOptions& options);

/// JSON object with the keys mADE, minADE, mFDE, minFDE, SCR, SCR_real, HD, MMD, per_type,
/// per_type_label, per_interaction, consistency, consistency_counts, n_scenes, n_failed, failures,
/// generator, generator_counters, variant, matching, hungarian (when computed), data, skipped
/// ([{file, reason}], shards left out), seconds.
/// NaN ("no data") is written as null. docs/evaluation.md describes each key.
[[nodiscard]] std::string to_json(const EvaluationResult& result);
/// A readable table of the same figures.
[[nodiscard]] std::string format_table(const EvaluationResult& result);

}  // namespace itraj::eval
