// The trained decoder behind the generator interface (generate/generator.h): codes + a map in,
// a window Scene out, registered as "decoder" so that `evaluate --generator decoder`, the
// pipeline and `generate` can use it like the baseline.
//
// Output: a window in the frame of `map` (FrameKind::kEgoAtWindowStart), one agent per code row
// in row order (agent 0 = the ego), T = the model's window length, dt = 0.1 s; each vehicle on
// its predicted start segment at its predicted in-segment position, heading, speed and box, its
// trajectory from the head of its trajectory type (model/generate.h). Mixtures are decoded by
// their mode (deterministic) unless `sample` is set; sampling is seeded. The start segment is
// chosen among the segments that agree with the row's region, distance bin and direction unless
// constrain_start is off.
//
// Generator parameters (GeneratorConfig::params): checkpoint=DIR (a checkpoint, a run directory
// or a model directory; default: default_model_dir()), sample=0|1, seed=N, threads=N,
// constrain=0|1 (code-consistent start segments, default 1).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "interacttraj/codes/codes.h"
#include "interacttraj/generate/generator.h"
#include "interacttraj/scene/scene.h"

namespace itraj::inference {

/// The shipped default model: $ITRAJ_MODEL_DIR when set, else <source tree>/data/models/default.
[[nodiscard]] std::string default_model_dir();

struct DecoderGeneratorOptions {
  std::string checkpoint;  ///< "" = default_model_dir()
  bool sample = false;     ///< draw from the mixtures instead of taking their modes
  uint64_t seed = 0;       ///< for sample = true
  int threads = 1;         ///< intra-op threads
  /// Code-consistent start segments (model::DecodeOptions::constrain_start; docs/model.md,
  /// "Generation"): on by default; off gives the paper's plain decoding over all segments.
  bool constrain_start = true;
};

class DecoderGenerator : public generate::Generator {
 public:
  /// Loads the checkpoint; throws itraj::Error naming it when it is missing, unreadable, or was
  /// trained with a code book other than `codes`.
  DecoderGenerator(const DecoderGeneratorOptions& options, const codes::CodeOptions& codes);
  ~DecoderGenerator() override;
  [[nodiscard]] std::string name() const override { return "decoder"; }
  [[nodiscard]] scene::Scene generate(const codes::SceneCodes& codes, const scene::Map& map,
                                      const scene::Scene* real_for_context) override;
  /// Several scenes in one forward pass (maps[i] with codes[i]).
  [[nodiscard]] std::vector<scene::Scene> generate_batch(const std::vector<codes::SceneCodes>& codes,
                                                         const std::vector<const scene::Map*>& maps);
  [[nodiscard]] std::map<std::string, int64_t> last_counters() const override;
  /// The checkpoint directory actually loaded.
  [[nodiscard]] const std::string& checkpoint_dir() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Registers "decoder" in the generator registry (idempotent). Apps call it once at start.
void register_decoder_generator();

}  // namespace itraj::inference
