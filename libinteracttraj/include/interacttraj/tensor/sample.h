// A window as the decoder sees it: lane segments, codes and per-vehicle targets, in plain arrays
// (no torch types here; batch.h turns samples into tensors). This layer is the only place where
// scenes become model inputs (docs/model.md, "From a window to tensors").
//
// Frame: the ego frame at step 0 of the window (FrameKind::kEgoAtWindowStart; a scene in any
// other frame is moved into it first). Units: metres, radians, m/s.
//
// Shapes (S = segments, N = code rows = vehicles, F = T - 1 future steps):
//   segments            [S * 4]  x1, y1, x2, y2 (start and end point, travel direction)
//   segment_type        [S]      lane type 0..3 (scene::LaneType) + 4 for a junction lane
//   segment_signal      [S]      0 none/unknown, 1 stop, 2 caution, 3 go (signal at step 0)
//   vehicle_code        [N * 10] Psi's vehicle codes, row order (row 0 = ego)
//   interaction_code    [N * 10] Psi's interaction codes [d0..d4, p0..p4]
//   type                [N]      trajectory type 0..5 (vehicle code dim 9)
//   start_segment       [N]      index of the segment the vehicle starts on
//   position            [N * 2]  (longitudinal, lateral) of the box centre relative to the
//                                start segment's midpoint, in the segment's frame (m)
//   heading             [N]      heading at step 0 minus the segment direction, wrapped (rad)
//   speed               [N]      |v| at step 0 (m/s)
//   velocity_heading    [N]      direction of v minus heading, wrapped; 0 below 0.1 m/s
//   box                 [N * 2]  length, width (m)
//   pose0               [N * 3]  x, y, heading at step 0 (ego frame)
//   future              [N * F * 5]  per step t = 1..T-1, in the vehicle's own frame at step 0:
//                                dx, dy (position minus step-0 position), dheading (wrapped),
//                                vx, vy
//   future_valid        [N * F]  1 where the state at step t is valid
//   off_lane            [N]      1 when no segment within max_lane_distance_m runs within
//                                max_lane_heading_rad of the vehicle's heading (see below)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/extractor.h"
#include "interacttraj/scene/scene.h"

namespace itraj::tensor {

struct SampleOptions {
  int max_segments = 384;         ///< nearest segments kept (by start point distance to the ego)
  double segment_length_m = 5.0;  ///< centrelines are cut into pieces of this arc length
  double range_m = 50.0;          ///< a piece is kept when both ends lie in |x|, |y| < range_m
  /// Start-segment rule: the nearest segment (point-to-segment distance) whose direction is within
  /// max_lane_heading_rad of the vehicle's heading and that is within max_lane_distance_m. When no
  /// segment qualifies, the nearest segment regardless of direction is used and off_lane is set:
  /// the vehicle keeps its row and its exact targets (its in-segment position may then exceed
  /// half a segment). It is never dropped.
  double max_lane_distance_m = 5.0;
  double max_lane_heading_rad = 0.7853981633974483;  ///< pi / 4
  int num_steps = 50;                                ///< T the model is built for; other windows are an error
  void validate() const;
};

struct WindowSample {
  std::string scenario_id;  ///< "<provenance.scenario_id>@<window_start>"
  int num_segments = 0;
  int num_vehicles = 0;
  int num_future = 0;  ///< F = T - 1
  std::vector<float> segments;
  std::vector<int64_t> segment_type, segment_signal;
  std::vector<int64_t> vehicle_code, interaction_code, type, start_segment;
  std::vector<float> position, heading, speed, velocity_heading, box, pose0, future;
  std::vector<uint8_t> future_valid, off_lane;
  std::vector<int32_t> agent_index;  ///< [N] row -> index into the scene's agents
};

/// Lane pieces of a window (both ends in range, nearest first, at most max_segments): the map
/// input alone, as generation needs it for a map without trajectories. Fills segments,
/// segment_type, segment_signal and num_segments of *out.
void build_segments(const scene::Scene& window, const SampleOptions& options, WindowSample* out);

/// The whole sample of a window from its Psi codes (codes.agent_indices say which agent each row
/// is). Throws itraj::Error naming the scenario when the window has no lane segment in range,
/// when its step count is not options.num_steps, or when the codes do not fit the scene.
[[nodiscard]] WindowSample build_sample(const scene::Scene& window, const codes::ExtractedCodes& codes,
                                        const SampleOptions& options);

/// Signal state class of a WOMD state: 0 unknown, 1 stop, 2 caution, 3 go.
[[nodiscard]] int signal_class(scene::SignalState s);

}  // namespace itraj::tensor
