// AdamW in one pass per parameter (train/fused_adamw.h).
#include "interacttraj/train/fused_adamw.h"

#include <ATen/Parallel.h>

#include <cmath>
#include <string>
#include <tuple>

namespace itraj::train {

namespace optim = torch::optim;
using torch::Tensor;

namespace {

// The update of elements [0, n) of one parameter. Compiled with -fno-math-errno
// (libinteracttraj/CMakeLists.txt), so that sqrt vectorises, and with GCC also for AVX2 (chosen
// at load time where the CPU has it), as ATen's own kernels are.
struct Scalars {
  float decay, b1, one_m_b1, b2, one_m_b2, sqrt_bc2, eps, neg_step;
  bool decays;
};

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("avx2", "default")))
#endif
void update(float* __restrict P, const float* __restrict G, float* __restrict M, float* __restrict V, int64_t n,
            const Scalars s) {
  for (int64_t i = 0; i < n; ++i) {
    const float g = G[i];
    const float p = s.decays ? P[i] * s.decay : P[i];
    const float m = M[i] * s.b1 + s.one_m_b1 * g;
    const float v = V[i] * s.b2 + s.one_m_b2 * g * g;
    M[i] = m;
    V[i] = v;
    P[i] = p + s.neg_step * m / (std::sqrt(v) / s.sqrt_bc2 + s.eps);
  }
}

bool fusable(const Tensor& p) {
  if (!p.grad().defined()) return true;  // skipped, as AdamW skips it
  const Tensor& g = p.grad();
  return p.device().is_cpu() && p.scalar_type() == torch::kFloat32 && p.is_contiguous() && !g.is_sparse() &&
         g.device().is_cpu() && g.scalar_type() == torch::kFloat32 && g.is_contiguous() && g.sizes() == p.sizes();
}

}  // namespace

Tensor FusedAdamW::step(LossClosure closure) {
  for (auto& group : param_groups_) {
    const auto& options = static_cast<const optim::AdamWOptions&>(group.options());
    bool ok = !options.amsgrad();
    for (const auto& p : group.params()) ok = ok && fusable(p);
    if (!ok) return optim::AdamW::step(std::move(closure));
  }
  torch::NoGradGuard no_grad;
  Tensor loss = {};
  if (closure != nullptr) {
    at::AutoGradMode enable_grad(true);
    loss = closure();
  }
  for (auto& group : param_groups_) {
    const auto& options = static_cast<const optim::AdamWOptions&>(group.options());
    for (auto& p : group.params()) {
      if (!p.grad().defined()) continue;
      // The state as AdamW::step() keeps it (the same key, so save() / load() are AdamW's).
      const std::string key = c10::guts::to_string(p.unsafeGetTensorImpl());
      auto it = state_.find(key);
      if (it == state_.end()) {
        auto s = std::make_unique<optim::AdamWParamState>();
        s->step(0);
        s->exp_avg(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        s->exp_avg_sq(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        it = state_.emplace(key, std::move(s)).first;
      }
      auto& state = static_cast<optim::AdamWParamState&>(*it->second);
      if (!state.exp_avg().is_contiguous() || !state.exp_avg_sq().is_contiguous()) {
        state.exp_avg(state.exp_avg().contiguous());
        state.exp_avg_sq(state.exp_avg_sq().contiguous());
      }
      state.step(state.step() + 1);
      const double beta1 = std::get<0>(options.betas()), beta2 = std::get<1>(options.betas());
      const double bias_correction1 = 1 - std::pow(beta1, static_cast<double>(state.step()));
      const double bias_correction2 = 1 - std::pow(beta2, static_cast<double>(state.step()));
      // The scalars as ATen's kernels see them: converted to float once.
      Scalars sc{};
      sc.decay = static_cast<float>(1 - options.lr() * options.weight_decay());
      sc.decays = options.weight_decay() != 0;
      sc.b1 = static_cast<float>(beta1), sc.one_m_b1 = static_cast<float>(1 - beta1);
      sc.b2 = static_cast<float>(beta2), sc.one_m_b2 = static_cast<float>(1 - beta2);
      sc.sqrt_bc2 = static_cast<float>(std::sqrt(bias_correction2));
      sc.eps = static_cast<float>(options.eps());
      sc.neg_step = static_cast<float>(-(options.lr() / bias_correction1));
      float* P = p.data_ptr<float>();
      const float* G = p.grad().data_ptr<float>();
      float* M = state.exp_avg().data_ptr<float>();
      float* V = state.exp_avg_sq().data_ptr<float>();
      at::parallel_for(0, p.numel(), 1 << 15, [&](int64_t begin, int64_t end) {
        update(P + begin, G + begin, M + begin, V + begin, end - begin, sc);
      });
    }
  }
  return loss;
}

}  // namespace itraj::train
