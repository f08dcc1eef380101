// The decoder (model/decoder.h).
#include "interacttraj/model/decoder.h"

#include <torch/autograd.h>

#include <array>
#include <cmath>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/core/error.h"
#include "interacttraj/model/attention.h"
#include "interacttraj/model/batched_matmul.h"

namespace itraj::model {

namespace nn = torch::nn;
using torch::Tensor;

Variant parse_variant(const std::string& name) {
  if (name == "full") return Variant::kFull;
  if (name == "no_interaction") return Variant::kNoInteraction;
  if (name == "lctgen_like") return Variant::kLctgenLike;
  ITRAJ_FAIL("model.variant: expected one of full, no_interaction, lctgen_like, found '%s'", name.c_str());
}

const char* to_string(Variant v) {
  switch (v) {
    case Variant::kFull:
      return "full";
    case Variant::kNoInteraction:
      return "no_interaction";
    case Variant::kLctgenLike:
      return "lctgen_like";
  }
  return "?";
}

void DecoderOptions::validate() const {
  ITRAJ_CHECK(d_model > 0 && num_heads > 0 && d_model % num_heads == 0,
              "model: d_model (%lld) must be a positive multiple of num_heads (%lld)", static_cast<long long>(d_model),
              static_cast<long long>(num_heads));
  ITRAJ_CHECK(fusion_heads > 0 && d_model % fusion_heads == 0,
              "model: d_model (%lld) must be a multiple of fusion_heads (%lld)", static_cast<long long>(d_model),
              static_cast<long long>(fusion_heads));
  ITRAJ_CHECK(2 * map_dim == d_model, "model: 2 * map_dim (%lld) must equal d_model (%lld)",
              static_cast<long long>(2 * map_dim), static_cast<long long>(d_model));
  ITRAJ_CHECK(mcg_layers >= 1 && num_layers >= 1 && ffn_dim > 0 && head_hidden >= 2,
              "model: mcg_layers, num_layers >= 1, ffn_dim > 0 and head_hidden >= 2 are required");
  ITRAJ_CHECK(pe_dim > 0 && pe_dim % 2 == 0, "model: pe_dim must be even and > 0, found %lld",
              static_cast<long long>(pe_dim));
  ITRAJ_CHECK(dropout >= 0 && dropout < 1, "model: dropout must be in [0, 1), found %g", dropout);
  ITRAJ_CHECK(gmm_components >= 1 && lctgen_modes >= 1, "model: gmm_components and lctgen_modes must be >= 1");
  ITRAJ_CHECK(max_vehicles >= 1 && future_steps >= 1, "model: max_vehicles and future_steps must be >= 1");
}

Tensor code_position_encoding(const Tensor& codes, int64_t features) {
  const auto opts = codes.options().dtype(torch::kFloat32);
  const Tensor k = torch::arange(features, opts);
  const Tensor dim_t = torch::pow(10000.0, 2.0 * torch::floor(k / 2.0) / static_cast<double>(features));
  const Tensor y = codes.to(torch::kFloat32).unsqueeze(-1) * (2.0 * M_PI) / dim_t;  // [..., C, F]
  const Tensor even = torch::remainder(torch::arange(features, codes.options().dtype(torch::kInt64)), 2) == 0;
  const Tensor pe = torch::where(even, torch::sin(y), torch::cos(y));
  auto sizes = codes.sizes().vec();
  sizes.back() *= features;
  return pe.reshape(sizes);
}

MlpImpl::MlpImpl(std::vector<int64_t> widths) {
  ITRAJ_ASSERT(widths.size() >= 2);
  for (size_t i = 0; i + 1 < widths.size(); ++i) {
    layers_->push_back(nn::Linear(widths[i], widths[i + 1]));
    if (i + 2 < widths.size()) {
      layers_->push_back(nn::LayerNorm(nn::LayerNormOptions({widths[i + 1]})));
      layers_->push_back(nn::ReLU());
    }
  }
  register_module("layers", layers_);
}

Tensor MlpImpl::forward(Tensor x) { return mlp_forward(*layers_, std::move(x)); }

const nn::LinearImpl& MlpImpl::first_linear() const { return *layers_->ptr(0)->as<nn::LinearImpl>(); }

Tensor MlpImpl::forward_after_first(Tensor h) { return mlp_forward(*layers_, std::move(h), 1); }

namespace {
// amax over dim 1 of where(invalid, -inf, h), with amax's gradient: split evenly between the
// entries equal to the maximum, none to the invalid ones. ATen's amax backward counts the ties
// in int64 (a conversion of the whole [B, S, C] mask and an int64 sum); here the count is a float
// sum of a float mask (exact: counts are small integers), the same values in fewer passes.
struct MaskedAmax : public torch::autograd::Function<MaskedAmax> {
  static Tensor forward(torch::autograd::AutogradContext* ctx, const Tensor& h, const Tensor& invalid) {
    const Tensor masked =
        torch::where(invalid, torch::full({}, -std::numeric_limits<float>::infinity(), h.options()), h);
    const Tensor c = masked.amax(1);
    ctx->save_for_backward({masked, c, invalid});
    return c;
  }
  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const Tensor &masked = saved[0], &c = saved[1], &invalid = saved[2];
    Tensor g = torch::empty_like(masked);
    torch::eq_out(g, masked, c.unsqueeze(1));  // 1 at the maxima, 0 elsewhere
    const Tensor count = g.sum(1, /*keepdim=*/true);
    g.mul_(grads[0].unsqueeze(1) / count);
    g.masked_fill_(invalid, 0.0);
    return {g, Tensor()};
  }
};
}  // namespace

