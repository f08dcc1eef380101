// train::FusedAdamW against torch::optim::AdamW: the same parameters after several steps (with
// and without weight decay, at 1 and 2 threads, a parameter without gradient left alone), the
// same state, and optimizer states saved by one loaded by the other.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <sstream>
#include <string>
#include <vector>

#include "interacttraj/train/fused_adamw.h"

namespace itraj::train {
namespace {

namespace optim = torch::optim;
using torch::Tensor;

constexpr double kRelTol = 1e-6;

std::vector<Tensor> make_params(uint64_t seed) {
  torch::manual_seed(seed);
  std::vector<Tensor> ps;
  for (const std::vector<int64_t>& shape : std::vector<std::vector<int64_t>>{{300, 257}, {1}, {5, 3, 7}, {70001}}) {
    ps.push_back(torch::randn(shape).requires_grad_(true));
  }
  ps.push_back(torch::randn({4, 4}).requires_grad_(true));  // never gets a gradient
  return ps;
}

// Gradients for step k, the same for both optimizers (the last parameter gets none).
void set_grads(std::vector<Tensor>& ps, int k) {
  torch::manual_seed(1000 + k);
  for (size_t i = 0; i + 1 < ps.size(); ++i) ps[i].mutable_grad() = torch::randn(ps[i].sizes()) * (0.1 + k);
}

void expect_close(const Tensor& a, const Tensor& b, const std::string& what) {
  const double scale = b.abs().max().item<double>();
  const double diff = (a - b).abs().max().item<double>();
  EXPECT_LE(diff, kRelTol * std::max(scale, 1e-30)) << what << ": max |diff| " << diff << ", max |ref| " << scale;
}

void expect_same_params(const std::vector<Tensor>& a, const std::vector<Tensor>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)
    expect_close(a[i].detach(), b[i].detach(), what + " param " + std::to_string(i));
}

void run_steps(optim::Optimizer& opt, std::vector<Tensor>& ps, int first, int count) {
  for (int k = first; k < first + count; ++k) {
    set_grads(ps, k);
    opt.step();
  }
}

TEST(FusedAdamW, MatchesTorchAdamWOverStepsWithAndWithoutWeightDecay) {
  for (const double wd : {1e-4, 0.0, 0.05}) {
    for (const int threads : {1, 2}) {
      at::set_num_threads(threads);
      auto pa = make_params(7), pb = make_params(7);
      const auto o = optim::AdamWOptions(3e-3).betas({0.9, 0.999}).eps(1e-8).weight_decay(wd);
      optim::AdamW ref(pa, o);
      FusedAdamW fused(pb, o);
      run_steps(ref, pa, 0, 6);
      run_steps(fused, pb, 0, 6);
      const std::string what = "wd " + std::to_string(wd) + ", " + std::to_string(threads) + " thread(s)";
      expect_same_params(pa, pb, what);
      // The parameter without a gradient is untouched and has no state, as with AdamW.
      EXPECT_TRUE(torch::equal(pb.back(), make_params(7).back())) << what;
      EXPECT_EQ(ref.state().size(), fused.state().size()) << what;
      for (size_t i = 0; i + 1 < pa.size(); ++i) {
        const auto& sa =
            static_cast<optim::AdamWParamState&>(*ref.state().at(c10::guts::to_string(pa[i].unsafeGetTensorImpl())));
        const auto& sb =
            static_cast<optim::AdamWParamState&>(*fused.state().at(c10::guts::to_string(pb[i].unsafeGetTensorImpl())));
        EXPECT_EQ(sa.step(), sb.step()) << what;
        expect_close(sb.exp_avg(), sa.exp_avg(), what + " exp_avg " + std::to_string(i));
        expect_close(sb.exp_avg_sq(), sa.exp_avg_sq(), what + " exp_avg_sq " + std::to_string(i));
      }
    }
  }
  at::set_num_threads(1);
}

TEST(FusedAdamW, StatesSavedByEitherLoadIntoTheOther) {
  const auto o = optim::AdamWOptions(1e-3).weight_decay(1e-4);
  // AdamW for 3 steps, saved, then loaded into FusedAdamW for 3 more; against AdamW for all 6.
  auto pa = make_params(3), pb = make_params(3);
  optim::AdamW ref(pa, o);
  run_steps(ref, pa, 0, 6);
  optim::AdamW first(pb, o);
  run_steps(first, pb, 0, 3);
  std::stringstream buf;
  {
    torch::serialize::OutputArchive a;
    first.save(a);
    a.save_to(buf);
  }
  FusedAdamW second(pb, o);
  {
    torch::serialize::InputArchive a;
    a.load_from(buf);
    second.load(a);
  }
  run_steps(second, pb, 3, 3);
  expect_same_params(pa, pb, "AdamW -> FusedAdamW");
  // And back: FusedAdamW's state into AdamW.
  auto pc = make_params(3);
  FusedAdamW f(pc, o);
  run_steps(f, pc, 0, 3);
  std::stringstream buf2;
  {
    torch::serialize::OutputArchive a;
    f.save(a);
    a.save_to(buf2);
  }
  optim::AdamW g(pc, o);
  {
    torch::serialize::InputArchive a;
    a.load_from(buf2);
    g.load(a);
  }
  run_steps(g, pc, 3, 3);
  expect_same_params(pa, pc, "FusedAdamW -> AdamW");
}

TEST(FusedAdamW, AmsgradAndNonContiguousParametersFallBackToAdamW) {
  auto pa = make_params(5), pb = make_params(5);
  const auto o = optim::AdamWOptions(1e-3).amsgrad(true);
  optim::AdamW ref(pa, o);
  FusedAdamW fused(pb, o);
  run_steps(ref, pa, 0, 4);
  run_steps(fused, pb, 0, 4);
  expect_same_params(pa, pb, "amsgrad");
  // A transposed (non-contiguous) parameter.
  torch::manual_seed(2);
  Tensor base_a = torch::randn({6, 9}), base_b = base_a.clone();
  std::vector<Tensor> ta{base_a.t().requires_grad_(true)}, tb{base_b.t().requires_grad_(true)};
  optim::AdamW ref2(ta, optim::AdamWOptions(1e-2));
  FusedAdamW fused2(tb, optim::AdamWOptions(1e-2));
  for (int k = 0; k < 3; ++k) {
    torch::manual_seed(50 + k);
    const Tensor g = torch::randn({9, 6});
    ta[0].mutable_grad() = g.clone();
    tb[0].mutable_grad() = g.clone();
    ref2.step();
    fused2.step();
  }
  expect_same_params(ta, tb, "non-contiguous");
}

}  // namespace
}  // namespace itraj::train
