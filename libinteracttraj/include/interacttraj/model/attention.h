// The decoder's linear layers, multi-head attention and transformer decoder stacks, run on the
// parameters of the stock torch::nn modules (issue 9; docs/performance.md, "Decoder training step").
//
// The modules stay torch::nn::Linear, torch::nn::MultiheadAttention and torch::nn::TransformerDecoder:
// their parameter names ("weight", "bias", "in_proj_weight", "in_proj_bias", "out_proj.weight",
// "out_proj.bias", "layers.0.self_attn..."), shapes, registration order and initialisation are
// unchanged, so checkpoints and optimizer states load as before. Only the forward is our own, with
// the same mathematics and its dropout calls in the stock order; the masks come from
// model/dropout.h (counter-based, not ATen's Bernoulli draws), and under a StockDropoutScope they
// are the stock modules' own, which tests/model/attention_test.cc uses to check outputs and
// gradients against the stock forward in train mode. What it saves against the stock one:
//   - the bias is fused into the product (addmm on the input flattened to 2-D);
//   - no torch::equal on query / key / value per call (the caller says which attention it is);
//   - key padding becomes an additive 0 / -inf bias, built once per batch and added by baddbmm
//     (no masked_fill on the scores);
//   - the keys and values of the map memory come from the batch-first memory [B, S, E] (no
//     transposed copy of the memory for each attention), as one feature-major product per
//     attention whose head blocks are views (no copy to split the heads).
//
// Layout: queries and decoder targets sequence-first, [L, B, E], as the stock modules take them
// (so that every dropout mask is drawn over the same layout as theirs: the same seed gives the
// same masks); memories batch-first, [B, S, E]; key padding masks [B, S], true = padded (the
// stock modules' convention). A query whose keys are all padded gives NaN, as with the stock
// modules.
#pragma once

#include <torch/torch.h>

#include <vector>

namespace itraj::model {

/// y = x weight^T + bias over the last dimension (torch::nn::Linear's mathematics), as one addmm on
/// x flattened to [rows, in].
[[nodiscard]] torch::Tensor linear(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias);
[[nodiscard]] torch::Tensor linear(const torch::Tensor& x, const torch::nn::LinearImpl& layer);

/// Forward of a Sequential of Linear, LayerNorm and ReLU modules (the decoder's MLPs) with linear()
/// above and ReLU in place on the LayerNorm output, from module `first` on (0: the whole MLP).
[[nodiscard]] torch::Tensor mlp_forward(const torch::nn::SequentialImpl& layers, torch::Tensor x, size_t first = 0);

/// Key padding mask [B, S] (true = padded) -> the additive attention bias [B * heads, 1, S]: 0 at
/// valid keys, -inf at padded ones. Undefined in, undefined out.
[[nodiscard]] torch::Tensor key_padding_bias(const torch::Tensor& padding, int64_t heads);

/// The keys and values of one attention, split into heads: [B * heads, S, head_dim] each (views
/// of one feature-major product, so not contiguous: k^T and v^T are).
struct KeyValue {
  torch::Tensor k, v;
};

/// The keys and values of each attention in `attentions` over the same memory [B, S, E] (rows
/// E..2E and 2E..3E of each in_proj_weight / in_proj_bias).
[[nodiscard]] std::vector<KeyValue> project_key_values(
    const torch::Tensor& memory, const std::vector<const torch::nn::MultiheadAttentionImpl*>& attentions);

/// torch::nn::MultiheadAttention's forward (need_weights = false) with keys and values from
/// project_key_values(): query [L, B, E] -> [L, B, E]. bias: key_padding_bias() for the same
/// number of heads, or undefined. Attention dropout as the module is (train / eval).
[[nodiscard]] torch::Tensor attend(const torch::nn::MultiheadAttentionImpl& mha, const torch::Tensor& query,
                                   const KeyValue& kv, const torch::Tensor& bias);

/// Self-attention (query = key = value = x [L, B, E]) with `mha`'s parameters.
[[nodiscard]] torch::Tensor self_attend(const torch::nn::MultiheadAttentionImpl& mha, const torch::Tensor& x,
                                        const torch::Tensor& bias);

/// The cross-attentions of `decoder`'s layers, in layer order (for project_key_values()).
[[nodiscard]] std::vector<const torch::nn::MultiheadAttentionImpl*> cross_attentions(
    const torch::nn::TransformerDecoderImpl& decoder);

/// torch::nn::TransformerDecoder's forward (post-norm layers, ReLU or GELU, no final norm) on its
/// parameters: tgt [L, B, E] -> [L, B, E], memory keys / values as above. memory_kv: one KeyValue per layer, from
/// project_key_values(memory, cross_attentions(decoder)); self_bias / memory_bias: key_padding_bias()
/// of the tgt and memory key padding masks for the layers' head count (or undefined).
[[nodiscard]] torch::Tensor decode(const torch::nn::TransformerDecoderImpl& decoder, torch::Tensor tgt,
                                   const std::vector<KeyValue>& memory_kv, const torch::Tensor& self_bias,
                                   const torch::Tensor& memory_bias);

}  // namespace itraj::model