MapEncoderImpl::MapEncoderImpl(int64_t map_dim, int64_t layers) {
  line_ = register_module("line", Mlp(std::vector<int64_t>{4, map_dim, 2 * map_dim, map_dim}));
  type_ = register_module("type", nn::Embedding(8, map_dim));
  signal_ = register_module("signal", nn::Embedding(4, map_dim));
  for (int64_t i = 0; i < layers; ++i) {
    blocks_->push_back(
        nn::Sequential(nn::Linear(map_dim, map_dim), nn::LayerNorm(nn::LayerNormOptions({map_dim})), nn::ReLU()));
  }
  register_module("blocks", blocks_);
}

Tensor MapEncoderImpl::forward(const tensor::DecoderInput& in) {
  const Tensor valid = in.segment_mask.unsqueeze(-1);  // [B, S, 1]
  const Tensor invalid = valid.logical_not();
  Tensor e = line_(in.segments) + type_(in.segment_type) + signal_(in.segment_signal);
  e = e * valid;
  Tensor context = torch::ones({e.size(0), e.size(2)}, e.options());
  Tensor mean_e, mean_c;
  int64_t i = 0;
  for (auto& block : *blocks_) {
    Tensor h =
        mlp_forward(*block->as<nn::SequentialImpl>(), i == 0 ? e : mean_e) * (i == 0 ? context : mean_c).unsqueeze(1);
    const Tensor c = MaskedAmax::apply(h, invalid);
    h = h * valid;
    if (i == 0) {
      mean_e = h;
      mean_c = c;
    } else {
      // (mean_e * i + h) / (i + 1) in two passes (each way) instead of three: add's alpha scales
      // mean_e, and the division runs in place on add's result (neither backward needs it).
      mean_e = torch::add(h, mean_e, static_cast<double>(i)).div_(static_cast<double>(i + 1));
      mean_c = (mean_c * static_cast<double>(i) + c) / static_cast<double>(i + 1);
    }
    ++i;
  }
  return torch::cat({mean_e, mean_c.unsqueeze(1).expand_as(mean_e)}, -1) * valid;
}

namespace {
nn::TransformerDecoder make_decoder(const DecoderOptions& o) {
  auto layer = nn::TransformerDecoderLayerOptions(o.d_model, o.num_heads)
                   .dim_feedforward(o.ffn_dim)
                   .dropout(o.dropout)
                   .activation(torch::kGELU);
  return nn::TransformerDecoder(nn::TransformerDecoderOptions(layer, o.num_layers));
}
}  // namespace

