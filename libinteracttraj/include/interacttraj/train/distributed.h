// Data-parallel training on PyTorch's own distributed engine, c10d (docs/distributed.md).
//
// `train` reads the environment a PyTorch launcher sets (torchrun, scripts/train-distributed.sh,
// or the SLURM wrapper line of docs/distributed.md): RANK, WORLD_SIZE, LOCAL_RANK, MASTER_ADDR,
// MASTER_PORT. With WORLD_SIZE > 1 every process joins one process group: a c10d::TCPStore
// rendezvous at MASTER_ADDR:MASTER_PORT (rank 0 runs the store) and c10d::ProcessGroupGloo on
// CPU, or c10d::ProcessGroupNCCL when built with ITRAJ_WITH_NCCL against a CUDA LibTorch.
//
// Every wait is bounded by one timeout (train.dist_timeout_s): the rendezvous (a rank that never
// arrives) and every collective (a rank that died, hangs or never gets there). Any failure of the
// group becomes a DistributedError, and `train` exits with kExitDistributed; nothing hangs.
//
// c10d's headers stay inside distributed.cc; this header needs only torch::Tensor.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "interacttraj/core/error.h"

namespace itraj::train {

/// The process group failed: a rank died, did not arrive or did not answer within the timeout.
/// The message names this rank, the operation, the cause c10d gave and the timeout.
class DistributedError : public Error {
 public:
  using Error::Error;
};

inline constexpr int kExitDistributed = 6;  ///< `train`: the process group failed (DistributedError)

/// The launcher environment. Default: one process.
struct DistEnv {
  int rank = 0;                           ///< RANK, in [0, world_size)
  int world_size = 1;                     ///< WORLD_SIZE, >= 1
  int local_rank = 0;                     ///< LOCAL_RANK (rank on this machine); RANK when unset
  std::string master_addr = "127.0.0.1";  ///< MASTER_ADDR: host of rank 0 (the TCPStore server)
  int master_port = 29500;                ///< MASTER_PORT, in [1, 65535]
  [[nodiscard]] bool distributed() const { return world_size > 1; }
};

/// Reads RANK, WORLD_SIZE, LOCAL_RANK, MASTER_ADDR and MASTER_PORT through `getenv` (std::getenv
/// when empty). None of them set, or WORLD_SIZE=1: one process. Throws itraj::Error naming the
/// variable, what was expected and what was found on: a value that is not a whole number,
/// WORLD_SIZE < 1, WORLD_SIZE > 1 without RANK, MASTER_ADDR or MASTER_PORT, RANK outside
/// [0, WORLD_SIZE), RANK or LOCAL_RANK set without WORLD_SIZE, LOCAL_RANK outside
/// [0, WORLD_SIZE), MASTER_PORT outside [1, 65535].
[[nodiscard]] DistEnv read_dist_env(const std::function<const char*(const char*)>& getenv = {});

enum class DistBackend { kGloo, kNccl };

/// Whether this build can create a ProcessGroupNCCL (CMake option ITRAJ_WITH_NCCL).
[[nodiscard]] bool nccl_compiled_in();

struct CommunicatorOptions {
  double timeout_s = 60.0;  ///< rendezvous and every collective; > 0
  DistBackend backend = DistBackend::kGloo;
};

/// The process group of a data-parallel run. A default-constructed Communicator is a world of
/// one: every collective returns at once and leaves its tensors as they are. All ranks must call
/// the collectives in the same order with tensors of the same shapes and dtypes.
class Communicator {
 public:
  Communicator();
  /// Joins the group (blocks until every rank has arrived, at most options.timeout_s). Throws
  /// DistributedError naming MASTER_ADDR:MASTER_PORT when the rendezvous fails; itraj::Error when
  /// backend is kNccl in a build without NCCL. Ignores SIGPIPE (a dead peer's socket must give an
  /// error, not kill this process).
  Communicator(const DistEnv& env, CommunicatorOptions options);
  ~Communicator();
  Communicator(const Communicator&) = delete;
  Communicator& operator=(const Communicator&) = delete;

  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] int world_size() const { return world_size_; }
  [[nodiscard]] bool distributed() const { return world_size_ > 1; }
  [[nodiscard]] double timeout_s() const { return timeout_s_; }

  /// In place: every tensor becomes rank `root`'s. `what` names the operation in errors.
  void broadcast(std::vector<torch::Tensor>& tensors, int root, const std::string& what);
  /// In place: every tensor becomes its sum over the ranks. All tensors are in flight together.
  void allreduce_sum(std::vector<torch::Tensor>& tensors, const std::string& what);
  /// Returns when every rank has called it (or throws after the timeout).
  void barrier(const std::string& what);

  /// Seconds spent inside collectives since construction (transfer plus waiting for slower ranks).
  [[nodiscard]] double collective_s() const { return collective_s_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int rank_ = 0, world_size_ = 1;
  double timeout_s_ = 0.0, collective_s_ = 0.0;
};

/// Averages gradients over the ranks as DDP does: the parameters, in reverse order (the order in
/// which backward produces their gradients), are packed into buckets of at most bucket_bytes (a
/// parameter larger than that gets a bucket of its own); each bucket's gradients are copied into
/// one flat tensor, all buckets are all-reduced (sum) together, divided by the world size and
/// copied back. A parameter whose gradient is undefined on every rank (not used by the forward
/// pass) keeps it undefined; one undefined on some ranks only counts as zeros there.
class GradientAverager {
 public:
  GradientAverager(std::vector<torch::Tensor> parameters, int64_t bucket_bytes);
  /// After backward, before clipping and the optimizer step. No-op in a world of one.
  void average(Communicator& comm, const std::string& what);
  [[nodiscard]] size_t num_buckets() const { return buckets_.size(); }
  /// Bytes all-reduced per call (the gradients' size; the ring moves 2 (W-1)/W times this).
  [[nodiscard]] int64_t bytes() const { return bytes_; }

 private:
  std::vector<torch::Tensor> params_;
  std::vector<std::vector<size_t>> buckets_;  // indices into params_
  int64_t bytes_ = 0;
};

/// Makes every rank's parameters and buffers rank 0's (one collective over all of them).
void broadcast_module(torch::nn::Module& module, Communicator& comm);

/// How many ranks hold parameters or buffers that are not bit-identical to rank 0's (a collective;
/// the same answer on every rank). Data parallelism keeps replicas identical; `train` checks it at
/// every checkpoint.
[[nodiscard]] int64_t count_replica_mismatches(torch::nn::Module& module, Communicator& comm);

/// The default CPU generator state of every rank, gathered at every rank (a collective): element r
/// is rank r's state (uint8 tensor).
[[nodiscard]] std::vector<torch::Tensor> gather_generator_states(Communicator& comm);

/// The seed of rank r's default CPU generator (dropout) in a data-parallel run: a fixed mix of
/// train.seed and the rank, so every rank draws its own masks and a rerun draws the same ones.
[[nodiscard]] uint64_t rank_seed(uint64_t seed, int rank);

}  // namespace itraj::train
