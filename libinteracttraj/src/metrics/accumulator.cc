#include "interacttraj/metrics/accumulator.h"

#include <algorithm>

namespace itraj::metrics {

void BatchedAccumulator::add(int64_t batch, double value) {
  Cell& c = cells_[batch];
  c.sum += value;
  c.min = std::min(c.min, value);
  ++c.count;
}

void BatchedAccumulator::merge(const BatchedAccumulator& other) {
  for (const auto& [b, o] : other.cells_) {
    Cell& c = cells_[b];
    c.sum += o.sum;
    c.min = std::min(c.min, o.min);
    c.count += o.count;
    c.scenes += o.scenes;
  }
}

namespace {
template <typename F>
double weighted(const std::map<int64_t, BatchedAccumulator::Cell>& cells, F value_of) {
  double num = 0.0, den = 0.0;
  for (const auto& [b, c] : cells) {
    if (c.count == 0 || c.scenes == 0) continue;
    num += static_cast<double>(c.scenes) * value_of(c);
    den += static_cast<double>(c.scenes);
  }
  return den > 0 ? num / den : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

double BatchedAccumulator::weighted_mean_of_means() const {
  return weighted(cells_, [](const Cell& c) { return c.sum / static_cast<double>(c.count); });
}

double BatchedAccumulator::weighted_mean_of_mins() const {
  return weighted(cells_, [](const Cell& c) { return c.min; });
}

}  // namespace itraj::metrics
