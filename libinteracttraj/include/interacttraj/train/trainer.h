// The training loop behind `train --config FILE` (docs/model.md, "Training"):
// AdamW with linear warm-up and cosine decay, gradient clipping, an explicit thread count, a
// progress bar, RUN/train_log.csv (every term, every log_every steps), RUN/val_log.csv and
// RUN/loss_curve.png (at every validation), atomic checkpoints (train/checkpoint.h) every
// checkpoint_every steps and at the end, --resume from the newest checkpoint (exact: same
// batches, same dropout draws, same optimizer state), SIGINT -> checkpoint and stop, and a
// non-finite loss -> DivergedError naming the step and the batch's scenario ids.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "interacttraj/config/train_config.h"
#include "interacttraj/core/error.h"
#include "interacttraj/model/decoder.h"
#include "interacttraj/model/loss.h"
#include "interacttraj/tensor/batch.h"
#include "interacttraj/tensor/sample.h"

namespace itraj::train {

/// A run whose loss or gradient became non-finite (`train` exits with kExitDiverged).
class DivergedError : public Error {
 public:
  using Error::Error;
};

inline constexpr int kExitInterrupted = 130;  ///< SIGINT: a checkpoint was written, then the run stopped
inline constexpr int kExitDiverged = 5;       ///< non-finite loss or gradient

struct RunOptions {
  std::string run_dir;           ///< required
  bool resume = false;           ///< continue from the newest checkpoint in run_dir
  bool handle_sigint = true;     ///< install the SIGINT handler (apps; tests leave it off)
  int64_t stop_after_steps = -1; ///< > 0: stop (with a checkpoint) after this many steps of this
                                 ///< process (tests of resume); the schedule still uses max_steps
  std::string command_line;      ///< recorded in the run
};

struct ValidationResult {
  double loss = 0.0;
  std::map<std::string, double> terms;
  double made_m = 0.0, mfde_m = 0.0;  ///< the model's own generations (modes), ego frame, by code row
  int64_t windows = 0, vehicles = 0;
};

struct TrainResult {
  int64_t step = 0;              ///< steps done in total
  bool interrupted = false;      ///< stopped by SIGINT or stop_after_steps
  double last_loss = 0.0;
  ValidationResult last_validation;
  std::string last_checkpoint;
  double wall_s = 0.0;
};

[[nodiscard]] model::DecoderOptions decoder_options(const config::TrainConfig& config, int num_steps);
[[nodiscard]] model::LossWeights loss_weights(const config::LossConfig& loss);
[[nodiscard]] tensor::SampleOptions sample_options(const config::DataConfig& data, int num_steps);

/// Validation loss and mADE/mFDE of the decoder (eval mode, no gradient) on prepared batches.
[[nodiscard]] ValidationResult validate(model::Decoder& decoder, const std::vector<tensor::Batch>& batches,
                                        const model::LossWeights& weights);

/// Learning rate at a step (0-based): linear warm-up to lr over warmup_steps, then cosine decay
/// to min_lr_ratio * lr at max_steps.
[[nodiscard]] double learning_rate(const config::TrainingConfig& t, int64_t step);

/// Sets intra-op threads (and, once per process, inter-op threads to 1).
void set_threads(int threads);

/// Trains (or resumes). Throws itraj::Error on bad input (naming the config key or file),
/// DivergedError on a non-finite loss.
TrainResult train(const config::TrainConfig& config, const RunOptions& run);

}  // namespace itraj::train
