// Windowing: the training samples of the paper (Sec. 4, "5-second trajectory at 10 fps, T = 50,
// at most 32 vehicles").
//
// Input: a Scene in FrameKind::kSource. Output: Scenes in FrameKind::kEgoAtWindowStart, i.e. every
// position/velocity/heading re-expressed in the frame whose origin is the ego's box centre at the
// window's first step and whose +x axis is the ego's heading there.
//
// Agent selection (docs/data-format.md, "Windowing"):
//   * agent 0 of the window is the ego (ego_index = 0);
//   * then up to max_vehicles - 1 other VEHICLES valid at the window's first step whose position
//     there lies inside the box |x| <= range_m, |y| <= range_m (ego frame), nearest to the ego
//     first (ties broken by source order);
//   * then every pedestrian, cyclist and other agent valid at the first step inside the same box,
//     nearest first. They do not count towards max_vehicles.
// Map features are kept when any of their points or segments touches the box; their polylines are kept
// whole (not clipped), so lane-graph links stay meaningful. Traffic-signal states are cut to the
// window. Labels are cut to the window and re-indexed to the window's agents.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "interacttraj/scene/scene.h"

namespace itraj::scene {

struct WindowOptions {
  double window_s = 5.0;  ///< window length; T = round(window_s / dt)
  double stride_s = 5.0;  ///< distance between window starts (default: non-overlapping)
  int max_vehicles = 32;  ///< vehicles per window, the ego included
  double range_m = 50.0;  ///< half-width of the selection box around the ego at step 0
  double start_s = 0.0;   ///< first window starts at this time in the source scenario
  /// Throws itraj::Error naming the bad field.
  void validate() const;
};

/// Window starts (source steps) whose window fits inside [0, num_steps) and whose ego is valid at
/// the start step. Ascending.
[[nodiscard]] std::vector<int32_t> window_starts(const Scene& source, const WindowOptions& options);

/// Cuts the window that starts at source step `start` around agent `ego` (an index into
/// source.agents; -1 means source.ego_index). The ego must be valid at `start`; throws otherwise.
[[nodiscard]] Scene cut_window(const Scene& source, int32_t start, const WindowOptions& options, int32_t ego = -1);

/// Every window of a source scene (window_starts + cut_window).
[[nodiscard]] std::vector<Scene> make_windows(const Scene& source, const WindowOptions& options);

/// Re-expresses a whole scene in another frame (positions, velocities, headings, the map,
/// signal stop points). Exposed for tests and for readers.
[[nodiscard]] Scene transform_scene(const Scene& scene, const geometry::Transform2d& tf);

/// The scene in the ego's frame of step 0 (FrameKind::kEgoAtWindowStart: the ego's step-0 box
/// centre at the origin heading +x, that pose set to exactly 0), as Psi and the decoder's samples
/// need it: `s` itself when its ego's step-0 pose is already exactly 0 or is not valid, else the
/// transformed copy, written to *storage. Throws when the ego has no states.
[[nodiscard]] const Scene& in_ego_frame(const Scene& s, Scene* storage);
/// The same, by value.
[[nodiscard]] Scene in_ego_frame(Scene s);

}  // namespace itraj::scene
