// Linear layers, attention and decoder stacks on the stock modules' parameters (model/attention.h).
#include "interacttraj/model/attention.h"

#include <cmath>
#include <limits>

#include "interacttraj/core/error.h"
#include "interacttraj/model/batched_matmul.h"
#include "interacttraj/model/dropout.h"

namespace itraj::model {

namespace nn = torch::nn;
using torch::Tensor;

Tensor linear(const Tensor& x, const Tensor& weight, const Tensor& bias) {
  if (x.dim() == 2) return bias.defined() ? torch::addmm(bias, x, weight.t()) : torch::mm(x, weight.t());
  auto sizes = x.sizes().vec();
  sizes.back() = weight.size(0);
  const Tensor flat = x.reshape({-1, x.size(-1)});
  return (bias.defined() ? torch::addmm(bias, flat, weight.t()) : torch::mm(flat, weight.t())).view(sizes);
}

Tensor linear(const Tensor& x, const nn::LinearImpl& layer) { return linear(x, layer.weight, layer.bias); }

Tensor mlp_forward(const nn::SequentialImpl& layers, Tensor x, size_t first) {
  bool normalised = false;  // x is a LayerNorm's output (ReLU may then run in place)
  const auto modules = layers.children();
  for (size_t i = first; i < modules.size(); ++i) {
    const auto& m = modules[i];
    if (const auto* l = m->as<nn::LinearImpl>()) {
      x = linear(x, *l);
      normalised = false;
    } else if (const auto* n = m->as<nn::LayerNormImpl>()) {
      x = torch::layer_norm(x, n->options.normalized_shape(), n->weight, n->bias, n->options.eps());
      normalised = true;
    } else if (m->as<nn::ReLUImpl>() != nullptr) {
      // LayerNorm's backward needs its input, not its output: ReLU may overwrite the output.
      x = normalised ? torch::relu_(x) : torch::relu(x);
      normalised = false;
    } else {
      ITRAJ_FAIL("mlp_forward: unexpected module %s", m->name().c_str());
    }
  }
  return x;
}

Tensor key_padding_bias(const Tensor& padding, int64_t heads) {
  if (!padding.defined()) return {};
  ITRAJ_CHECK(padding.dim() == 2, "key_padding_bias: expected a [B, S] mask, found %lld dimensions",
              static_cast<long long>(padding.dim()));
  const int64_t B = padding.size(0), S = padding.size(1);
  const Tensor bias = torch::zeros({B, 1, 1, S}, padding.options().dtype(torch::kFloat32))
                          .masked_fill_(padding.reshape({B, 1, 1, S}), -std::numeric_limits<float>::infinity());
  return bias.expand({B, heads, 1, S}).reshape({B * heads, 1, S});
}

namespace {

// Sequence-first [L, B, E] -> [B * heads, L, E / heads] (a view of x when x is contiguous).
Tensor split_heads(const Tensor& x, int64_t heads) {
  const int64_t L = x.size(0), B = x.size(1), E = x.size(2);
  return x.reshape({L, B * heads, E / heads}).transpose(0, 1);
}

// [B * heads, L, head_dim] -> sequence-first [L, B, heads * head_dim] (a copy).
Tensor merge_heads(const Tensor& x, int64_t heads) {
  const int64_t BH = x.size(0), L = x.size(1), hd = x.size(2);
  return x.transpose(0, 1).reshape({L, BH / heads, heads * hd});
}

void check_stock(const nn::MultiheadAttentionImpl& mha) {
  const auto& o = mha.options;
  ITRAJ_CHECK(mha._qkv_same_embed_dim && o.bias() && !o.add_bias_kv() && !o.add_zero_attn(),
              "attention: only the decoder's MultiheadAttention (one packed in-projection with bias, no bias_k / "
              "bias_v, no zero attention) is supported");
}

// softmax(q k^T / sqrt(head_dim) + bias) v, with the module's attention dropout, then out_proj.
// q, k, v: [B * H, L or S, head_dim]; q not yet scaled.
Tensor attention_core(const nn::MultiheadAttentionImpl& mha, const Tensor& q, const Tensor& k, const Tensor& v,
                      const Tensor& bias) {
  const int64_t H = mha.options.num_heads();
  // q is scaled before the product, as in the stock module: scaling the product instead (baddbmm's
  // alpha) would scale its gradients, the size of the scores, in the backward pass.
  const Tensor qs = q * (1.0 / std::sqrt(static_cast<double>(q.size(2))));
  Tensor w = batched_matmul(qs, k.transpose(1, 2), bias);
  w = torch::softmax(w, -1);
  w = apply_dropout(w, mha.options.dropout(), mha.is_training());
  return linear(merge_heads(batched_matmul(w, v), H), *mha.out_proj);
}

}  // namespace

std::vector<KeyValue> project_key_values(const Tensor& memory,
                                         const std::vector<const nn::MultiheadAttentionImpl*>& attentions) {
  // One product per attention, its keys and values together, computed feature-major per batch
  // item: kv[b] = W memory[b]^T + bias, [2E, S], with the rows of W (and of the bias) reordered
  // head by head, (k of head 0, v of head 0, k of head 1, ...). Then the keys of one (item, head)
  // are a contiguous [head_dim, S] block (k^T, as the scores' product takes it), its values the
  // next block (v^T, which the product with the attention weights reads transposed), and both are
  // views of kv with one batch stride over (item, head): no copy to split the heads, forward or
  // backward (the backward of unbind is one stack into kv's gradient). The reordering copies only
  // the [2E, E] weight. Not one product for all the attentions: at the paper size its output is
  // above glibc's mmap threshold, so it and its gradient are fresh pages on every step; not one
  // product for the keys and one for the values: twice the gradient sums into the memory
  // (docs/performance.md).
  std::vector<KeyValue> out;
  const int64_t B = memory.size(0), S = memory.size(1), E = memory.size(2);
  const Tensor memory_t = memory.transpose(1, 2);  // [B, E, S], a view
  for (const auto* a : attentions) {
    check_stock(*a);
    ITRAJ_CHECK(a->options.embed_dim() == E, "project_key_values: memory width %lld, attention width %lld",
                static_cast<long long>(E), static_cast<long long>(a->options.embed_dim()));
    const int64_t H = a->options.num_heads(), hd = E / H;
    const Tensor w = a->in_proj_weight.narrow(0, E, 2 * E).view({2, H, hd, E}).transpose(0, 1).reshape({2 * E, E});
    const Tensor bias = a->in_proj_bias.narrow(0, E, 2 * E).view({2, H, hd}).transpose(0, 1).reshape({1, 2 * E, 1});
    const Tensor kv = batched_matmul(w, memory_t, bias);                     // [B, 2E, S]
    const std::vector<Tensor> parts = kv.view({B * H, 2, hd, S}).unbind(1);  // k^T, v^T
    out.push_back({parts[0].transpose(1, 2), parts[1].transpose(1, 2)});
  }
  return out;
}

Tensor attend(const nn::MultiheadAttentionImpl& mha, const Tensor& query, const KeyValue& kv, const Tensor& bias) {
  check_stock(mha);
  const int64_t E = mha.options.embed_dim(), H = mha.options.num_heads();
  const Tensor q = linear(query, mha.in_proj_weight.narrow(0, 0, E), mha.in_proj_bias.narrow(0, 0, E));
  return attention_core(mha, split_heads(q, H), kv.k, kv.v, bias);
}

Tensor self_attend(const nn::MultiheadAttentionImpl& mha, const Tensor& x, const Tensor& bias) {
  check_stock(mha);
  const int64_t H = mha.options.num_heads();
  const std::vector<Tensor> qkv = linear(x, mha.in_proj_weight, mha.in_proj_bias).chunk(3, -1);
  return attention_core(mha, split_heads(qkv[0], H), split_heads(qkv[1], H), split_heads(qkv[2], H), bias);
}

std::vector<const nn::MultiheadAttentionImpl*> cross_attentions(const nn::TransformerDecoderImpl& decoder) {
  std::vector<const nn::MultiheadAttentionImpl*> out;
  for (const auto& m : *decoder.layers) out.push_back(m->as<nn::TransformerDecoderLayerImpl>()->multihead_attn.get());
  return out;
}

namespace {
Tensor norm(const nn::LayerNormImpl& n, const Tensor& x) {
  return torch::layer_norm(x, n.options.normalized_shape(), n.weight, n.bias, n.options.eps());
}
Tensor drop(const nn::DropoutImpl& d, const Tensor& x) { return apply_dropout(x, d.options.p(), d.is_training()); }
}  // namespace

Tensor decode(const nn::TransformerDecoderImpl& decoder, Tensor x, const std::vector<KeyValue>& memory_kv,
              const Tensor& self_bias, const Tensor& memory_bias) {
  ITRAJ_CHECK(decoder.norm.is_empty(), "decode: a TransformerDecoder with a final norm is not supported");
  ITRAJ_CHECK(memory_kv.size() == decoder.layers->size(), "decode: %zu key/value pairs for %zu layers",
              memory_kv.size(), decoder.layers->size());
  size_t i = 0;
  for (const auto& m : *decoder.layers) {
    const auto& l = *m->as<nn::TransformerDecoderLayerImpl>();
    // The stock layer's order (and so its dropout draws): self-attention, cross-attention, FFN.
    x = norm(*l.norm1, x + drop(*l.dropout1, self_attend(*l.self_attn, x, self_bias)));
    x = norm(*l.norm2, x + drop(*l.dropout2, attend(*l.multihead_attn, x, memory_kv[i++], memory_bias)));
    Tensor h = linear(x, *l.linear1);
    if (c10::get_if<torch::enumtype::kGELU>(&l.options.activation())) {
      h = torch::gelu(h);
    } else if (c10::get_if<torch::enumtype::kReLU>(&l.options.activation())) {
      h = torch::relu(h);
    } else {
      ITRAJ_FAIL("decode: only ReLU and GELU decoder layers are supported");
    }
    x = norm(*l.norm3, x + drop(*l.dropout3, linear(drop(*l.dropout, h), *l.linear2)));
  }
  return x;
}

}  // namespace itraj::model