DecoderImpl::DecoderImpl(DecoderOptions options) : options_(options) {
  options_.validate();
  const DecoderOptions& o = options_;
  const bool lctgen = o.variant == Variant::kLctgenLike;
  const bool interactions = o.variant == Variant::kFull;
  const int64_t code_fields = lctgen ? codes::kVehicleCodeLength - 1 : codes::kVehicleCodeLength;
  const int64_t F = o.future_steps;
  map_ = register_module("map", MapEncoder(o.map_dim, o.mcg_layers));
  vehicle_embed_ =
      register_module("vehicle_embed", Mlp(std::vector<int64_t>{code_fields * o.pe_dim, o.d_model, o.d_model}));
  if (o.slot_query) slot_ = register_parameter("slot", torch::randn({o.max_vehicles, o.d_model}) * 0.02);
  vehicle_dec_ = register_module("vehicle_decoder", make_decoder(o));
  if (interactions) {
    interaction_embed_ = register_module(
        "interaction_embed", Mlp(std::vector<int64_t>{codes::kInteractionCodeLength * o.pe_dim, o.d_model, o.d_model}));
    interaction_dec_ = register_module("interaction_decoder", make_decoder(o));
    fusion_ = register_module(
        "fusion", nn::MultiheadAttention(nn::MultiheadAttentionOptions(o.d_model, o.fusion_heads).dropout(o.dropout)));
    fusion_norm_ = register_module("fusion_norm", nn::LayerNorm(nn::LayerNormOptions({o.d_model})));
  }
  const int64_t hh = o.head_hidden, K = o.gmm_components;
  seg_query_ = register_module("segment_query", Mlp(std::vector<int64_t>{o.d_model, hh, o.d_model}));
  seg_key_ = register_module("segment_key", Mlp(std::vector<int64_t>{o.d_model, hh, o.d_model}));
  pos_head_ = register_module("position_head", Mlp(std::vector<int64_t>{o.d_model, hh, K * 6}));
  box_head_ = register_module("box_head", Mlp(std::vector<int64_t>{o.d_model, hh, K * 6}));
  heading_head_ = register_module("heading_head", Mlp(std::vector<int64_t>{o.d_model, hh, K * 3}));
  speed_head_ = register_module("speed_head", Mlp(std::vector<int64_t>{o.d_model, hh, 1}));
  vel_heading_head_ = register_module("velocity_heading_head", Mlp(std::vector<int64_t>{o.d_model, hh, 1}));
  if (lctgen) {
    traj_heads_->push_back(Mlp(std::vector<int64_t>{o.d_model, hh, hh / 2, o.lctgen_modes * F * 5}));
    mode_head_ = register_module("mode_head", Mlp(std::vector<int64_t>{o.d_model, hh, o.lctgen_modes}));
  } else {
    for (int r = 0; r < codes::kNumTrajectoryTypes; ++r) {
      traj_heads_->push_back(Mlp(std::vector<int64_t>{o.d_model, hh, hh / 2, F * 5}));
    }
  }
  register_module("trajectory_heads", traj_heads_);
}

namespace {
// Raw head output [..., F, 5] -> positions and heading integrated over time, velocities as is.
Tensor integrate(const Tensor& raw) { return torch::cat({raw.narrow(-1, 0, 3).cumsum(-2), raw.narrow(-1, 3, 2)}, -1); }
}  // namespace

