// Samples -> padded tensors. Padding is to the batch's maximum segment and vehicle counts (not to
// fixed 384 / 32), with boolean masks (true = a real entry). Padded entries hold zeros (codes:
// codes::kPadding), so masked-out values are finite.
//
// Shapes (B = batch, S = max segments in the batch, N = max vehicles, F = future steps):
//   DecoderInput (what the decoder reads; generation builds it from codes + a map alone):
//     segments        [B, S, 4] float  x1, y1, x2, y2 divided by range_m (ego frame)
//     segment_type    [B, S]    int64  sample.h's lane type + 4 * junction
//     segment_signal  [B, S]    int64  0..3
//     segment_mask    [B, S]    bool
//     vehicle_code    [B, N, 10] float the raw integer codes
//     interaction_code[B, N, 10] float
//     vehicle_mask    [B, N]    bool
//     type            [B, N]    int64  0..5 (trajectory type; 1 on padding)
//   Targets (training only; units of sample.h):
//     start_segment [B, N] int64; position, box [B, N, 2]; heading, speed, velocity_heading [B, N];
//     pose0 [B, N, 3]; future [B, N, F, 5]; future_mask [B, N, F] bool.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "interacttraj/tensor/sample.h"

namespace itraj::tensor {

struct DecoderInput {
  torch::Tensor segments, segment_type, segment_signal, segment_mask;
  torch::Tensor vehicle_code, interaction_code, vehicle_mask, type;
  double range_m = 50.0;
  [[nodiscard]] int64_t batch_size() const { return segments.size(0); }
  [[nodiscard]] DecoderInput to(const torch::Device& device) const;
};

struct Targets {
  torch::Tensor start_segment, position, heading, speed, velocity_heading, box, pose0, future, future_mask;
  [[nodiscard]] Targets to(const torch::Device& device) const;
};

struct Batch {
  DecoderInput input;
  Targets target;
  std::vector<std::string> scenario_ids;  ///< [B]
  [[nodiscard]] int64_t size() const { return static_cast<int64_t>(scenario_ids.size()); }
};

/// Pads and stacks. Requires at least one sample, all with the same num_future.
[[nodiscard]] Batch collate(const std::vector<const WindowSample*>& samples, double range_m);

/// Only the DecoderInput part (targets may be absent from the samples, as for generation).
[[nodiscard]] DecoderInput collate_input(const std::vector<const WindowSample*>& samples, double range_m);

}  // namespace itraj::tensor
