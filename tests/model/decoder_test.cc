// The decoder: masks, per-type heads, variants, mixtures, the relative-distance gradient.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/model/decoder.h"
#include "interacttraj/model/generate.h"
#include "interacttraj/model/loss.h"
#include "interacttraj/model/mixture.h"
#include "cut_map.h"
#include "test_util/synthetic_windows.h"

namespace itraj::model {
namespace {

using torch::Tensor;

DecoderOptions tiny(Variant v = Variant::kFull) {
  DecoderOptions o;
  o.variant = v;
  o.d_model = 32;
  o.map_dim = 16;
  o.mcg_layers = 2;
  o.num_layers = 1;
  o.num_heads = 2;
  o.fusion_heads = 2;
  o.ffn_dim = 64;
  o.pe_dim = 8;
  o.head_hidden = 32;
  o.gmm_components = 2;
  o.dropout = 0.0;
  return o;
}

std::vector<tensor::WindowSample> samples(int n, uint64_t seed) {
  std::vector<tensor::WindowSample> out;
  for (const auto& w : test::synthetic_windows(n, seed)) {
    out.push_back(tensor::build_sample(w, codes::extract_codes_detailed(w), tensor::SampleOptions{}));
  }
  return out;
}

tensor::Batch batch_of(const std::vector<const tensor::WindowSample*>& s) { return tensor::collate(s, 50.0); }

TEST(Decoder, OutputShapes) {
  torch::manual_seed(0);
  Decoder d(tiny());
  d->eval();
  const auto ss = samples(2, 1);
  const tensor::Batch b = batch_of({&ss[0], &ss[1]});
  const DecoderOutput o = d(b.input);
  const int64_t B = 2, N = b.input.vehicle_code.size(1), S = b.input.segments.size(1);
  EXPECT_EQ(o.segment_logits.sizes(), (std::vector<int64_t>{B, N, S}));
  EXPECT_EQ(o.position.sizes(), (std::vector<int64_t>{B, N, 2, 6}));
  EXPECT_EQ(o.heading.sizes(), (std::vector<int64_t>{B, N, 2, 3}));
  EXPECT_EQ(o.future.sizes(), (std::vector<int64_t>{B, N, 49, 5}));
  EXPECT_TRUE(torch::isfinite(o.future).all().item<bool>());
}

// Padding a window with more vehicles and segments (by batching it with a bigger one) leaves
// its valid outputs unchanged.
TEST(Decoder, PaddingLeavesValidOutputsUnchanged) {
  torch::manual_seed(0);
  for (Variant v : {Variant::kFull, Variant::kNoInteraction, Variant::kLctgenLike}) {
    Decoder d(tiny(v));
    d->eval();
    auto ss = samples(6, 3);
    std::sort(ss.begin(), ss.end(), [](const auto& a, const auto& b) { return a.num_vehicles < b.num_vehicles; });
    ASSERT_LT(ss.front().num_vehicles, ss.back().num_vehicles);
    // Also more segments: cut the small one's map.
    tensor::WindowSample& small = ss.front();
    test::cut_map(small, 20);
    const tensor::Batch alone = batch_of({&small});
    const tensor::Batch padded = batch_of({&small, &ss.back()});
    ASSERT_GT(padded.input.segments.size(1), alone.input.segments.size(1));
    ASSERT_GT(padded.input.vehicle_code.size(1), alone.input.vehicle_code.size(1));
    const DecoderOutput a = d(alone.input), p = d(padded.input);
    const int64_t n = small.num_vehicles, s = small.num_segments;
    auto first = [&](const Tensor& t) { return t[0].narrow(0, 0, n); };
    EXPECT_TRUE(torch::allclose(first(a.future), first(p.future), 1e-4, 1e-5)) << to_string(v);
    EXPECT_TRUE(torch::allclose(first(a.position), first(p.position), 1e-4, 1e-5)) << to_string(v);
    EXPECT_TRUE(torch::allclose(first(a.speed), first(p.speed), 1e-4, 1e-5)) << to_string(v);
    EXPECT_TRUE(torch::allclose(a.segment_logits[0].narrow(0, 0, n).narrow(1, 0, s),
                                p.segment_logits[0].narrow(0, 0, n).narrow(1, 0, s), 1e-4, 1e-5))
        << to_string(v);
    // Padded segments get no probability.
    EXPECT_TRUE(std::isinf(p.segment_logits[0][0][s].item<float>()));
  }
}

// Vehicle i's future comes from the head of its own type: perturbing another type's head leaves
// it unchanged, perturbing its own head changes it.
TEST(Decoder, EachVehiclesTypeSelectsItsHead) {
  torch::manual_seed(1);
  Decoder d(tiny());
  d->eval();
  const auto ss = samples(1, 5);
  tensor::Batch b = batch_of({&ss[0]});
  const int64_t n = ss[0].num_vehicles;
  ASSERT_GE(n, 3);
  // Give the rows types 0, 1, 2, ... (input codes carry them too).
  for (int64_t i = 0; i < n; ++i) {
    b.input.type[0][i] = i % 6;
    b.input.vehicle_code[0][i][9] = static_cast<float>(i % 6);
  }
  const Tensor before = d(b.input).future.clone();
  auto heads = d->named_children();
  std::shared_ptr<torch::nn::Module> traj;
  for (const auto& c : d->named_children()) {
    if (c.key() == "trajectory_heads") traj = c.value();
  }
  ASSERT_TRUE(traj);
  const auto typed_heads = traj->children();
  ASSERT_EQ(typed_heads.size(), 6u);
  {
    torch::NoGradGuard ng;
    for (auto& p : typed_heads[2]->parameters()) p.add_(0.5);  // the head of type 2 (row 2)
  }
  const Tensor after = d(b.input).future;
  for (int64_t i = 0; i < n; ++i) {
    const bool same = torch::allclose(before[0][i], after[0][i]);
    EXPECT_EQ(same, i % 6 != 2) << "row " << i << " of type " << i % 6;
  }
}

TEST(Decoder, VariantsDifferInTheirBranches) {
  Decoder full(tiny(Variant::kFull)), no_i(tiny(Variant::kNoInteraction)), lct(tiny(Variant::kLctgenLike));
  EXPECT_GT(parameter_count(*full), parameter_count(*no_i));
  const auto ss = samples(2, 9);
  const tensor::Batch b = batch_of({&ss[0], &ss[1]});
  lct->eval();
  const DecoderOutput o = lct(b.input);
  EXPECT_EQ(o.modes.size(2), 6);
  EXPECT_EQ(o.mode_logits.size(-1), 6);
  // lctgen_like ignores the trajectory type input.
  tensor::Batch b2 = b;
  b2.input.vehicle_code = b.input.vehicle_code.clone();
  b2.input.vehicle_code.select(-1, 9).fill_(3);
  b2.input.type = torch::full_like(b.input.type, 3);
  EXPECT_TRUE(torch::allclose(o.future, lct(b2.input).future));
  // full does not.
  full->eval();
  EXPECT_FALSE(torch::allclose(full(b.input).future, full(b2.input).future));
}

TEST(Mixture, OneComponentMatchesTheClosedForm) {
  // mu (1, -2), sigma (0.5, 2), rho 0.3 (raw atanh(0.3)).
  const double rho = 0.3;
  Tensor p =
      torch::tensor({0.0, 1.0, -2.0, std::atanh(rho), std::log(0.5), std::log(2.0)}, torch::kFloat64).view({1, 6});
  const Tensor x = torch::tensor({1.4, -1.0}, torch::kFloat64);
  const double z1 = 0.4 / 0.5, z2 = 1.0 / 2.0;
  const double expect = -std::log(2 * M_PI * 0.5 * 2.0 * std::sqrt(1 - rho * rho)) -
                        (z1 * z1 - 2 * rho * z1 * z2 + z2 * z2) / (2 * (1 - rho * rho));
  EXPECT_NEAR(gmm2d_log_prob(p, x).item<double>(), expect, 1e-9);
  Tensor q = torch::tensor({0.0, 0.5, std::log(0.2)}, torch::kFloat64).view({1, 3});
  const double z = (0.8 - 0.5) / 0.2;
  EXPECT_NEAR(gmm1d_log_prob(q, torch::tensor(0.8, torch::kFloat64)).item<double>(),
              -0.5 * std::log(2 * M_PI) - std::log(0.2) - 0.5 * z * z, 1e-9);
}

TEST(Mixture, TwoComponentsMixByTheirWeights) {
  // Equal weights, far apart: density at each mean is half the single-component density.
  Tensor p =
      torch::tensor({0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 0.0}, torch::kFloat64).view({2, 6});
  const double single = -std::log(2 * M_PI);
  EXPECT_NEAR(gmm2d_log_prob(p, torch::tensor({0.0, 0.0}, torch::kFloat64)).item<double>(), single - std::log(2.0),
              1e-9);
  EXPECT_NEAR(gmm2d_mode(p.unsqueeze(0)).squeeze(0)[0].item<double>(), 0.0, 1e-12);
}

TEST(Mixture, SamplesHaveTheComponentsMoments) {
  torch::Generator gen = at::detail::createCPUGenerator(42);
  const double rho = -0.6;
  Tensor p = torch::tensor({0.0f, 3.0f, -1.0f, static_cast<float>(std::atanh(rho)), std::log(2.0f), std::log(0.5f)})
                 .view({1, 1, 6});
  p = p.expand({20000, 1, 6}).contiguous();
  const Tensor s = gmm2d_sample(p, gen);  // [20000, 2]
  EXPECT_NEAR(s.select(-1, 0).mean().item<double>(), 3.0, 0.05);
  EXPECT_NEAR(s.select(-1, 1).mean().item<double>(), -1.0, 0.02);
  EXPECT_NEAR(s.select(-1, 0).std().item<double>(), 2.0, 0.05);
  EXPECT_NEAR(s.select(-1, 1).std().item<double>(), 0.5, 0.02);
  const Tensor c = ((s.select(-1, 0) - 3.0) * (s.select(-1, 1) + 1.0)).mean() / (2.0 * 0.5);
  EXPECT_NEAR(c.item<double>(), rho, 0.03);
}

TEST(Loss, RelativeDistanceTermHasAGradientThroughBothTrajectories) {
  const auto ss = samples(2, 11);
  const tensor::Batch b = batch_of({&ss[0], &ss[1]});
  Tensor pred = (b.target.future + 0.3 * torch::randn_like(b.target.future)).requires_grad_(true);
  const Tensor l =
      relative_distance_loss(pred, b.target.future, b.target.pose0, b.target.future_mask, b.input.vehicle_mask);
  EXPECT_GT(l.item<double>(), 0.0);
  l.backward();
  const Tensor g = pred.grad();
  const int64_t F = g.size(2);
  EXPECT_GT(g.select(2, F - 1).narrow(-1, 0, 2)[0][0].abs().sum().item<double>(), 0.0) << "no gradient to the ego";
  EXPECT_GT(g.select(2, F - 1).narrow(-1, 0, 2)[0][1].abs().sum().item<double>(), 0.0) << "no gradient to vehicle 1";
  // Exact truth gives zero.
  EXPECT_NEAR(relative_distance_loss(b.target.future, b.target.future, b.target.pose0, b.target.future_mask,
                                     b.input.vehicle_mask)
                  .item<double>(),
              0.0, 1e-9);
  // ... and the term reaches the decoder's trajectory heads.
  Decoder d(tiny());
  const DecoderOutput o = d(b.input);
  const LossTerms lt = compute_loss(o, b.input, b.target, LossWeights{}, Variant::kFull);
  lt.terms.at("relative_distance").backward();
  double head_grad = 0;
  for (const auto& c : d->named_parameters()) {
    if (c.key().rfind("trajectory_heads", 0) == 0 && c.value().grad().defined())
      head_grad += c.value().grad().abs().sum().item<double>();
  }
  EXPECT_GT(head_grad, 0.0);
}

TEST(Loss, TrajectoryTermUsesTheTrueTypesHead) {
  torch::manual_seed(2);
  Decoder d(tiny());
  const auto ss = samples(1, 13);
  const tensor::Batch b = batch_of({&ss[0]});
  const DecoderOutput o = d(b.input);
  compute_loss(o, b.input, b.target, LossWeights{}, Variant::kFull).terms.at("trajectory").backward();
  std::set<int64_t> types;
  for (int i = 0; i < ss[0].num_vehicles; ++i) types.insert(ss[0].type[i]);
  std::shared_ptr<torch::nn::Module> traj;
  for (const auto& c : d->named_children()) {
    if (c.key() == "trajectory_heads") traj = c.value();
  }
  const auto heads = traj->children();
  for (int r = 0; r < 6; ++r) {
    double g = 0;
    for (auto& p : heads[r]->parameters()) {
      if (p.grad().defined()) g += p.grad().abs().sum().item<double>();
    }
    EXPECT_EQ(g > 0, types.count(r) > 0) << "head " << r;
  }
}

TEST(Generate, DecodesOntoThePredictedSegment) {
  torch::manual_seed(3);
  Decoder d(tiny());
  d->eval();
  const auto ss = samples(1, 17);
  const tensor::Batch b = batch_of({&ss[0]});
  DecoderOutput o = d(b.input);
  // Force segment 0 and a zero in-segment offset, zero relative heading.
  o.segment_logits = torch::full_like(o.segment_logits, -10.0);
  o.segment_logits.select(-1, 0).fill_(10.0);
  o.position = torch::zeros_like(o.position);
  o.heading = torch::zeros_like(o.heading);
  const DecodedAgents a = decode_agents(o, b.input);
  const auto& s = ss[0];
  const float mx = 0.5f * (s.segments[0] + s.segments[2]), my = 0.5f * (s.segments[1] + s.segments[3]);
  EXPECT_NEAR(a.position[0][0][0][0].item<float>(), mx, 1e-4);
  EXPECT_NEAR(a.position[0][0][0][1].item<float>(), my, 1e-4);
  EXPECT_NEAR(a.heading[0][0][0].item<float>(),
              std::atan2(s.segments[3] - s.segments[1], s.segments[2] - s.segments[0]), 1e-5);
  EXPECT_EQ(a.position.size(2), 50);
}

// A hand-made input: four segments (ego frame, m) and three rows.
//   0: (-2, 0) -> (3, 0)    at the ego, heading +x         (the ego's segment)
//   1: (18, 0) -> (23, 0)   front, 15-30 m, parallel same
//   2: (23, 3.5) -> (18, 3.5) front, 15-30 m, parallel opposite
//   3: (-20, -3.5) -> (-15, -3.5) back, 15-30 m, parallel same
tensor::DecoderInput four_segments(const std::vector<std::array<float, 3>>& rows) {
  tensor::DecoderInput in;
  in.range_m = 50.0;
  const float segs[4][4] = {{-2, 0, 3, 0}, {18, 0, 23, 0}, {23, 3.5, 18, 3.5}, {-20, -3.5, -15, -3.5}};
  in.segments = torch::zeros({1, 5, 4});
  for (int k = 0; k < 4; ++k) {
    for (int j = 0; j < 4; ++j) in.segments[0][k][j] = segs[k][j] / 50.0f;
  }
  in.segment_mask = torch::zeros({1, 5}, torch::kBool);
  in.segment_mask[0].narrow(0, 0, 4).fill_(true);  // segment 4 is padding
  const int64_t n = static_cast<int64_t>(rows.size());
  in.vehicle_code = torch::full({1, n, codes::kVehicleCodeLength}, -1.0f);
  for (int64_t i = 0; i < n; ++i) {
    for (int j = 0; j < 3; ++j) in.vehicle_code[0][i][j] = rows[static_cast<size_t>(i)][static_cast<size_t>(j)];
  }
  in.vehicle_mask = torch::ones({1, n}, torch::kBool);
  return in;
}

std::vector<int> allowed_of(const Tensor& mask, int64_t row) {
  std::vector<int> out;
  for (int64_t k = 0; k < mask.size(2); ++k) {
    if (mask[0][row][k].item<bool>()) out.push_back(static_cast<int>(k));
  }
  return out;
}

TEST(Generate, CodeConsistentStartSegmentsFollowRegionDistanceAndDirection) {
  const codes::CodeOptions co;
  // Rows: the ego; front / bin 1 / parallel same; front / bin 1 / opposite; back / bin 1 / same;
  // front-right / bin 3 (no such segment: relaxed to the region, then to every real segment).
  const tensor::DecoderInput in = four_segments({{-1, 0, 0}, {0, 1, 0}, {0, 1, 1}, {3, 1, 0}, {1, 3, 0}});
  const Tensor m = code_consistent_segments(in, co);
  ASSERT_EQ(m.sizes(), (std::vector<int64_t>{1, 5, 5}));
  EXPECT_EQ(allowed_of(m, 0), (std::vector<int>{0}));
  EXPECT_EQ(allowed_of(m, 1), (std::vector<int>{1}));
  EXPECT_EQ(allowed_of(m, 2), (std::vector<int>{2}));
  EXPECT_EQ(allowed_of(m, 3), (std::vector<int>{3}));
  EXPECT_EQ(allowed_of(m, 4), (std::vector<int>{0, 1, 2, 3})) << "no segment front-right: every real one";
  // Masked like decode_agents masks them, the logits pick the allowed segment even when they
  // prefer another.
  Tensor logits = torch::zeros({1, 5, 5});
  logits.select(-1, 3).fill_(10.0);  // the network would put everyone on segment 3
  const Tensor chosen = logits.masked_fill(m.logical_not(), -1e9).argmax(-1);
  EXPECT_EQ(chosen[0][1].item<int64_t>(), 1);
  EXPECT_EQ(chosen[0][2].item<int64_t>(), 2);
  EXPECT_EQ(chosen[0][3].item<int64_t>(), 3);
}

TEST(Generate, TwoVehiclesDoNotStartInOnePlace) {
  // Segments 1 and 4 are both front / 15-30 m / parallel same, 7 m apart on one lane. The logits
  // of both rows prefer segment 1: the first row takes it, the second the next best free one.
  tensor::DecoderInput in = four_segments({{-1, 0, 0}, {0, 1, 0}, {0, 1, 0}});
  in.segments[0][4][0] = 25.0f / 50.0f;
  in.segments[0][4][2] = 30.0f / 50.0f;
  in.segment_mask[0][4] = true;
  const Tensor allowed = code_consistent_segments(in, codes::CodeOptions{});
  EXPECT_EQ(allowed_of(allowed, 1), (std::vector<int>{1, 4}));
  Tensor logits = torch::zeros({1, 3, 5});
  logits.select(-1, 1).fill_(5.0);
  logits.select(-1, 0).fill_(9.0);  // the ego's own segment is the best of all for everyone
  const Tensor masked = logits.masked_fill(allowed.logical_not(), -std::numeric_limits<float>::infinity());
  const Tensor c = exclusive_start_segments(masked, in, false, at::detail::createCPUGenerator(1));
  EXPECT_EQ(c[0][0].item<int64_t>(), 0);
  EXPECT_EQ(c[0][1].item<int64_t>(), 1);
  EXPECT_EQ(c[0][2].item<int64_t>(), 4) << "segment 1 is held by row 1";
  // When the only allowed segment is held, the row falls back to it.
  Tensor only1 = masked.clone();
  only1[0][2][4] = -std::numeric_limits<float>::infinity();
  EXPECT_EQ(exclusive_start_segments(only1, in, false, at::detail::createCPUGenerator(1))[0][2].item<int64_t>(), 1);
  // Sampling respects the same holds.
  for (uint64_t seed = 0; seed < 5; ++seed) {
    const Tensor d = exclusive_start_segments(masked, in, true, at::detail::createCPUGenerator(seed));
    EXPECT_NE(d[0][1].item<int64_t>(), d[0][2].item<int64_t>()) << "seed " << seed;
  }
}

TEST(Generate, ConstrainedDecodingPlacesEachRowInItsBin) {
  torch::manual_seed(5);
  Decoder d(tiny());
  d->eval();
  const auto ss = samples(3, 29);
  std::vector<const tensor::WindowSample*> ptrs;
  for (const auto& s : ss) ptrs.push_back(&s);
  const tensor::Batch b = batch_of(ptrs);
  const DecoderOutput o = d(b.input);
  const codes::CodeOptions co;
  DecodeOptions opt;
  opt.constrain_start = &co;
  const DecodedAgents a = decode_agents(o, b.input, opt);
  const Tensor m = code_consistent_segments(b.input, co);
  int64_t rows = 0;
  for (int64_t bi = 0; bi < a.segment.size(0); ++bi) {
    for (int64_t i = 0; i < a.segment.size(1); ++i) {
      if (!b.input.vehicle_mask[bi][i].item<bool>()) continue;
      EXPECT_TRUE(m[bi][i][a.segment[bi][i].item<int64_t>()].item<bool>()) << bi << "," << i;
      rows += 1;
    }
  }
  EXPECT_GT(rows, 3);
}

}  // namespace
}  // namespace itraj::model
