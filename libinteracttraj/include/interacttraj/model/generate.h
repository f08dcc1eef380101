// Decoder outputs -> vehicles and trajectories in the ego frame of step 0 (paper Sec. 4.3,
// "post-processing"): each vehicle on its predicted start segment at its predicted in-segment
// position, heading, speed and box, its future from the head of its type.
//
// Mixtures are decoded by their mode (the most probable component's mean) unless `sample` is
// set, in which case one draw is taken with `generator` (docs/model.md says why modes are the
// default: reconstruction metrics and reproducible scenes).
#pragma once

#include <torch/torch.h>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/model/decoder.h"
#include "interacttraj/tensor/batch.h"

namespace itraj::model {

struct DecodeOptions {
  bool sample = false;
  double min_box_m = 0.5;  ///< boxes are clipped below at this length and width
  /// Code-consistent start segments (docs/model.md, "Generation"): when set, a vehicle's start
  /// segment is chosen only among the segments whose midpoint lies in the row's region and
  /// distance bin and whose direction class is the row's (the ego row: segments within
  /// lane_match_max_distance_m of the ego, parallel same), relaxing to region and distance, then
  /// to the region alone, when no segment qualifies; rows then take their segments in order, one
  /// vehicle to a place (exclusive_start_segments). The code book is the model's. Null: the
  /// paper's plain argmax (or draw) over all segments, as validation during training does.
  const codes::CodeOptions* constrain_start = nullptr;
};

/// The candidate mask of constrain_start: [B, N, S] bool (true = allowed), every row with at
/// least one allowed real segment when its window has one.
[[nodiscard]] torch::Tensor code_consistent_segments(const tensor::DecoderInput& in, const codes::CodeOptions& codes);

/// The start segments of constrain_start, [B, N] int64, from logits already masked to -inf
/// outside the allowed set ([B, N, S]): rows in order (the ego first, then Psi's order, nearest
/// first) each take their best allowed segment that no earlier row holds. A row holds its segment
/// and the segments of the same lane near it (midpoints under 5 m apart along it and under 1.5 m
/// across, headings within 30 degrees), so two vehicles do not start in one place. A row whose
/// allowed segments are all held falls back to all of them. With `sample`, each row draws from
/// what is left of its distribution (seeded by `generator`) instead of taking the argmax.
[[nodiscard]] torch::Tensor exclusive_start_segments(const torch::Tensor& masked_logits, const tensor::DecoderInput& in,
                                                     bool sample, torch::Generator generator);

/// Shapes: B windows, N rows, T = F + 1 steps (step 0 is the start state).
struct DecodedAgents {
  torch::Tensor segment;   ///< [B, N] int64 start segment index
  torch::Tensor position;  ///< [B, N, T, 2] ego frame (m)
  torch::Tensor heading;   ///< [B, N, T] ego frame (rad, wrapped)
  torch::Tensor velocity;  ///< [B, N, T, 2] ego frame (m/s)
  torch::Tensor box;       ///< [B, N, 2] length, width (m)
};

[[nodiscard]] DecodedAgents decode_agents(const DecoderOutput& out, const tensor::DecoderInput& in,
                                          const DecodeOptions& options = {},
                                          c10::optional<torch::Generator> generator = c10::nullopt);

/// Per-vehicle reconstruction errors of decoded agents against targets, in the ego frame,
/// including the start state: ade [B, N] (mean distance over the steps valid in the target,
/// step 0 included), fde [B, N] (distance at the last valid step), valid [B, N].
struct ReconstructionErrors {
  torch::Tensor ade, fde, valid;
};
[[nodiscard]] ReconstructionErrors reconstruction_errors(const DecodedAgents& agents, const tensor::DecoderInput& in,
                                                         const tensor::Targets& target);

}  // namespace itraj::model
