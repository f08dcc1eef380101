// The training loss (docs/model.md, "Losses"): every term averaged over real (unpadded) vehicles
// or valid future steps, weighted by LossWeights and summed.
//
//   start_segment       cross-entropy of the start segment over the window's real segments
//   position / box      negative log-likelihood under the 2-D mixtures
//   heading             negative log-likelihood under the 1-D mixture
//   speed               MSE (m/s)^2;  velocity_heading: L1 of the wrapped difference (rad)
//   trajectory          MSE of the agent-local positions (m^2, summed over x and y) over valid steps,
//                       from the head of the vehicle's TRUE type (no winner-take-all)
//   trajectory_heading  L1 of the wrapped agent-local heading difference
//   trajectory_velocity MSE of the agent-local velocity
//   relative_distance   paper Eq. 9: d_i = s_i^T - s_ego^T in the ego frame of step 0, with each
//                       predicted local trajectory placed at its true step-0 pose (teacher
//                       forcing), MSE over the non-ego vehicles valid at the last step together
//                       with the ego; gradients reach both trajectories
//   mode_classification lctgen_like only: CE of the winner-take-all mode (winner = least endpoint
//                       error at the last valid step); its trajectory terms use the winning mode
#pragma once

#include <torch/torch.h>

#include <map>
#include <string>

#include "interacttraj/model/decoder.h"
#include "interacttraj/tensor/batch.h"

namespace itraj::model {

struct LossWeights {
  double start_segment = 1.0, position = 1.0, heading = 1.0, box = 1.0, speed = 1.0, velocity_heading = 1.0;
  double trajectory = 1.0, trajectory_heading = 1.0, trajectory_velocity = 0.1, relative_distance = 1.0;
  double mode_classification = 0.1;
};

struct LossTerms {
  torch::Tensor total;                         ///< weighted sum (with gradient)
  std::map<std::string, torch::Tensor> terms;  ///< each unweighted term (with gradient)
};

/// The denominators of the loss terms of one batch, as float64 counts [3]:
///   [0] real vehicles                      start_segment, position, heading, box, speed,
///                                          velocity_heading, mode_classification
///   [1] valid future steps of real vehicles trajectory, trajectory_heading, trajectory_velocity
///   [2] non-ego vehicles valid at the last step together with the ego   relative_distance
/// They depend on the masks only, so they are known before the forward pass.
[[nodiscard]] torch::Tensor loss_denominators(const tensor::DecoderInput& in, const tensor::Targets& target);

/// Data-parallel training (train/distributed.h): every rank divides its sums by the counts of
/// the whole global batch and scales by the world size W, so that the mean over ranks of the
/// per-rank losses (and of their gradients) is the loss (gradient) of the concatenated batch,
/// whatever the vehicle counts of each rank's share.
struct LossNormalisation {
  torch::Tensor denominators;  ///< [3] loss_denominators summed over the ranks (a count of 0 counts as 1)
  double scale = 1.0;          ///< multiplies every term (the world size)
};

/// norm == nullptr: every term is the mean over this batch (one process).
[[nodiscard]] LossTerms compute_loss(const DecoderOutput& out, const tensor::DecoderInput& in,
                                     const tensor::Targets& target, const LossWeights& weights, Variant variant,
                                     const LossNormalisation* norm = nullptr);

/// The relative-distance term alone (exposed for its gradient test): pred_future and the target
/// future [B, N, F, 5], pose0 [B, N, 3], mask [B, N, F], vehicle_mask [B, N].
[[nodiscard]] torch::Tensor relative_distance_loss(const torch::Tensor& pred_future, const torch::Tensor& target_future,
                                                   const torch::Tensor& pose0, const torch::Tensor& future_mask,
                                                   const torch::Tensor& vehicle_mask);

/// Agent-local future [B, N, F, 5] placed at poses [B, N, 3] -> ego-frame positions [B, N, F, 2].
[[nodiscard]] torch::Tensor to_ego_frame(const torch::Tensor& future, const torch::Tensor& pose0);

/// Wraps angles to [-pi, pi) elementwise (differentiable almost everywhere).
[[nodiscard]] torch::Tensor wrap(const torch::Tensor& a);

}  // namespace itraj::model
