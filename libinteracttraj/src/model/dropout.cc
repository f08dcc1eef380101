// Counter-based dropout masks (model/dropout.h).
#include "interacttraj/model/dropout.h"

#include <ATen/CPUGeneratorImpl.h>
#include <ATen/Parallel.h>

#include <cstdint>
#include <limits>
#include <mutex>

#include "interacttraj/core/error.h"

namespace itraj::model {

namespace {

using torch::Tensor;
using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

thread_local bool t_stock_dropout = false;

// A 32-bit integer hash (xor-shift / multiply rounds; every round is a bijection, so distinct
// counters under one seed give distinct values).
inline uint32_t mix32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

// out[i] = in[i] * (kept(i) ? scale : 0) over contiguous arrays of n elements.
template <typename T>
void apply_mask(const T* in, T* out, int64_t n, uint64_t seed, uint32_t threshold, T scale) {
  const uint32_t lo = static_cast<uint32_t>(seed), hi = static_cast<uint32_t>(seed >> 32);
  at::parallel_for(0, n, 1 << 14, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      const uint32_t h = mix32((lo + static_cast<uint32_t>(i) * 0x9e3779b9U) ^ hi);
      out[i] = in[i] * (h >= threshold ? scale : T(0));
    }
  });
}

// x * mask(seed, p) / (1 - p), contiguous.
Tensor masked(const Tensor& x, uint64_t seed, double p) {
  const Tensor in = x.contiguous();
  Tensor out = torch::empty_like(in, at::MemoryFormat::Contiguous);
  // P(h >= threshold) = 1 - threshold / 2^32 = 1 - p, to within 2^-32.
  const auto threshold = static_cast<uint32_t>(std::min(p * 4294967296.0, 4294967295.0));
  if (in.scalar_type() == torch::kFloat32) {
    apply_mask(in.data_ptr<float>(), out.data_ptr<float>(), in.numel(), seed, threshold,
               static_cast<float>(1.0 / (1.0 - p)));
  } else {
    apply_mask(in.data_ptr<double>(), out.data_ptr<double>(), in.numel(), seed, threshold, 1.0 / (1.0 - p));
  }
  return out;
}

uint64_t draw_seed() {
  at::Generator gen = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(gen.mutex());
  return gen.get<at::CPUGeneratorImpl>()->random64();
}

struct CounterDropout : torch::autograd::Function<CounterDropout> {
  static Tensor forward(AutogradContext* ctx, const Tensor& x, double p) {
    const uint64_t seed = draw_seed();
    ctx->saved_data["seed"] = static_cast<int64_t>(seed);
    ctx->saved_data["p"] = p;
    return masked(x.detach(), seed, p);
  }
  static variable_list backward(AutogradContext* ctx, variable_list grads) {
    const auto seed = static_cast<uint64_t>(ctx->saved_data["seed"].toInt());
    return {masked(grads[0].detach(), seed, ctx->saved_data["p"].toDouble()), Tensor()};
  }
};

}  // namespace

Tensor apply_dropout(const Tensor& x, double p, bool train) {
  ITRAJ_CHECK(p >= 0 && p < 1, "apply_dropout: p must be in [0, 1), found %g", p);
  if (!train || p == 0) return x;
  const bool supported = x.device().is_cpu() &&
                         (x.scalar_type() == torch::kFloat32 || x.scalar_type() == torch::kFloat64) &&
                         x.numel() < (int64_t{1} << 32);
  if (t_stock_dropout || !supported) return torch::dropout(x, p, train);
  return CounterDropout::apply(x, p);
}

StockDropoutScope::StockDropoutScope() : previous_(t_stock_dropout) { t_stock_dropout = true; }
StockDropoutScope::~StockDropoutScope() { t_stock_dropout = previous_; }

}  // namespace itraj::model
