// model/attention.h against the stock torch::nn modules whose parameters it runs on: Linear,
// the decoder MLPs' Sequential, MultiheadAttention (cross and self, with key padding) and
// TransformerDecoder, forward outputs and gradients, in eval mode and in train mode with dropout
// (with StockDropoutScope, the same seed gives the same dropout draws when the draws come in the
// stock order).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "expect_close.h"
#include "interacttraj/model/attention.h"
#include "interacttraj/model/dropout.h"

namespace itraj::model {
namespace {

namespace nn = torch::nn;
using torch::Tensor;

using test::expect_close;  // max |a - b| <= 1e-5 * max |b|

// Runs f on fresh leaf copies of `inputs`, backpropagates sum(f(...) * upstream) and returns the
// output, then the gradients of the inputs and of `params` (in that order).
std::vector<Tensor> run(const std::function<Tensor(const std::vector<Tensor>&)>& f, const std::vector<Tensor>& inputs,
                        const std::vector<Tensor>& params, const Tensor& upstream, uint64_t seed) {
  std::vector<Tensor> leaves;
  for (const auto& t : inputs) leaves.push_back(t.detach().clone().requires_grad_(t.is_floating_point()));
  for (auto p : params) {
    if (p.grad().defined()) p.mutable_grad().zero_();
  }
  torch::manual_seed(seed);
  // ATen's Bernoulli draws in our dropout too (model/dropout.h), so that the stock modules' masks
  // and ours are the same for the same seed and train mode compares the mathematics.
  const StockDropoutScope stock_draws;
  const Tensor out = f(leaves);
  (out * upstream).sum().backward();
  std::vector<Tensor> r{out.detach()};
  for (const auto& l : leaves) {
    if (l.is_floating_point()) r.push_back(l.grad().clone());
  }
  for (const auto& p : params) r.push_back(p.grad().clone());
  return r;
}

void expect_all_close(const std::vector<Tensor>& ours, const std::vector<Tensor>& stock, const std::string& what) {
  ASSERT_EQ(ours.size(), stock.size());
  for (size_t i = 0; i < ours.size(); ++i) {
    expect_close(ours[i], stock[i], what + (i == 0 ? ": output" : ": gradient " + std::to_string(i)));
  }
}

// [B, S] key padding with some keys padded in every row, never all of them.
Tensor padding(int64_t B, int64_t S) {
  Tensor pad = torch::rand({B, S}) < 0.3;
  pad.select(1, 0).fill_(false);
  pad.select(1, S - 1).fill_(true);
  return pad;
}

TEST(Linear, MatchesTorchNnLinearOn2DAnd3DAndStridedInputs) {
  torch::manual_seed(0);
  nn::Linear lin(24, 40);
  for (const Tensor& x : {torch::randn({7, 24}), torch::randn({5, 6, 24}), torch::randn({6, 5, 24}).transpose(0, 1),
                          torch::randn({2, 3, 4, 24})}) {
    std::vector<int64_t> out_sizes = x.sizes().vec();
    out_sizes.back() = 40;
    const Tensor upstream = torch::randn(out_sizes);
    const auto ours = run([&](const auto& in) { return linear(in[0], *lin); }, {x}, lin->parameters(), upstream, 1);
    const auto stock = run([&](const auto& in) { return lin->forward(in[0]); }, {x}, lin->parameters(), upstream, 1);
    expect_all_close(ours, stock, "linear " + std::to_string(x.dim()) + "-D");
  }
}

TEST(Linear, MlpForwardMatchesTheSequential) {
  torch::manual_seed(0);
  nn::Sequential seq(nn::Linear(12, 32), nn::LayerNorm(nn::LayerNormOptions({32})), nn::ReLU(), nn::Linear(32, 8));
  const Tensor x = torch::randn({3, 9, 12}), upstream = torch::randn({3, 9, 8});
  const auto ours = run([&](const auto& in) { return mlp_forward(*seq, in[0]); }, {x}, seq->parameters(), upstream, 1);
  const auto stock = run([&](const auto& in) { return seq->forward(in[0]); }, {x}, seq->parameters(), upstream, 1);
  expect_all_close(ours, stock, "mlp");
}

TEST(Attention, KeyPaddingBiasIsZeroOrMinusInfinityPerHead) {
  const Tensor pad = torch::tensor({0, 1, 0, 1, 1, 0}, torch::kBool).view({2, 3});
  const Tensor b = key_padding_bias(pad, 2);
  ASSERT_EQ(b.sizes(), (std::vector<int64_t>{4, 1, 3}));
  for (int64_t bh = 0; bh < 4; ++bh) {
    for (int64_t s = 0; s < 3; ++s) {
      const float v = b[bh][0][s].item<float>();
      if (pad[bh / 2][s].item<bool>()) {
        EXPECT_TRUE(std::isinf(v) && v < 0) << bh << " " << s;
      } else {
        EXPECT_EQ(v, 0.0f) << bh << " " << s;
      }
    }
  }
  EXPECT_FALSE(key_padding_bias(Tensor(), 2).defined());
}

class AttentionModes : public ::testing::TestWithParam<bool> {};  // train mode (dropout on) or eval

TEST_P(AttentionModes, CrossAttentionMatchesTorchNnMultiheadAttention) {
  const bool train = GetParam();
  torch::manual_seed(0);
  const int64_t B = 3, L = 5, S = 11, E = 32, H = 4;
  nn::MultiheadAttention mha(nn::MultiheadAttentionOptions(E, H).dropout(0.2));
  mha->train(train);
  // Queries sequence-first [L, B, E] (as the stock module takes them), the memory batch-first.
  const Tensor q = torch::randn({L, B, E}), mem = torch::randn({B, S, E}), pad = padding(B, S);
  const Tensor upstream = torch::randn({L, B, E});
  const auto ours = run(
      [&](const auto& in) {
        return attend(*mha, in[0], project_key_values(in[1], {mha.get()})[0], key_padding_bias(pad, H));
      },
      {q, mem}, mha->parameters(), upstream, 5);
  const auto stock = run(
      [&](const auto& in) {
        const Tensor m = in[1].transpose(0, 1);
        return std::get<0>(mha->forward(in[0], m, m, pad, /*need_weights=*/false));
      },
      {q, mem}, mha->parameters(), upstream, 5);
  expect_all_close(ours, stock, train ? "cross-attention, train" : "cross-attention, eval");

  // The padding matters: without it the output differs (so the comparison above tested the masking).
  torch::manual_seed(5);
  const StockDropoutScope stock_draws;  // the same masks as ours[0]: only the padding differs
  const Tensor unmasked = attend(*mha, q, project_key_values(mem, {mha.get()})[0], Tensor());
  EXPECT_GT((unmasked - ours[0]).abs().max().item<double>(), 1e-3);
}

// The keys and values are views of one feature-major product (model/attention.h): a memory that
// is itself a strided view (the decoder's fusion attends to the interaction features transposed
// from sequence-first) and an odd head count give the stock results too.
TEST_P(AttentionModes, CrossAttentionOnAStridedMemoryMatchesTorchNnMultiheadAttention) {
  const bool train = GetParam();
  torch::manual_seed(4);
  const int64_t B = 2, L = 6, S = 9, E = 30, H = 3;
  nn::MultiheadAttention mha(nn::MultiheadAttentionOptions(E, H).dropout(0.2));
  mha->train(train);
  const Tensor q = torch::randn({L, B, E}), mem_seq = torch::randn({S, B, E}), pad = padding(B, S);
  const Tensor upstream = torch::randn({L, B, E});
  const auto ours = run(
      [&](const auto& in) {
        const Tensor mem = in[1].transpose(0, 1);  // [B, S, E], strided
        const KeyValue kv = project_key_values(mem, {mha.get()})[0];
        EXPECT_EQ(kv.k.sizes(), (std::vector<int64_t>{B * H, S, E / H}));
        EXPECT_EQ(kv.v.sizes(), (std::vector<int64_t>{B * H, S, E / H}));
        return attend(*mha, in[0], kv, key_padding_bias(pad, H));
      },
      {q, mem_seq}, mha->parameters(), upstream, 6);
  const auto stock =
      run([&](const auto& in) { return std::get<0>(mha->forward(in[0], in[1], in[1], pad, /*need_weights=*/false)); },
          {q, mem_seq}, mha->parameters(), upstream, 6);
  expect_all_close(ours, stock,
                   train ? "cross-attention, strided memory, train" : "cross-attention, strided memory, eval");
}

TEST_P(AttentionModes, SelfAttentionMatchesTorchNnMultiheadAttention) {
  const bool train = GetParam();
  torch::manual_seed(1);
  const int64_t B = 4, L = 7, E = 24, H = 3;
  nn::MultiheadAttention mha(nn::MultiheadAttentionOptions(E, H).dropout(0.2));
  mha->train(train);
  const Tensor x = torch::randn({L, B, E}), pad = padding(B, L), upstream = torch::randn({L, B, E});
  const auto ours = run([&](const auto& in) { return self_attend(*mha, in[0], key_padding_bias(pad, H)); }, {x},
                        mha->parameters(), upstream, 9);
  const auto stock =
      run([&](const auto& in) { return std::get<0>(mha->forward(in[0], in[0], in[0], pad, /*need_weights=*/false)); },
          {x}, mha->parameters(), upstream, 9);
  expect_all_close(ours, stock, train ? "self-attention, train" : "self-attention, eval");
}

// Two decoder stacks over one memory, their cross-attention keys / values from one product (as the
// decoder runs them), against two stock TransformerDecoders.
TEST_P(AttentionModes, DecoderStacksMatchTorchNnTransformerDecoder) {
  const bool train = GetParam();
  torch::manual_seed(2);
  const int64_t B = 3, N = 6, S = 13, E = 32, H = 4;
  auto layer = nn::TransformerDecoderLayerOptions(E, H).dim_feedforward(64).dropout(0.1).activation(torch::kGELU);
  nn::TransformerDecoder a(nn::TransformerDecoderOptions(layer, 2)), b(nn::TransformerDecoderOptions(layer, 2));
  a->train(train);
  b->train(train);
  std::vector<Tensor> params = a->parameters();
  for (const auto& p : b->parameters()) params.push_back(p);
  const Tensor ta = torch::randn({N, B, E}), tb = torch::randn({N, B, E}), mem = torch::randn({B, S, E});
  const Tensor tgt_pad = padding(B, N), mem_pad = padding(B, S);
  const Tensor upstream = torch::randn({N, B, 2 * E});
  const auto ours = run(
      [&](const auto& in) {
        auto cross = cross_attentions(*a);
        const auto more = cross_attentions(*b);
        cross.insert(cross.end(), more.begin(), more.end());
        const auto kv = project_key_values(in[2], cross);
        const Tensor tb_bias = key_padding_bias(tgt_pad, H), mb = key_padding_bias(mem_pad, H);
        const Tensor oa = decode(*a, in[0], {kv[0], kv[1]}, tb_bias, mb);
        const Tensor ob = decode(*b, in[1], {kv[2], kv[3]}, tb_bias, mb);
        return torch::cat({oa, ob}, -1);
      },
      {ta, tb, mem}, params, upstream, 3);
  const auto stock = run(
      [&](const auto& in) {
        const Tensor m = in[2].transpose(0, 1);
        const Tensor oa = a->forward(in[0], m, {}, {}, tgt_pad, mem_pad);
        const Tensor ob = b->forward(in[1], m, {}, {}, tgt_pad, mem_pad);
        return torch::cat({oa, ob}, -1);
      },
      {ta, tb, mem}, params, upstream, 3);
  expect_all_close(ours, stock, train ? "decoder stacks, train" : "decoder stacks, eval");
}

INSTANTIATE_TEST_SUITE_P(TrainAndEval, AttentionModes, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? std::string("Train") : std::string("Eval"); });

}  // namespace
}  // namespace itraj::model
