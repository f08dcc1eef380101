// Gaussian mixtures written by hand (LibTorch 1.13 has no torch::distributions).
//
// 2-D: params [..., K, 6] = logit, mu1, mu2, rho_raw, log_sigma1, log_sigma2 with rho = tanh(rho_raw)
// (clamped to +-0.999) and log sigma clamped to [kMinLogSigma, kMaxLogSigma]; x [..., 2].
//   log N = -log(2 pi s1 s2 sqrt(1 - rho^2)) - (z1^2 - 2 rho z1 z2 + z2^2) / (2 (1 - rho^2)),
//   z = (x - mu) / s; log p = logsumexp_k(log_softmax(logit)_k + log N_k).
// 1-D: params [..., K, 3] = logit, mu, log_sigma; x [...].
#pragma once

#include <torch/torch.h>

namespace itraj::model {

inline constexpr double kMinLogSigma = -7.0;
inline constexpr double kMaxLogSigma = 5.0;

[[nodiscard]] torch::Tensor gmm2d_log_prob(const torch::Tensor& params, const torch::Tensor& x);
[[nodiscard]] torch::Tensor gmm1d_log_prob(const torch::Tensor& params, const torch::Tensor& x);
/// Mean of the most probable component: [..., 2] / [...].
[[nodiscard]] torch::Tensor gmm2d_mode(const torch::Tensor& params);
[[nodiscard]] torch::Tensor gmm1d_mode(const torch::Tensor& params);
/// One draw per mixture: a component k ~ softmax(logit), then mu_k + L_k eps with
/// L = [[s1, 0], [rho s2, s2 sqrt(1 - rho^2)]].
[[nodiscard]] torch::Tensor gmm2d_sample(const torch::Tensor& params, torch::Generator gen);
[[nodiscard]] torch::Tensor gmm1d_sample(const torch::Tensor& params, torch::Generator gen);

}  // namespace itraj::model
