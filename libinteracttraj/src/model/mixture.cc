// Gaussian mixtures (model/mixture.h).
#include "interacttraj/model/mixture.h"

#include <cmath>

namespace itraj::model {

using torch::Tensor;

namespace {
Tensor log_sigma(const Tensor& t) { return t.clamp(kMinLogSigma, kMaxLogSigma); }
Tensor rho_of(const Tensor& raw) { return torch::tanh(raw).clamp(-0.999, 0.999); }
Tensor pick(const Tensor& params, const Tensor& k) {  // params [..., K, C], k [...] -> [..., C]
  auto idx_sizes = k.sizes().vec();
  idx_sizes.push_back(1);
  idx_sizes.push_back(params.size(-1));
  return params.gather(-2, k.unsqueeze(-1).unsqueeze(-1).expand(idx_sizes)).squeeze(-2);
}
Tensor draw_component(const Tensor& logits, torch::Generator gen) {
  const Tensor p = torch::softmax(logits, -1).reshape({-1, logits.size(-1)});
  return torch::multinomial(p, 1, /*replacement=*/true, gen).reshape(logits.sizes().slice(0, logits.dim() - 1));
}
}  // namespace

Tensor gmm2d_log_prob(const Tensor& params, const Tensor& x) {
  const Tensor logit = params.select(-1, 0);
  const Tensor mu1 = params.select(-1, 1), mu2 = params.select(-1, 2);
  const Tensor rho = rho_of(params.select(-1, 3));
  const Tensor ls1 = log_sigma(params.select(-1, 4)), ls2 = log_sigma(params.select(-1, 5));
  const Tensor z1 = (x.select(-1, 0).unsqueeze(-1) - mu1) * torch::exp(-ls1);
  const Tensor z2 = (x.select(-1, 1).unsqueeze(-1) - mu2) * torch::exp(-ls2);
  const Tensor one_m = 1.0 - rho * rho;
  const Tensor log_n = -std::log(2.0 * M_PI) - ls1 - ls2 - 0.5 * torch::log(one_m) -
                       (z1 * z1 - 2.0 * rho * z1 * z2 + z2 * z2) / (2.0 * one_m);
  return torch::logsumexp(torch::log_softmax(logit, -1) + log_n, -1);
}

Tensor gmm1d_log_prob(const Tensor& params, const Tensor& x) {
  const Tensor logit = params.select(-1, 0), mu = params.select(-1, 1), ls = log_sigma(params.select(-1, 2));
  const Tensor z = (x.unsqueeze(-1) - mu) * torch::exp(-ls);
  const Tensor log_n = -0.5 * std::log(2.0 * M_PI) - ls - 0.5 * z * z;
  return torch::logsumexp(torch::log_softmax(logit, -1) + log_n, -1);
}

Tensor gmm2d_mode(const Tensor& params) {
  const Tensor c = pick(params, params.select(-1, 0).argmax(-1));
  return c.narrow(-1, 1, 2);
}

Tensor gmm1d_mode(const Tensor& params) { return pick(params, params.select(-1, 0).argmax(-1)).select(-1, 1); }

Tensor gmm2d_sample(const Tensor& params, torch::Generator gen) {
  const Tensor c = pick(params, draw_component(params.select(-1, 0), gen));
  const Tensor rho = rho_of(c.select(-1, 3));
  const Tensor s1 = torch::exp(log_sigma(c.select(-1, 4))), s2 = torch::exp(log_sigma(c.select(-1, 5)));
  const Tensor e1 = torch::randn(s1.sizes(), gen, s1.options());
  const Tensor e2 = torch::randn(s1.sizes(), gen, s1.options());
  const Tensor x1 = c.select(-1, 1) + s1 * e1;
  const Tensor x2 = c.select(-1, 2) + rho * s2 * e1 + s2 * torch::sqrt(1.0 - rho * rho) * e2;
  return torch::stack({x1, x2}, -1);
}

Tensor gmm1d_sample(const Tensor& params, torch::Generator gen) {
  const Tensor c = pick(params, draw_component(params.select(-1, 0), gen));
  const Tensor e = torch::randn(c.select(-1, 1).sizes(), gen, c.options());
  return c.select(-1, 1) + torch::exp(log_sigma(c.select(-1, 2))) * e;
}

}  // namespace itraj::model
