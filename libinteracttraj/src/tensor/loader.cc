// Shards -> shuffled, deterministic batches (tensor/loader.h).
#include "interacttraj/tensor/loader.h"

#include <algorithm>
#include <chrono>
#include <iterator>
#include <numeric>
#include <random>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/core/error.h"

namespace itraj::tensor {

namespace {
constexpr size_t kMaxSkippedListed = 100;
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

const io::ShardReader& ReaderCache::get(const std::string& path) {
  for (size_t i = 0; i < open_.size(); ++i) {
    if (open_[i].first == path) {
      if (i + 1 != open_.size()) std::rotate(open_.begin() + i, open_.begin() + i + 1, open_.end());
      return *open_.back().second;
    }
  }
  if (open_.size() >= capacity_) open_.erase(open_.begin());
  open_.emplace_back(path, std::make_unique<io::ShardReader>(path));
  return *open_.back().second;
}

WindowDataset::WindowDataset(std::vector<std::string> shards, SampleOptions sample, codes::CodeOptions codes,
                             bool skip_bad_shards)
    : sample_(sample), codes_(codes), skip_bad_shards_(skip_bad_shards) {
  sample_.validate();
  codes_.validate();
  offsets_.push_back(0);
  for (const std::string& path : shards) {
    int64_t n = 0;
    try {
      io::ShardReader r(path);
      n = r.num_scenes();
    } catch (const Error& e) {
      if (!skip_bad_shards) throw;
      skipped_.push_back({path, -1, e.what()});
      continue;
    }
    shards_.push_back(path);
    total_ += n;
    offsets_.push_back(total_);
  }
  codes_cache_.resize(static_cast<size_t>(total_));
}

std::pair<size_t, int64_t> WindowDataset::locate(int64_t i) const {
  ITRAJ_CHECK(i >= 0 && i < total_, "dataset: window %lld out of range [0, %lld)", static_cast<long long>(i),
              static_cast<long long>(total_));
  const auto it = std::upper_bound(offsets_.begin(), offsets_.end(), i);
  const size_t shard = static_cast<size_t>(it - offsets_.begin()) - 1;
  return {shard, i - offsets_[shard]};
}

scene::Scene WindowDataset::read(int64_t i, ReaderCache* readers) const {
  const auto [shard, scene] = locate(i);
  return readers->get(shards_[shard]).read(scene);
}

WindowSample WindowDataset::build(int64_t i, ReaderCache* readers) const {
  const auto [shard, index] = locate(i);
  scene::Scene w;
  try {
    w = readers->get(shards_[shard]).read(index);
  } catch (const Error& e) {
    throw ShardReadError(shards_[shard], index,
                         format("%s scene %lld: %s", shards_[shard].c_str(), static_cast<long long>(index), e.what()));
  }
  try {
    std::shared_ptr<const codes::ExtractedCodes> ex;
    {
      std::lock_guard<std::mutex> lock(cache_mu_);
      ex = codes_cache_[static_cast<size_t>(i)];
    }
    if (!ex) {
      codes::ExtractedCodes full = codes::extract_codes_detailed(w, codes_);
      auto slim = std::make_shared<codes::ExtractedCodes>();
      slim->codes = std::move(full.codes);
      slim->agent_indices = std::move(full.agent_indices);
      ex = slim;
      std::lock_guard<std::mutex> lock(cache_mu_);
      codes_cache_[static_cast<size_t>(i)] = ex;
    }
    return build_sample(w, *ex, sample_);
  } catch (const Error& e) {
    ITRAJ_FAIL("%s scene %lld: %s", shards_[shard].c_str(), static_cast<long long>(index), e.what());
  }
}

Loader::Loader(std::shared_ptr<const WindowDataset> dataset, LoaderOptions options, LoaderPosition start)
    : dataset_(std::move(dataset)), options_(options), start_(start) {
  ITRAJ_CHECK(options_.batch_size >= 1, "loader: batch_size must be >= 1, found %d", options_.batch_size);
  ITRAJ_CHECK(options_.workers >= 1, "loader: workers must be >= 1, found %d", options_.workers);
  ITRAJ_CHECK(options_.prefetch_batches >= 1, "loader: prefetch_batches must be >= 1, found %d",
              options_.prefetch_batches);
  ITRAJ_CHECK(options_.world_size >= 1 && options_.rank >= 0 && options_.rank < options_.world_size,
              "loader: rank %d is not in [0, world size %d)", options_.rank, options_.world_size);
  const int64_t global = static_cast<int64_t>(options_.batch_size) * options_.world_size;
  batches_per_epoch_ = dataset_->size() / global;
  ITRAJ_CHECK(batches_per_epoch_ >= 1,
              "loader: %lld windows do not fill one batch of %d x %d rank(s) (shards: %zu, first: %s)",
              static_cast<long long>(dataset_->size()), options_.batch_size, options_.world_size,
              dataset_->shards().size(), dataset_->shards().empty() ? "none" : dataset_->shards()[0].c_str());
  ITRAJ_CHECK(start_.epoch >= 0 && start_.batch >= 0 && start_.batch < batches_per_epoch_,
              "loader: start position (epoch %lld, batch %lld) is outside an epoch of %lld batches",
              static_cast<long long>(start_.epoch), static_cast<long long>(start_.batch),
              static_cast<long long>(batches_per_epoch_));
  for (int t = 0; t < options_.workers; ++t) threads_.emplace_back([this] { worker(); });
}

Loader::~Loader() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  for (std::thread& t : threads_) t.join();
}

LoaderPosition Loader::position_of(int64_t seq) const {
  const int64_t flat = start_.epoch * batches_per_epoch_ + start_.batch + seq;
  return {flat / batches_per_epoch_, flat % batches_per_epoch_};
}

std::shared_ptr<const std::vector<int64_t>> Loader::epoch_order(int64_t epoch) const {
  std::lock_guard<std::mutex> lock(order_mu_);
  auto it = orders_.find(epoch);
  if (it != orders_.end()) return it->second;
  auto order = std::make_shared<std::vector<int64_t>>(static_cast<size_t>(dataset_->size()));
  std::iota(order->begin(), order->end(), int64_t{0});
  if (options_.shuffle) {
    std::seed_seq seq{static_cast<uint32_t>(options_.seed), static_cast<uint32_t>(options_.seed >> 32),
                      static_cast<uint32_t>(epoch), static_cast<uint32_t>(epoch >> 32)};
    std::mt19937_64 rng(seq);
    // Fisher-Yates with our own index draw: std::shuffle's use of the engine is not specified
    // by the standard, and the order must not change with the standard library.
    for (size_t i = order->size(); i > 1; --i) {
      const uint64_t j = rng() % i;
      std::swap((*order)[i - 1], (*order)[j]);
    }
  }
  while (orders_.size() >= 3) orders_.erase(orders_.begin());
  orders_[epoch] = order;
  return order;
}

std::vector<int64_t> Loader::batch_indices(LoaderPosition p) const {
  const auto order = epoch_order(p.epoch);
  const int64_t B = options_.batch_size;
  const int64_t first = (p.batch * options_.world_size + options_.rank) * B;
  return std::vector<int64_t>(order->begin() + first, order->begin() + first + B);
}

void Loader::worker() {
  ReaderCache readers;
  for (;;) {
    int64_t seq = 0;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return stop_ || next_job_ < consumed_ + options_.prefetch_batches; });
      if (stop_) return;
      seq = next_job_++;
    }
    const auto t0 = std::chrono::steady_clock::now();
    Batch batch;
    std::vector<SkippedItem> skipped, bad;
    try {
      const std::vector<int64_t> idx = batch_indices(position_of(seq));
      std::vector<WindowSample> samples;
      samples.reserve(idx.size());
      for (int64_t i : idx) {
        try {
          samples.push_back(dataset_->build(i, &readers));
        } catch (const ShardReadError& e) {
          if (!dataset_->skips_bad_shards()) throw;  // ends the run (next() rethrows it)
          bad.push_back({e.file(), e.scene(), e.what()});
        } catch (const Error& e) {
          const auto [shard, scene] = dataset_->locate(i);
          skipped.push_back({dataset_->shards()[shard], scene, e.what()});
        }
      }
      if (!samples.empty()) {
        std::vector<const WindowSample*> ptrs;
        for (const WindowSample& s : samples) ptrs.push_back(&s);
        batch = collate(ptrs, dataset_->sample_options().range_m);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu_);
      if (!error_) error_ = std::current_exception();
      cv_.notify_all();
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      stats_.build_s += seconds_since(t0);
      stats_.windows_skipped += static_cast<int64_t>(skipped.size() + bad.size());
      for (const SkippedItem& s : bad) stats_.bad_shards.add(s.file, s.scene, s.reason);
      for (SkippedItem& s : skipped) {
        if (stats_.skipped.size() < kMaxSkippedListed) stats_.skipped.push_back(std::move(s));
      }
      ready_.emplace(seq, std::move(batch));
    }
    cv_.notify_all();
  }
}

Batch Loader::next() {
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [&] { return error_ || ready_.count(consumed_) > 0; });
    if (error_ && ready_.count(consumed_) == 0) std::rethrow_exception(error_);
    Batch b = std::move(ready_.at(consumed_));
    ready_.erase(consumed_);
    ++consumed_;
    stats_.wait_s += seconds_since(t0);
    lock.unlock();
    cv_.notify_all();
    if (b.size() == 0) continue;
    std::lock_guard<std::mutex> relock(mu_);
    stats_.batches += 1;
    stats_.windows += b.size();
    return b;
  }
}

LoaderPosition Loader::position() const {
  std::lock_guard<std::mutex> lock(mu_);
  return position_of(consumed_);
}

LoaderStats Loader::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  return stats_;
}

}  // namespace itraj::tensor
