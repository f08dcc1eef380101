// The training loop behind `train --config FILE` (docs/model.md, "Training"):
// AdamW with linear warm-up and cosine decay, gradient clipping, an explicit thread count, a
// progress bar, RUN/train_log.csv (every term, every log_every steps), RUN/val_log.csv and
// RUN/loss_curve.png (at every validation), atomic checkpoints (train/checkpoint.h) every
// checkpoint_every steps and at the end, --resume from the newest checkpoint (exact: same
// batches, same dropout draws, same optimizer state), SIGINT -> checkpoint and stop, and a
// non-finite loss -> DivergedError naming the step and the batch's scenario ids; data-parallel
// across processes and machines on c10d (train/distributed.h).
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
#include "interacttraj/tensor/loader.h"
#include "interacttraj/tensor/sample.h"
#include "interacttraj/train/distributed.h"

namespace itraj::train {

/// A run whose loss or gradient became non-finite (`train` exits with kExitDiverged).
class DivergedError : public Error {
 public:
  using Error::Error;
};

inline constexpr int kExitInterrupted = 130;  ///< SIGINT: a checkpoint was written, then the run stopped
inline constexpr int kExitDiverged = 5;       ///< non-finite loss or gradient
/// The run finished, but train.on_bad_shard = skip left shards (or windows of shards) out; they
/// are listed in TrainResult::skipped and in the checkpoints' state.json ("skipped"). The same
/// status as `evaluate` and `build-map-library` give for skipped shards.
inline constexpr int kExitSkipped = 3;

struct RunOptions {
  std::string run_dir;            ///< required
  bool resume = false;            ///< continue from the newest checkpoint in run_dir
  bool handle_sigint = true;      ///< install the SIGINT handler (apps; tests leave it off)
  int64_t stop_after_steps = -1;  ///< > 0: stop (with a checkpoint) after this many steps of this
                                  ///< process (tests of resume); the schedule still uses max_steps
  std::string command_line;       ///< recorded in the run
  DistEnv dist;                   ///< this process's rank and the world (read_dist_env(); default: one process)
};

struct ValidationResult {
  double loss = 0.0;
  std::map<std::string, double> terms;
  double made_m = 0.0, mfde_m = 0.0;  ///< the model's own generations (modes), ego frame, by code row
  int64_t windows = 0, vehicles = 0;
};

struct TrainResult {
  int64_t step = 0;          ///< steps done in total
  bool interrupted = false;  ///< stopped by SIGINT or stop_after_steps
  double last_loss = 0.0;
  ValidationResult last_validation;
  std::string last_checkpoint;
  double wall_s = 0.0;
  int world_size = 1;         ///< ranks of the run
  double collective_s = 0.0;  ///< seconds this process spent in c10d collectives
  /// Shards left out (train.on_bad_shard = skip): those that did not open (train or validation,
  /// scene -1) and, one entry per shard, those with windows that could not be read during the
  /// run on this process (scene: the first such window). Empty with on_bad_shard = error, which
  /// stops the run instead.
  std::vector<tensor::SkippedItem> skipped;
  int64_t windows_skipped = 0;  ///< training windows left out on this process, all reasons
  bool replicas_checked =
      false;  ///< distributed: every rank's parameters were found identical to rank 0's at the last checkpoint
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

/// glibc malloc: blocks up to 32 MiB come from the heap (M_MMAP_THRESHOLD 32 MiB, its maximum) and
/// freed memory stays there for reuse (M_TRIM_THRESHOLD 2 GiB) instead of going back to the kernel.
/// A training step allocates and frees the same large temporaries every step (the map tokens'
/// activations and gradients, 3-13 MB each at the paper size); with the default dynamic
/// thresholds many of them are fresh pages, page-faulted in on every step (issue 9,
/// docs/performance.md). The resident size stays near the step's peak. A no-op with another C
/// library. Returns whether it applied.
///
/// It changes the allocator of the whole process, so the library never calls it (train() does
/// not): an application opts in, once, at start-up, as apps/train's main and bench_train_step do.
bool keep_freed_memory_for_reuse();

/// The windows a rank takes per step: train.batch_size, or (batch_size_is = global) batch_size /
/// world_size, which must divide evenly (else itraj::Error naming the keys and WORLD_SIZE).
[[nodiscard]] int per_rank_batch_size(const config::TrainingConfig& t, int world_size, const std::string& where);

/// Trains (or resumes). With run.dist.world_size > 1 this process is one rank of a data-parallel
/// run (train/distributed.h, docs/distributed.md): it joins the c10d group, takes its share of
/// every global batch, averages gradients with the others, and only rank 0 writes into run_dir.
/// Throws itraj::Error on bad input (naming the config key or file), DivergedError on a
/// non-finite loss, DistributedError when the process group fails.
TrainResult train(const config::TrainConfig& config, const RunOptions& run);

}  // namespace itraj::train
