// AdamW with a one-pass update per parameter (issue 9; docs/performance.md, "Decoder training step").
//
// torch::optim::AdamW (LibTorch 1.13) updates a parameter with nine tensor operations (mul_,
// mul_, add_, mul_, addcmul_, sqrt, div, add_, addcdiv_), each of them a pass over the parameter,
// its gradient or its moments, and two of them allocate a temporary. At the paper size (8.1 M
// parameters) that is several hundred MB of memory traffic a step. FusedAdamW does the same
// arithmetic, in the same order and in float, in one loop over each parameter's elements:
//
//   p  = p * (1 - lr * weight_decay)
//   m  = m * beta1 + (1 - beta1) * g
//   v  = v * beta2 + (1 - beta2) * g * g
//   p  = p + (-lr / (1 - beta1^t)) * m / (sqrt(v) / sqrt(1 - beta2^t) + eps)
//
// It IS a torch::optim::AdamW: the options, the per-parameter state (step, exp_avg, exp_avg_sq,
// keyed as AdamW keys it), save() and load() are AdamW's, so checkpoints and optimizer states
// written by either load into the other. Results agree with AdamW's to float rounding (ATen's
// vectorised kernels may fuse a multiply-add; tests/train/fused_adamw_test.cc). A parameter
// group with amsgrad, or a parameter that is not a dense contiguous float CPU tensor with a
// gradient of the same layout, is updated by AdamW::step() as before.
#pragma once

#include <torch/torch.h>

#include <vector>

namespace itraj::train {

class FusedAdamW : public torch::optim::AdamW {
 public:
  explicit FusedAdamW(std::vector<torch::Tensor> params, torch::optim::AdamWOptions defaults = {})
      : torch::optim::AdamW(std::move(params), defaults) {}
  torch::Tensor step(LossClosure closure = nullptr) override;
};

}  // namespace itraj::train
