// Decoder outputs -> agents (model/generate.h).
#include "interacttraj/model/generate.h"

#include "interacttraj/model/loss.h"
#include "interacttraj/model/mixture.h"

namespace itraj::model {

using torch::Tensor;

DecodedAgents decode_agents(const DecoderOutput& out, const tensor::DecoderInput& in, const DecodeOptions& o,
                            c10::optional<torch::Generator> generator) {
  torch::NoGradGuard no_grad;
  DecodedAgents a;
  const int64_t B = out.segment_logits.size(0), N = out.segment_logits.size(1);
  torch::Generator gen = generator.has_value() ? *generator : at::detail::getDefaultCPUGenerator();
  if (o.sample) {
    const Tensor p = torch::softmax(out.segment_logits, -1).reshape({B * N, -1});
    a.segment = torch::multinomial(p, 1, true, gen).view({B, N});
  } else {
    a.segment = out.segment_logits.argmax(-1);
  }
  const Tensor pos = o.sample ? gmm2d_sample(out.position, gen) : gmm2d_mode(out.position);
  const Tensor rel_heading = o.sample ? gmm1d_sample(out.heading, gen) : gmm1d_mode(out.heading);
  a.box = (o.sample ? gmm2d_sample(out.box, gen) : gmm2d_mode(out.box)).clamp_min(o.min_box_m);
  const Tensor seg = in.segments.gather(1, a.segment.unsqueeze(-1).expand({B, N, 4})) * in.range_m;  // [B, N, 4]
  const Tensor p1 = seg.narrow(-1, 0, 2), p2 = seg.narrow(-1, 2, 2);
  const Tensor mid = (p1 + p2) * 0.5;
  const Tensor dir = p2 - p1;
  const Tensor phi = torch::atan2(dir.select(-1, 1), dir.select(-1, 0));
  const Tensor c = torch::cos(phi), s = torch::sin(phi);
  const Tensor x0 = mid.select(-1, 0) + c * pos.select(-1, 0) - s * pos.select(-1, 1);
  const Tensor y0 = mid.select(-1, 1) + s * pos.select(-1, 0) + c * pos.select(-1, 1);
  const Tensor h0 = wrap(phi + rel_heading);
  const Tensor pose0 = torch::stack({x0, y0, h0}, -1);  // [B, N, 3]
  const Tensor speed = out.speed.clamp_min(0.0);
  const Tensor vdir = h0 + out.velocity_heading;
  const Tensor v0 = torch::stack({speed * torch::cos(vdir), speed * torch::sin(vdir)}, -1);

  const Tensor fut = out.future;  // [B, N, F, 5]
  const Tensor fut_pos = to_ego_frame(fut, pose0);  // [B, N, F, 2]
  a.position = torch::cat({pose0.narrow(-1, 0, 2).unsqueeze(2), fut_pos}, 2);
  a.heading = torch::cat({h0.unsqueeze(2), wrap(h0.unsqueeze(2) + fut.select(-1, 2))}, 2);
  const Tensor ch = torch::cos(h0).unsqueeze(2), sh = torch::sin(h0).unsqueeze(2);
  const Tensor lvx = fut.select(-1, 3), lvy = fut.select(-1, 4);
  const Tensor vel = torch::stack({ch * lvx - sh * lvy, sh * lvx + ch * lvy}, -1);
  a.velocity = torch::cat({v0.unsqueeze(2), vel}, 2);
  return a;
}

ReconstructionErrors reconstruction_errors(const DecodedAgents& a, const tensor::DecoderInput& in,
                                           const tensor::Targets& t) {
  torch::NoGradGuard no_grad;
  const Tensor truth = torch::cat({t.pose0.narrow(-1, 0, 2).unsqueeze(2), to_ego_frame(t.future, t.pose0)}, 2);
  const Tensor mask = torch::cat({in.vehicle_mask.unsqueeze(-1), t.future_mask.logical_and(in.vehicle_mask.unsqueeze(-1))}, 2);
  const Tensor dist = (a.position - truth).pow(2).sum(-1).sqrt();  // [B, N, T]
  const Tensor m = mask.to(dist.dtype());
  ReconstructionErrors e;
  e.valid = in.vehicle_mask;
  e.ade = (dist * m).sum(-1) / m.sum(-1).clamp_min(1.0);
  const int64_t T = dist.size(2);
  const Tensor steps = torch::arange(T, mask.options().dtype(torch::kInt64));
  const Tensor last = (mask.to(torch::kInt64) * steps).argmax(-1);  // [B, N]
  e.fde = dist.gather(2, last.unsqueeze(-1)).squeeze(-1);
  return e;
}

}  // namespace itraj::model
