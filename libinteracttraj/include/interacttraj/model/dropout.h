// Dropout whose masks come from a counter-based hash instead of ATen's Bernoulli draws
// (docs/model.md, "Dropout"; docs/performance.md, "Decoder training step", round 3).
//
// torch::dropout on the CPU draws one Mersenne-twister number per element on one thread: 39 ms of
// the paper-size training step at 1 thread and the same at 2 (it does not parallelise), plus a
// float mask kept for the backward pass. Here each call takes one 64-bit seed from the default
// CPU generator (so torch::manual_seed and the checkpointed generator state fix it, as they fix
// torch::dropout) and element i is kept when a 32-bit hash of (seed, i) is at least p * 2^32:
// the mask is spread over the intra-op threads, is the same for every thread count, and is
// computed again in the backward pass instead of being stored.
//
// The mathematics is torch::dropout's: in training each element is kept with probability 1 - p
// and scaled by 1 / (1 - p), and x * 0 where it is dropped (so NaN and infinity propagate as
// they do there). In eval mode, or with p == 0, x itself is returned. The masks are not the ones
// torch::dropout draws for the same seed; StockDropoutScope gives those (the tests that compare
// the forward with the stock torch::nn modules in train mode use it).
#pragma once

#include <torch/torch.h>

namespace itraj::model {

/// Dropout of x with probability p (0 <= p < 1) when `train`, as described above. Any shape and
/// strides (the result is contiguous in training); float and double on the CPU (other dtypes and
/// devices, and tensors of 2^32 elements or more, fall back to torch::dropout).
[[nodiscard]] torch::Tensor apply_dropout(const torch::Tensor& x, double p, bool train);

/// While an instance is alive, apply_dropout() on this thread is torch::dropout (ATen's Bernoulli
/// draws: the stock modules' masks for a given seed). Scopes nest.
class StockDropoutScope {
 public:
  StockDropoutScope();
  ~StockDropoutScope();
  StockDropoutScope(const StockDropoutScope&) = delete;
  StockDropoutScope& operator=(const StockDropoutScope&) = delete;

 private:
  bool previous_;
};

}  // namespace itraj::model
