// Accumulators: sums and counts that merge, so each thread accumulates its own share of the
// scenes and the shares are merged at the end (merging equals one pass over all values, up to
// floating-point summation order).
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <string>

namespace itraj::metrics {

/// Arithmetic mean of the values added. mean() is NaN when nothing was added.
struct MeanAccumulator {
  double sum = 0.0;
  int64_t count = 0;
  void add(double value) {
    sum += value;
    ++count;
  }
  void merge(const MeanAccumulator& other) {
    sum += other.sum;
    count += other.count;
  }
  [[nodiscard]] double mean() const {
    return count > 0 ? sum / static_cast<double>(count) : std::numeric_limits<double>::quiet_NaN();
  }
};

/// Means keyed by a string (breakdowns: per trajectory type, per interaction type, per code field).
struct GroupedMean {
  std::map<std::string, MeanAccumulator> groups;
  void add(const std::string& key, double value) { groups[key].add(value); }
  void merge(const GroupedMean& other) {
    for (const auto& [k, acc] : other.groups) groups[k].merge(acc);
  }
};

/// The reference code's reduction (reference-implementation.md section 5.2): scenes fall into
/// batches of B consecutive dataset indices (batch b = index / B); per batch the agent values are
/// pooled (mean_b = mean over the batch's agents, min_b = min over them); the logged epoch value is
/// the mean of the per-batch values weighted by the batch's number of scenes (Lightning's
/// batch-size weighting). Batches without any value are left out. Keyed by batch index, so
/// merging shares in any order gives the single-pass result.
class BatchedAccumulator {
 public:
  struct Cell {
    double sum = 0.0;
    double min = std::numeric_limits<double>::infinity();
    int64_t count = 0;   ///< values (agents)
    int64_t scenes = 0;  ///< scenes in the batch (the weight)
  };
  void add_scene(int64_t batch) { ++cells_[batch].scenes; }
  void add(int64_t batch, double value);
  void merge(const BatchedAccumulator& other);
  /// sum_b scenes_b * mean_b / sum_b scenes_b; NaN when empty.
  [[nodiscard]] double weighted_mean_of_means() const;
  /// sum_b scenes_b * min_b / sum_b scenes_b; NaN when empty.
  [[nodiscard]] double weighted_mean_of_mins() const;
  [[nodiscard]] const std::map<int64_t, Cell>& cells() const { return cells_; }

 private:
  std::map<int64_t, Cell> cells_;
};

}  // namespace itraj::metrics
