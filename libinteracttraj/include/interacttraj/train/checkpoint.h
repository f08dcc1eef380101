// Checkpoints of a training run (docs/model.md, "Checkpoints"). One directory per checkpoint,
// RUN/ckpt-<step, 8 digits>/, holding
//   model.pt     the decoder's parameters and buffers (torch::save)
//   optim.pt     the AdamW state (absent in a shipped model)
//   rng.pt       the default CPU generator's state (dropout)
//   config.yaml  the resolved training config (config::to_yaml)
//   state.json   step, loader position, best-so-far, validation figures, the decoder's options,
//                the window length, the interacttraj version and a format tag
// written into RUN/.ckpt-<step>.tmp and renamed into place, so a kill at any moment leaves
// either the whole checkpoint or none. RUN/best names the best checkpoint (lowest validation mADE).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "interacttraj/config/train_config.h"
#include "interacttraj/model/decoder.h"
#include "interacttraj/tensor/loader.h"

namespace itraj::train {

inline constexpr const char* kCheckpointFormat = "interacttraj-checkpoint-1";

struct CheckpointMeta {
  int64_t step = 0;
  tensor::LoaderPosition loader;
  double best_made_m = std::numeric_limits<double>::infinity();
  int64_t best_step = -1;
  std::map<std::string, double> metrics;  ///< the latest validation figures
  model::DecoderOptions model;
  int num_steps = 50;             ///< T of the windows the model was trained on
  std::string version;            ///< interacttraj version that wrote it
  std::string extra_json = "{}";  ///< free metadata (corpus, wall time, commit), a JSON object
};

/// Writes RUN/ckpt-<step> atomically and returns its path. optimizer may be null.
/// other_rank_rng: data-parallel runs (train/distributed.h) also store the default CPU generator
/// state of ranks 1..W-1 (element r-1 is rank r's), as rng.pt's "cpu_generator_state_rank<r>",
/// so that --resume restores every rank's dropout draws.
std::string write_checkpoint(const std::string& run_dir, torch::nn::Module& decoder, torch::optim::Optimizer* optimizer,
                             const config::TrainConfig& config, const CheckpointMeta& meta,
                             const std::vector<torch::Tensor>& other_rank_rng = {});

/// The newest complete checkpoint in a run directory ("" when none). Leftover .tmp directories
/// of an interrupted write are ignored.
[[nodiscard]] std::string latest_checkpoint(const std::string& run_dir);

/// Every complete checkpoint in a run directory, oldest first.
[[nodiscard]] std::vector<std::string> list_checkpoints(const std::string& run_dir);

/// Reads state.json and config.yaml of a checkpoint directory. Throws itraj::Error naming the
/// file and field on a missing file, a bad format tag or a malformed value.
[[nodiscard]] CheckpointMeta read_checkpoint_meta(const std::string& ckpt_dir, config::TrainConfig* config);

/// Loads the weights (and optimizer and RNG state when given) of a checkpoint into existing
/// objects built with the checkpoint's options.
/// rank: whose generator state restore_rng restores (0: the one every checkpoint has; r > 0: a
/// data-parallel checkpoint's "cpu_generator_state_rank<r>", an error naming the checkpoint and
/// the rank when it is missing).
void load_checkpoint_state(const std::string& ckpt_dir, torch::nn::Module& decoder, torch::optim::Optimizer* optimizer,
                           bool restore_rng, int rank = 0);

/// A checkpoint directory, or a run directory (its RUN/best, else its newest checkpoint), or a
/// model directory (data/models/default) -> the checkpoint directory to load.
[[nodiscard]] std::string resolve_checkpoint(const std::string& path);

/// A decoder ready for inference (eval mode), with the config it was trained with. Throws
/// naming the checkpoint when `expected_codes` is given and differs from the checkpoint's code
/// book.
[[nodiscard]] model::Decoder load_decoder(const std::string& path, config::TrainConfig* config,
                                          CheckpointMeta* meta = nullptr,
                                          const codes::CodeOptions* expected_codes = nullptr);

/// Deletes all but the `keep` newest checkpoints, never the one named by RUN/best.
void prune_checkpoints(const std::string& run_dir, int keep);

}  // namespace itraj::train
