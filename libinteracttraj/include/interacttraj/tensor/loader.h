// Shuffled batches from any number of shards, built by worker threads, with bounded memory
// (at most prefetch_batches finished batches wait) and a deterministic order: the batch at
// (epoch, index) depends only on the shards, the seed, the batch size and the rank/world split,
// never on thread timing, so a resumed run sees exactly the batches the interrupted one would
// have seen.
//
// Order: epoch e's permutation of all windows is drawn with std::mt19937_64 seeded by
// (seed, e). With world size W and per-rank batch B, global batch k of the epoch is the windows
// order[k*B*W, (k+1)*B*W) and rank r takes the r-th slice of B of it, so the union over ranks
// is the single-process epoch with batch B*W. Incomplete last batches are dropped.
//
// Codes: Psi runs once per window, the first time the window is built; the codes (not the
// features) are kept in memory for the rest of the run (about 1-2 KB per window).
//
// A window that cannot be built (no lane segment in range, Psi refuses it) is left out of its
// batch and counted with its reason (stats()); never silently. A window whose shard cannot be
// read (I/O error, checksum mismatch, corrupt layout) is a ShardReadError: it stops the run
// unless the dataset skips bad shards, and then it is counted per shard (stats().bad_shards).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/core/error.h"
#include "interacttraj/io/shard.h"
#include "interacttraj/io/unreadable_scenes.h"
#include "interacttraj/tensor/batch.h"
#include "interacttraj/tensor/sample.h"

namespace itraj::tensor {

struct SkippedItem {
  std::string file;
  int64_t scene = -1;  ///< -1: the whole file
  std::string reason;
};

/// A window whose shard could not be read, as opposed to a window that reads but yields no
/// sample (the message names the file and the scene).
class ShardReadError : public Error {
 public:
  ShardReadError(std::string file, int64_t scene, const std::string& message)
      : Error(message), file_(std::move(file)), scene_(scene) {}
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] int64_t scene() const { return scene_; }

 private:
  std::string file_;
  int64_t scene_;
};

/// Open shard readers of one thread (at most `capacity` files open at a time).
class ReaderCache {
 public:
  explicit ReaderCache(size_t capacity = 8) : capacity_(capacity) {}
  const io::ShardReader& get(const std::string& path);

 private:
  size_t capacity_;
  std::vector<std::pair<std::string, std::unique_ptr<io::ShardReader>>> open_;  // most recent last
};

/// The windows of a set of shards, addressed 0..size()-1 in shard order.
class WindowDataset {
 public:
  /// Opens every shard once to count its scenes. A shard that cannot be opened is an error
  /// naming it, or, with skip_bad_shards, left out and listed in skipped_shards(); with
  /// skip_bad_shards a window whose read fails later is left out by the loader (BadShard).
  WindowDataset(std::vector<std::string> shards, SampleOptions sample, codes::CodeOptions codes,
                bool skip_bad_shards = false);
  [[nodiscard]] int64_t size() const { return total_; }
  [[nodiscard]] const std::vector<std::string>& shards() const { return shards_; }
  [[nodiscard]] const std::vector<SkippedItem>& skipped_shards() const { return skipped_; }
  [[nodiscard]] bool skips_bad_shards() const { return skip_bad_shards_; }
  [[nodiscard]] const SampleOptions& sample_options() const { return sample_; }
  [[nodiscard]] const codes::CodeOptions& code_options() const { return codes_; }
  /// (shard index, scene index) of window i.
  [[nodiscard]] std::pair<size_t, int64_t> locate(int64_t i) const;
  [[nodiscard]] scene::Scene read(int64_t i, ReaderCache* readers) const;
  /// Window i as a sample (thread-safe). Throws itraj::Error naming the file and scene:
  /// ShardReadError when the shard cannot be read, plain Error when the window yields no sample.
  [[nodiscard]] WindowSample build(int64_t i, ReaderCache* readers) const;

 private:
  std::vector<std::string> shards_;
  std::vector<int64_t> offsets_;  // [shards + 1]
  int64_t total_ = 0;
  SampleOptions sample_;
  codes::CodeOptions codes_;
  std::vector<SkippedItem> skipped_;
  bool skip_bad_shards_ = false;
  mutable std::mutex cache_mu_;
  mutable std::vector<std::shared_ptr<const codes::ExtractedCodes>> codes_cache_;
};

struct LoaderOptions {
  int batch_size = 16;  ///< per rank
  int workers = 2;
  int prefetch_batches = 4;
  uint64_t seed = 0;
  bool shuffle = true;
  int rank = 0;
  int world_size = 1;
};

struct LoaderPosition {
  int64_t epoch = 0;
  int64_t batch = 0;  ///< index of the batch within the epoch
  bool operator==(const LoaderPosition& o) const { return epoch == o.epoch && batch == o.batch; }
};

struct LoaderStats {
  int64_t batches = 0;               ///< batches handed out
  int64_t windows = 0;               ///< windows in them
  int64_t windows_skipped = 0;       ///< all left out, bad-shard windows included
  std::vector<SkippedItem> skipped;  ///< the first 100 skipped windows
  /// Shards with unreadable windows: how many were left out (each epoch counts again) and the first.
  io::UnreadableScenes bad_shards;
  double wait_s = 0.0;   ///< time next() spent waiting for a batch
  double build_s = 0.0;  ///< worker time spent building batches (summed over workers)
};

class Loader {
 public:
  /// Starts the workers; the first next() returns the batch at `start`.
  Loader(std::shared_ptr<const WindowDataset> dataset, LoaderOptions options, LoaderPosition start = {});
  ~Loader();
  Loader(const Loader&) = delete;
  Loader& operator=(const Loader&) = delete;

  [[nodiscard]] int64_t batches_per_epoch() const { return batches_per_epoch_; }
  /// The next batch (blocks until built); moves into the next epoch after the last batch.
  /// A batch whose windows were all skipped is passed over. Rethrows a worker's exception.
  [[nodiscard]] Batch next();
  /// The position of the batch the next call to next() returns.
  [[nodiscard]] LoaderPosition position() const;
  [[nodiscard]] LoaderStats stats() const;
  /// The window indices of the batch at `p` for this rank (for tests and the docs).
  [[nodiscard]] std::vector<int64_t> batch_indices(LoaderPosition p) const;

 private:
  void worker();
  [[nodiscard]] LoaderPosition position_of(int64_t seq) const;
  std::shared_ptr<const std::vector<int64_t>> epoch_order(int64_t epoch) const;

  std::shared_ptr<const WindowDataset> dataset_;
  LoaderOptions options_;
  LoaderPosition start_;
  int64_t batches_per_epoch_ = 0;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  int64_t next_job_ = 0, consumed_ = 0;
  std::map<int64_t, Batch> ready_;
  std::exception_ptr error_;
  bool stop_ = false;
  LoaderStats stats_;
  mutable std::mutex order_mu_;
  mutable std::map<int64_t, std::shared_ptr<const std::vector<int64_t>>> orders_;
  std::vector<std::thread> threads_;
};

}  // namespace itraj::tensor
