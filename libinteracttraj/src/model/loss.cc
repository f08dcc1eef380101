// The training loss (model/loss.h).
#include "interacttraj/model/loss.h"

#include <cmath>

#include "interacttraj/model/mixture.h"

namespace itraj::model {

using torch::Tensor;

Tensor wrap(const Tensor& a) { return torch::atan2(torch::sin(a), torch::cos(a)); }

namespace {
Tensor masked_mean(const Tensor& v, const Tensor& mask) {
  const Tensor m = mask.to(v.dtype());
  return (v * m).sum() / m.sum().clamp_min(1.0);
}

// The mean of v over mask, or (distributed) its sum over mask divided by the global count.
Tensor normalised(const Tensor& v, const Tensor& mask, const LossNormalisation* norm, int64_t which) {
  if (norm == nullptr) return masked_mean(v, mask);
  const Tensor m = mask.to(v.dtype());
  const Tensor denom = norm->denominators.select(0, which).to(v.options()).clamp_min(1.0);
  return (v * m).sum() * norm->scale / denom;
}

// The (vehicle, ego) pairs of the relative-distance term: [B, N] bool.
Tensor relative_distance_valid(const Tensor& future_mask, const Tensor& vehicle_mask) {
  const int64_t F = future_mask.size(2);
  Tensor valid = future_mask.select(2, F - 1).logical_and(vehicle_mask);
  valid = valid.logical_and(valid.narrow(1, 0, 1));  // the ego valid at the last step too
  valid = valid.clone();
  valid.select(1, 0).fill_(false);  // no ego-to-ego term
  return valid;
}

Tensor relative_distance_impl(const Tensor& pred_future, const Tensor& target_future, const Tensor& pose0,
                              const Tensor& future_mask, const Tensor& vehicle_mask, const LossNormalisation* norm) {
  const int64_t F = pred_future.size(2);
  const Tensor pred_last = to_ego_frame(pred_future.narrow(2, F - 1, 1), pose0).squeeze(2);  // [B, N, 2]
  const Tensor true_last = to_ego_frame(target_future.narrow(2, F - 1, 1), pose0).squeeze(2);
  const Tensor d_hat = pred_last - pred_last.narrow(1, 0, 1);
  const Tensor d = true_last - true_last.narrow(1, 0, 1);
  return normalised((d_hat - d).pow(2).sum(-1), relative_distance_valid(future_mask, vehicle_mask), norm, 2);
}
}  // namespace

Tensor to_ego_frame(const Tensor& future, const Tensor& pose0) {
  const Tensor c = torch::cos(pose0.select(-1, 2)).unsqueeze(-1), s = torch::sin(pose0.select(-1, 2)).unsqueeze(-1);
  const Tensor dx = future.select(-1, 0), dy = future.select(-1, 1);
  const Tensor x = pose0.select(-1, 0).unsqueeze(-1) + c * dx - s * dy;
  const Tensor y = pose0.select(-1, 1).unsqueeze(-1) + s * dx + c * dy;
  return torch::stack({x, y}, -1);
}

Tensor relative_distance_loss(const Tensor& pred_future, const Tensor& target_future, const Tensor& pose0,
                              const Tensor& future_mask, const Tensor& vehicle_mask) {
  return relative_distance_impl(pred_future, target_future, pose0, future_mask, vehicle_mask, nullptr);
}

Tensor loss_denominators(const tensor::DecoderInput& in, const tensor::Targets& t) {
  const Tensor valid = in.vehicle_mask;
  const Tensor steps = t.future_mask.logical_and(valid.unsqueeze(-1));
  const Tensor pairs = relative_distance_valid(t.future_mask, valid);
  return torch::stack({valid.sum(), steps.sum(), pairs.sum()}).to(torch::kFloat64).cpu();
}

LossTerms compute_loss(const DecoderOutput& out, const tensor::DecoderInput& in, const tensor::Targets& t,
                       const LossWeights& w, Variant variant, const LossNormalisation* norm) {
  LossTerms r;
  const Tensor valid = in.vehicle_mask;
  {
    const Tensor logits = out.segment_logits.index({valid});  // [V, S]
    const Tensor labels = t.start_segment.index({valid});
    if (norm == nullptr) {
      r.terms["start_segment"] = torch::nn::functional::cross_entropy(logits, labels);
    } else {
      const Tensor denom = norm->denominators.select(0, 0).to(logits.options()).clamp_min(1.0);
      r.terms["start_segment"] =
          torch::nn::functional::cross_entropy(
              logits, labels, torch::nn::functional::CrossEntropyFuncOptions().reduction(torch::kSum)) *
          norm->scale / denom;
    }
  }
  r.terms["position"] = -normalised(gmm2d_log_prob(out.position, t.position), valid, norm, 0);
  r.terms["box"] = -normalised(gmm2d_log_prob(out.box, t.box), valid, norm, 0);
  r.terms["heading"] = -normalised(gmm1d_log_prob(out.heading, t.heading), valid, norm, 0);
  r.terms["speed"] = normalised((out.speed - t.speed).pow(2), valid, norm, 0);
  r.terms["velocity_heading"] = normalised(wrap(out.velocity_heading - t.velocity_heading).abs(), valid, norm, 0);

  Tensor future = out.future;
  const Tensor step_mask = t.future_mask.logical_and(valid.unsqueeze(-1));  // [B, N, F]
  if (variant == Variant::kLctgenLike) {
    const int64_t B = future.size(0), N = future.size(1), F = future.size(2), M = out.modes.size(2);
    const Tensor steps = torch::arange(F, t.future_mask.options().dtype(torch::kInt64));
    const Tensor last = (t.future_mask.to(torch::kInt64) * steps).argmax(-1);  // [B, N]
    const Tensor tgt_end = t.future.gather(2, last.view({B, N, 1, 1}).expand({B, N, 1, 5})).squeeze(2);
    const Tensor mode_end =
        out.modes.gather(3, last.view({B, N, 1, 1, 1}).expand({B, N, M, 1, 5})).squeeze(3);  // [B, N, M, 5]
    const Tensor end_err = (mode_end.narrow(-1, 0, 2) - tgt_end.narrow(-1, 0, 2).unsqueeze(2)).pow(2).sum(-1);
    const Tensor winner = end_err.detach().argmin(-1);  // [B, N]
    future = out.modes.gather(2, winner.view({B, N, 1, 1, 1}).expand({B, N, 1, F, 5})).squeeze(2);
    const Tensor mode_logits = out.mode_logits.index({valid}), winners = winner.index({valid});
    if (norm == nullptr) {
      r.terms["mode_classification"] = torch::nn::functional::cross_entropy(mode_logits, winners);
    } else {
      const Tensor denom = norm->denominators.select(0, 0).to(mode_logits.options()).clamp_min(1.0);
      r.terms["mode_classification"] =
          torch::nn::functional::cross_entropy(
              mode_logits, winners, torch::nn::functional::CrossEntropyFuncOptions().reduction(torch::kSum)) *
          norm->scale / denom;
    }
  }
  r.terms["trajectory"] =
      normalised((future.narrow(-1, 0, 2) - t.future.narrow(-1, 0, 2)).pow(2).sum(-1), step_mask, norm, 1);
  r.terms["trajectory_heading"] =
      normalised(wrap(future.select(-1, 2) - t.future.select(-1, 2)).abs(), step_mask, norm, 1);
  r.terms["trajectory_velocity"] =
      normalised((future.narrow(-1, 3, 2) - t.future.narrow(-1, 3, 2)).pow(2).sum(-1), step_mask, norm, 1);
  r.terms["relative_distance"] = relative_distance_impl(future, t.future, t.pose0, t.future_mask, valid, norm);

  const std::map<std::string, double> weight = {{"start_segment", w.start_segment},
                                                {"position", w.position},
                                                {"box", w.box},
                                                {"heading", w.heading},
                                                {"speed", w.speed},
                                                {"velocity_heading", w.velocity_heading},
                                                {"trajectory", w.trajectory},
                                                {"trajectory_heading", w.trajectory_heading},
                                                {"trajectory_velocity", w.trajectory_velocity},
                                                {"relative_distance", w.relative_distance},
                                                {"mode_classification", w.mode_classification}};
  r.total = torch::zeros({}, out.speed.options());
  for (const auto& [name, term] : r.terms) r.total = r.total + weight.at(name) * term;
  return r;
}

}  // namespace itraj::model
