// The decoder's forward (model/decoder.cc on model/attention.h) against the forward it replaced,
// which ran the stock torch::nn modules (Sequential, TransformerDecoder, MultiheadAttention) on the
// same parameters: with the shipped model (data/models/default) in eval mode on padded batches,
// and with a small random model in train mode (dropout on, the same seed), outputs and the
// loss's gradients, for every variant.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/model/decoder.h"
#include "interacttraj/model/dropout.h"
#include "interacttraj/model/loss.h"
#include "interacttraj/tensor/batch.h"
#include "interacttraj/train/checkpoint.h"
#include "test_util/paths.h"
#include "cut_map.h"
#include "test_util/synthetic_windows.h"

namespace itraj::model {
namespace {

namespace nn = torch::nn;
using torch::Tensor;

nn::Module& child(nn::Module& m, const std::string& name) { return *m.named_children()[name]; }

Tensor stock_mlp(nn::Module& mlp, const Tensor& x) { return child(mlp, "layers").as<nn::SequentialImpl>()->forward(x); }

Tensor integrate(const Tensor& raw) { return torch::cat({raw.narrow(-1, 0, 3).cumsum(-2), raw.narrow(-1, 3, 2)}, -1); }

Tensor stock_map(nn::Module& map, const tensor::DecoderInput& in) {
  const Tensor valid = in.segment_mask.unsqueeze(-1);
  Tensor e = stock_mlp(child(map, "line"), in.segments) +
             child(map, "type").as<nn::EmbeddingImpl>()->forward(in.segment_type) +
             child(map, "signal").as<nn::EmbeddingImpl>()->forward(in.segment_signal);
  e = e * valid;
  const Tensor context = torch::ones({e.size(0), e.size(2)}, e.options());
  Tensor mean_e, mean_c;
  int64_t i = 0;
  for (const auto& block : *child(map, "blocks").as<nn::ModuleListImpl>()) {
    Tensor h = block->as<nn::SequentialImpl>()->forward(i == 0 ? e : mean_e) * (i == 0 ? context : mean_c).unsqueeze(1);
    const Tensor c = h.masked_fill(valid.logical_not(), -std::numeric_limits<float>::infinity()).amax(1);
    h = h * valid;
    if (i == 0) {
      mean_e = h;
      mean_c = c;
    } else {
      mean_e = (mean_e * static_cast<double>(i) + h) / static_cast<double>(i + 1);
      mean_c = (mean_c * static_cast<double>(i) + c) / static_cast<double>(i + 1);
    }
    ++i;
  }
  return torch::cat({mean_e, mean_c.unsqueeze(1).expand_as(mean_e)}, -1) * valid;
}

// DecoderImpl::forward as it was before model/attention.h (commit 2aac925), on the stock modules.
DecoderOutput stock_forward(Decoder& d, const tensor::DecoderInput& in) {
  const DecoderOptions& o = d->options();
  const int64_t B = in.vehicle_code.size(0), N = in.vehicle_code.size(1), F = o.future_steps;
  const Tensor memory = stock_map(child(*d, "map"), in);
  const Tensor seg_pad = in.segment_mask.logical_not(), veh_pad = in.vehicle_mask.logical_not();
  const Tensor mem_t = memory.transpose(0, 1);
  Tensor vcode = in.vehicle_code;
  if (o.variant == Variant::kLctgenLike) vcode = vcode.narrow(-1, 0, codes::kVehicleCodeLength - 1);
  Tensor ev = stock_mlp(child(*d, "vehicle_embed"), code_position_encoding(vcode, o.pe_dim));
  if (o.slot_query) ev = ev + d->named_parameters(false)["slot"].narrow(0, 0, N).unsqueeze(0);
  ev = child(*d, "vehicle_decoder")
           .as<nn::TransformerDecoderImpl>()
           ->forward(ev.transpose(0, 1), mem_t, {}, {}, veh_pad, seg_pad);
  if (o.variant == Variant::kFull) {
    Tensor ei = stock_mlp(child(*d, "interaction_embed"), code_position_encoding(in.interaction_code, o.pe_dim));
    ei = child(*d, "interaction_decoder")
             .as<nn::TransformerDecoderImpl>()
             ->forward(ei.transpose(0, 1), mem_t, {}, {}, veh_pad, seg_pad);
    const Tensor fused =
        std::get<0>(child(*d, "fusion").as<nn::MultiheadAttentionImpl>()->forward(ev, ei, ei, veh_pad, false));
    ev = child(*d, "fusion_norm").as<nn::LayerNormImpl>()->forward(ev + fused);
  }
  const Tensor x = ev.transpose(0, 1).contiguous();
  DecoderOutput out;
  const Tensor q = stock_mlp(child(*d, "segment_query"), x), k = stock_mlp(child(*d, "segment_key"), memory);
  out.segment_logits = torch::bmm(q, k.transpose(1, 2)) / std::sqrt(static_cast<double>(o.d_model));
  out.segment_logits = out.segment_logits.masked_fill(seg_pad.unsqueeze(1), -std::numeric_limits<float>::infinity());
  const int64_t K = o.gmm_components;
  out.position = stock_mlp(child(*d, "position_head"), x).view({B, N, K, 6});
  out.box = stock_mlp(child(*d, "box_head"), x).view({B, N, K, 6});
  out.heading = stock_mlp(child(*d, "heading_head"), x).view({B, N, K, 3});
  out.speed = stock_mlp(child(*d, "speed_head"), x).squeeze(-1);
  out.velocity_heading = stock_mlp(child(*d, "velocity_heading_head"), x).squeeze(-1);
  auto& traj = *child(*d, "trajectory_heads").as<nn::ModuleListImpl>();
  if (o.variant == Variant::kLctgenLike) {
    const int64_t M = o.lctgen_modes;
    out.modes = integrate(stock_mlp(*traj[0], x).view({B, N, M, F, 5}));
    out.mode_logits = stock_mlp(child(*d, "mode_head"), x);
    const Tensor best = out.mode_logits.argmax(-1);
    out.future = out.modes.gather(2, best.view({B, N, 1, 1, 1}).expand({B, N, 1, F, 5})).squeeze(2);
  } else {
    const Tensor flat = x.view({B * N, o.d_model});
    const Tensor types = in.type.reshape({B * N});
    Tensor raw = torch::zeros({B * N, F * 5}, x.options());
    for (int64_t r = 0; r < codes::kNumTrajectoryTypes; ++r) {
      const Tensor idx = (types == r).nonzero().squeeze(1);
      if (idx.numel() == 0) continue;
      raw = raw.index_copy(0, idx, stock_mlp(*traj[r], flat.index_select(0, idx)));
    }
    out.future = integrate(raw.view({B, N, F, 5}));
  }
  return out;
}

// max |a - b| <= tol * max |b| over the finite entries; the infinite ones (padded segments) equal.
// Returns the relative difference. floor: a lower bound on the scale (for gradients that are zero
// in exact arithmetic and round-off noise here).
double expect_close(const Tensor& a, const Tensor& b, const std::string& what, double tol = 1e-5, double floor = 0) {
  EXPECT_TRUE(a.defined() && b.defined()) << what;
  if (!a.defined() || !b.defined() || a.sizes() != b.sizes()) {
    ADD_FAILURE() << what << ": undefined or the shapes differ";
    return 1.0;
  }
  const Tensor finite = torch::isfinite(b);
  EXPECT_TRUE(torch::equal(finite, torch::isfinite(a))) << what << ": the non-finite entries differ";
  EXPECT_TRUE(torch::equal(a.masked_select(finite.logical_not()), b.masked_select(finite.logical_not()))) << what;
  const Tensor fa = a.masked_select(finite), fb = b.masked_select(finite);
  const double scale = std::max(floor, fb.abs().max().item<double>()), diff = (fa - fb).abs().max().item<double>();
  EXPECT_GT(scale, 0.0) << what;
  EXPECT_LE(diff, tol * scale) << what << ": max |diff| " << diff << ", max |reference| " << scale;
  return diff / scale;
}

void expect_outputs_close(const DecoderOutput& a, const DecoderOutput& b, Variant v) {
  expect_close(a.segment_logits, b.segment_logits, "segment_logits");
  expect_close(a.position, b.position, "position");
  expect_close(a.box, b.box, "box");
  expect_close(a.heading, b.heading, "heading");
  expect_close(a.speed, b.speed, "speed");
  expect_close(a.velocity_heading, b.velocity_heading, "velocity_heading");
  expect_close(a.future, b.future, "future");
  if (v == Variant::kLctgenLike) {
    expect_close(a.modes, b.modes, "modes");
    expect_close(a.mode_logits, b.mode_logits, "mode_logits");
  }
}

// n windows, padded on both sides: the windows differ in vehicle count, and the first one's map is
// cut to 20 segments (as in tests/model/decoder_test.cc).
tensor::Batch padded_batch(int n, uint64_t seed) {
  std::vector<tensor::WindowSample> ss;
  for (const auto& w : test::synthetic_windows(n, seed)) {
    ss.push_back(tensor::build_sample(w, codes::extract_codes_detailed(w), tensor::SampleOptions{}));
  }
  std::sort(ss.begin(), ss.end(), [](const auto& a, const auto& b) { return a.num_vehicles < b.num_vehicles; });
  tensor::WindowSample& small = ss.front();
  test::cut_map(small, 20);
  std::vector<const tensor::WindowSample*> ptrs;
  for (const auto& s : ss) ptrs.push_back(&s);
  tensor::Batch b = tensor::collate(ptrs, 50.0);
  EXPECT_FALSE(b.input.segment_mask.all().item<bool>()) << "no padded segment";
  EXPECT_FALSE(b.input.vehicle_mask.all().item<bool>()) << "no padded vehicle row";
  return b;
}

TEST(StockForward, TheShippedModelGivesTheStockModulesOutputs) {
  const std::string dir = test::source_dir() + "/data/models/default";
  const train::CheckpointMeta meta = train::read_checkpoint_meta(dir, nullptr);
  Decoder d(meta.model);
  train::load_checkpoint_state(dir, *d, nullptr, /*restore_rng=*/false);
  d->eval();
  torch::NoGradGuard no_grad;
  for (uint64_t seed : {3u, 11u}) {
    const tensor::Batch b = padded_batch(4, seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_outputs_close(d(b.input), stock_forward(d, b.input), meta.model.variant);
  }
}

// The MCG max-pool (decoder.cc's MaskedAmax: amax's gradient, the ties counted in float) against
// the stock masked_fill + amax, with tied maxima: a segment duplicated in each window (its
// features equal another's everywhere, so some channels' maxima are attained twice), ReLU zeros,
// and padded segments in the second window. Outputs, the segments' gradient and the map's.
TEST(StockForward, MapEncoderWithTiedMaximaMatchesTheStockMaxPool) {
  torch::manual_seed(3);
  MapEncoder map(16, 4);
  const int64_t B = 2, S = 10;
  tensor::DecoderInput in;
  in.segments = torch::randn({B, S, 4});
  in.segment_type = torch::randint(0, 8, {B, S});
  in.segment_signal = torch::randint(0, 4, {B, S});
  for (Tensor* t : {&in.segments, &in.segment_type, &in.segment_signal}) t->select(1, 3).copy_(t->select(1, 1));
  in.segment_mask = torch::ones({B, S}, torch::kBool);
  in.segment_mask[1].narrow(0, 6, 4).fill_(false);
  const Tensor upstream = torch::randn({B, S, 32});
  auto run = [&](bool stock) {
    map->zero_grad();
    tensor::DecoderInput i = in;
    i.segments = in.segments.clone().requires_grad_(true);
    const Tensor out = stock ? stock_map(*map, i) : map(i);
    (out * upstream).sum().backward();
    std::vector<Tensor> r{out.detach(), i.segments.grad().clone()};
    for (const auto& p : map->parameters()) r.push_back(p.grad().clone());
    return r;
  };
  const auto ours = run(false), stock = run(true);
  ASSERT_EQ(ours.size(), stock.size());
  for (size_t k = 0; k < ours.size(); ++k) expect_close(ours[k], stock[k], "map encoder tensor " + std::to_string(k));
}

class StockForwardVariants : public ::testing::TestWithParam<Variant> {};

TEST_P(StockForwardVariants, TrainModeOutputsAndGradientsMatch) {
  DecoderOptions o;
  o.variant = GetParam();
  o.d_model = 32;
  o.map_dim = 16;
  o.mcg_layers = 4;  // running means over i = 1, 2, 3 (the forward's add(h, mean, i) / (i + 1))
  o.num_layers = 2;
  o.num_heads = 4;
  o.fusion_heads = 2;
  o.ffn_dim = 64;
  o.pe_dim = 8;
  o.head_hidden = 32;
  o.gmm_components = 2;
  o.dropout = 0.1;
  torch::manual_seed(0);
  Decoder d(o);
  d->train();
  const tensor::Batch b = padded_batch(3, 5);
  auto step = [&](bool stock) {
    d->zero_grad();
    torch::manual_seed(42);               // the same dropout draws, in the same order:
    const StockDropoutScope stock_draws;  // ATen's Bernoulli draws in ours too (model/dropout.h)
    const DecoderOutput out = stock ? stock_forward(d, b.input) : d(b.input);
    const LossTerms lt = compute_loss(out, b.input, b.target, LossWeights{}, o.variant);
    lt.total.backward();
    std::vector<Tensor> grads;
    for (const auto& p : d->parameters()) grads.push_back(p.grad().defined() ? p.grad().clone() : Tensor());
    return std::make_tuple(out, lt.total.item<double>(), grads);
  };
  const auto [ours, ours_loss, ours_grads] = step(false);
  const auto [stock, stock_loss, stock_grads] = step(true);
  expect_outputs_close(ours, stock, o.variant);
  EXPECT_NEAR(ours_loss, stock_loss, 1e-5 * std::abs(stock_loss));
  const auto names = d->named_parameters().keys();
  ASSERT_EQ(ours_grads.size(), stock_grads.size());
  int compared = 0;
  double worst = 0, largest = 0;
  for (const auto& g : stock_grads) {
    if (g.defined()) largest = std::max(largest, g.abs().max().item<double>());
  }
  // Some gradients are zero in exact arithmetic: the segment key MLP's output bias (and the
  // LayerNorm bias before it) shifts all of a query's segment logits by one constant, which the
  // softmax ignores. Here they are round-off, ~1e-9; they are compared at 1e-6 of the largest
  // gradient entry rather than at their own size.
  const double floor = 1e-6 * largest;
  for (size_t i = 0; i < ours_grads.size(); ++i) {
    // No gradient and an all-zero one are the same (zero_grad keeps zeroed tensors).
    auto zero = [](const Tensor& g) { return !g.defined() || g.abs().max().item<double>() == 0.0; };
    if (zero(ours_grads[i]) && zero(stock_grads[i])) continue;
    worst = std::max(worst, expect_close(ours_grads[i], stock_grads[i], "gradient of " + names[i], 1e-4, floor));
    ++compared;
  }
  std::printf("%d parameter gradients compared, largest relative difference %.2e\n", compared, worst);
  EXPECT_GT(compared, static_cast<int>(ours_grads.size()) / 2);
}

INSTANTIATE_TEST_SUITE_P(AllVariants, StockForwardVariants,
                         ::testing::Values(Variant::kFull, Variant::kNoInteraction, Variant::kLctgenLike),
                         [](const auto& info) { return std::string(to_string(info.param)); });

}  // namespace
}  // namespace itraj::model