DecoderOutput DecoderImpl::forward(const tensor::DecoderInput& in) {
  const DecoderOptions& o = options_;
  const int64_t B = in.vehicle_code.size(0), N = in.vehicle_code.size(1), F = o.future_steps;
  ITRAJ_CHECK(N <= o.max_vehicles || !o.slot_query, "decoder: %lld vehicle rows, the model has %lld slots",
              static_cast<long long>(N), static_cast<long long>(o.max_vehicles));
  const Tensor memory = map_(in);  // [B, S, D]
  const Tensor seg_pad = in.segment_mask.logical_not();
  const Tensor veh_pad = in.vehicle_mask.logical_not();
  // The decoders run on the stock modules' parameters (model/attention.h). The padding
  // biases are built once per batch, and the keys / values of every cross-attention to the map
  // (both decoders, all layers) come from one product over the map tokens.
  const Tensor veh_bias = key_padding_bias(veh_pad, o.num_heads), seg_bias = key_padding_bias(seg_pad, o.num_heads);
  const bool interactions = o.variant == Variant::kFull;
  std::vector<const nn::MultiheadAttentionImpl*> cross = cross_attentions(*vehicle_dec_);
  if (interactions) {
    const auto more = cross_attentions(*interaction_dec_);
    cross.insert(cross.end(), more.begin(), more.end());
  }
  const std::vector<KeyValue> memory_kv = project_key_values(memory, cross);
  const auto layers = static_cast<std::ptrdiff_t>(o.num_layers);

  Tensor vcode = in.vehicle_code;
  if (o.variant == Variant::kLctgenLike) vcode = vcode.narrow(-1, 0, codes::kVehicleCodeLength - 1);
  Tensor ev = vehicle_embed_(code_position_encoding(vcode, o.pe_dim));
  if (o.slot_query) ev = ev + slot_.narrow(0, 0, N).unsqueeze(0);
  ev = decode(*vehicle_dec_, ev.transpose(0, 1), {memory_kv.begin(), memory_kv.begin() + layers}, veh_bias,
              seg_bias);  // [N, B, D]
  if (interactions) {
    Tensor ei = interaction_embed_(code_position_encoding(in.interaction_code, o.pe_dim));
    ei = decode(*interaction_dec_, ei.transpose(0, 1), {memory_kv.begin() + layers, memory_kv.end()}, veh_bias,
                seg_bias);
    const Tensor fused = attend(*fusion_, ev, project_key_values(ei.transpose(0, 1), {fusion_.get()})[0],
                                key_padding_bias(veh_pad, o.fusion_heads));
    ev = fusion_norm_(ev + fused);
  }
  const Tensor x = ev.transpose(0, 1).contiguous();  // [B, N, D]

  DecoderOutput out;
  // The six heads that read x start with a Linear from d_model: one product for all of them.
  const std::array<Mlp*, 6> heads = {&seg_query_,    &pos_head_,   &box_head_,
                                     &heading_head_, &speed_head_, &vel_heading_head_};
  std::vector<Tensor> head_w, head_b;
  std::vector<int64_t> head_width;
  for (const Mlp* h : heads) {
    head_w.push_back((*h)->first_linear().weight);
    head_b.push_back((*h)->first_linear().bias);
    head_width.push_back(head_w.back().size(0));
  }
  const std::vector<Tensor> hidden = linear(x, torch::cat(head_w), torch::cat(head_b)).split_with_sizes(head_width, -1);
  const Tensor q = seg_query_->forward_after_first(hidden[0]), k = seg_key_(memory);
  // (k q^T)^T rather than q k^T: the same products, but the gradient of the segment keys (the
  // map tokens' MLP, [B, S, D]) comes out of the backward contiguous, not transposed (a strided
  // copy of it in the MLP's backward otherwise). The scaling and the mask in place on the copy.
  out.segment_logits = batched_matmul(k, q.transpose(1, 2))
                           .transpose(1, 2)
                           .contiguous()
                           .div_(std::sqrt(static_cast<double>(o.d_model)))
                           .masked_fill_(seg_pad.unsqueeze(1), -std::numeric_limits<float>::infinity());
  const int64_t K = o.gmm_components;
  out.position = pos_head_->forward_after_first(hidden[1]).view({B, N, K, 6});
  out.box = box_head_->forward_after_first(hidden[2]).view({B, N, K, 6});
  out.heading = heading_head_->forward_after_first(hidden[3]).view({B, N, K, 3});
  out.speed = speed_head_->forward_after_first(hidden[4]).squeeze(-1);
  out.velocity_heading = vel_heading_head_->forward_after_first(hidden[5]).squeeze(-1);

  if (o.variant == Variant::kLctgenLike) {
    const int64_t M = o.lctgen_modes;
    out.modes = integrate((*traj_heads_)[0]->as<Mlp>()->forward(x).view({B, N, M, F, 5}));
    out.mode_logits = mode_head_(x);
    const Tensor best = out.mode_logits.argmax(-1);  // [B, N]
    out.future = out.modes.gather(2, best.view({B, N, 1, 1, 1}).expand({B, N, 1, F, 5})).squeeze(2);
  } else {
    const Tensor flat = x.view({B * N, o.d_model});
    const Tensor types = in.type.reshape({B * N});
    Tensor raw = torch::zeros({B * N, F * 5}, x.options());
    for (int64_t r = 0; r < codes::kNumTrajectoryTypes; ++r) {
      const Tensor idx = (types == r).nonzero().squeeze(1);
      if (idx.numel() == 0) continue;
      raw = raw.index_copy(0, idx, (*traj_heads_)[r]->as<Mlp>()->forward(flat.index_select(0, idx)));
    }
    out.future = integrate(raw.view({B, N, F, 5}));
  }
  return out;
}

int64_t parameter_count(torch::nn::Module& m) {
  int64_t n = 0;
  for (const auto& p : m.parameters()) {
    if (p.requires_grad()) n += p.numel();
  }
  return n;
}

}  // namespace itraj::model
