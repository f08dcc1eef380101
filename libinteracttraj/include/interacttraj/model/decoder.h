// The code-to-trajectory decoder (paper Sec. 4.3, Fig. 3; docs/model.md) as torch::nn modules.
//
//   map      MCG encoder (MultiPath++ context gating, 5 blocks): segments -> E_M [B, S, D]
//   codes    E_V = MLP_V(PE(vehicle code, all 10 dims incl. the trajectory type)) (+ a learned
//            embedding per code row); E_I = MLP_I(PE(interaction code))            [B, N, D]
//   step 1   E_V' = Dec_V(E_V, E_M), E_I' = Dec_I(E_I, E_M): transformer decoders (self-attention
//            over the vehicles, cross-attention to the map, FFN), key-padding masks on both sides
//   step 2   E^_V = LN(E_V' + MHA(E_V', E_I', E_I'))   (masked; skipped without interactions)
//   heads    start segment (logits over segments), position / box (2-D Gaussian mixtures), heading
//            (1-D mixture), speed, velocity heading, and one trajectory MLP per trajectory type:
//            a vehicle's future comes from the head of its own type.
//
// Variants (DecoderOptions::variant): kFull; kNoInteraction (the paper's "w/o I": no interaction
// branch, no step 2); kLctgenLike (no interaction branch, no type input, one multi-modal head
// trained winner-take-all, as LCTGen).
//
// Frames and units: inputs as in tensor/batch.h (segments in ego frame / range_m). Outputs:
//   segment_logits [B, N, S]     -inf at padded segments
//   position       [B, N, K, 6]  per component: logit, mu_long, mu_lat (m, start segment frame),
//                                rho (raw, tanh applied by the mixture code), log sigma_long, log sigma_lat
//   box            [B, N, K, 6]  same layout for (length, width) in metres
//   heading        [B, N, K, 3]  logit, mu (rad, relative to the segment), log sigma
//   speed          [B, N]        m/s
//   velocity_heading [B, N]      rad, relative to the heading
//   future         [B, N, F, 5]  dx, dy (m), dheading (rad), vx, vy (m/s) in the vehicle's own
//                                frame at step 0 (the selected head: own type; lctgen_like: the
//                                most probable mode)
//   modes          [B, N, M, F, 5] and mode_logits [B, N, M]: lctgen_like only (undefined otherwise)
#pragma once

#include <torch/torch.h>

#include <string>

#include "interacttraj/tensor/batch.h"

namespace itraj::model {

enum class Variant { kFull, kNoInteraction, kLctgenLike };
[[nodiscard]] Variant parse_variant(const std::string& name);  ///< throws naming the known ones
[[nodiscard]] const char* to_string(Variant v);

struct DecoderOptions {
  Variant variant = Variant::kFull;
  int64_t d_model = 256;
  int64_t map_dim = 128;  ///< 2 * map_dim == d_model (MCG output concat with its context)
  int64_t mcg_layers = 5;
  int64_t num_layers = 2;
  int64_t num_heads = 4;
  int64_t fusion_heads = 8;
  int64_t ffn_dim = 1024;
  double dropout = 0.1;
  int64_t pe_dim = 32;
  int64_t head_hidden = 512;
  int64_t gmm_components = 5;
  int64_t lctgen_modes = 6;
  bool slot_query = true;
  int64_t max_vehicles = 32;  ///< rows of the learned slot embedding
  int64_t future_steps = 49;  ///< F = T - 1
  void validate() const;
};

struct DecoderOutput {
  torch::Tensor segment_logits, position, box, heading, speed, velocity_heading, future;
  torch::Tensor modes, mode_logits;
};

/// Sinusoidal encoding of each code value (UniAD's pos2posemb): for field j and k = 0..F-1,
/// y = x_j * 2 pi / 10000^(2 floor(k/2) / F), sin for even k and cos for odd k.
/// [..., C] -> [..., C * F].
[[nodiscard]] torch::Tensor code_position_encoding(const torch::Tensor& codes, int64_t features);

/// Linear -> LayerNorm -> ReLU between each pair of widths, a plain Linear at the end.
class MlpImpl : public torch::nn::Module {
 public:
  explicit MlpImpl(std::vector<int64_t> widths);
  torch::Tensor forward(torch::Tensor x);
  /// The first Linear, and the forward from the module after it: for one product shared by the
  /// first layers of several MLPs on the same input (the decoder's heads).
  [[nodiscard]] const torch::nn::LinearImpl& first_linear() const;
  torch::Tensor forward_after_first(torch::Tensor h);

 private:
  torch::nn::Sequential layers_;
};
TORCH_MODULE(Mlp);

/// The MCG map encoder: [B, S, 4] segments, types, signals, mask -> [B, S, 2 * map_dim].
class MapEncoderImpl : public torch::nn::Module {
 public:
  MapEncoderImpl(int64_t map_dim, int64_t layers);
  torch::Tensor forward(const tensor::DecoderInput& in);

 private:
  Mlp line_{nullptr};
  torch::nn::Embedding type_{nullptr}, signal_{nullptr};
  torch::nn::ModuleList blocks_;
};
TORCH_MODULE(MapEncoder);

class DecoderImpl : public torch::nn::Module {
 public:
  explicit DecoderImpl(DecoderOptions options);
  DecoderOutput forward(const tensor::DecoderInput& in);
  [[nodiscard]] const DecoderOptions& options() const { return options_; }

 private:
  DecoderOptions options_;
  MapEncoder map_{nullptr};
  Mlp vehicle_embed_{nullptr}, interaction_embed_{nullptr};
  torch::Tensor slot_;
  torch::nn::TransformerDecoder vehicle_dec_{nullptr}, interaction_dec_{nullptr};
  torch::nn::MultiheadAttention fusion_{nullptr};
  torch::nn::LayerNorm fusion_norm_{nullptr};
  Mlp seg_query_{nullptr}, seg_key_{nullptr}, pos_head_{nullptr}, box_head_{nullptr}, heading_head_{nullptr},
      speed_head_{nullptr}, vel_heading_head_{nullptr}, mode_head_{nullptr};
  torch::nn::ModuleList traj_heads_;
};
TORCH_MODULE(Decoder);

/// Trainable parameter count.
[[nodiscard]] int64_t parameter_count(torch::nn::Module& m);

}  // namespace itraj::model
