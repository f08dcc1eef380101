// The ego-selection window policy: choosing training windows from a run (SUMO's, read in
// segments by sources/sumo_reader.h) so that interactions are frequent, and cutting them. Beside
// the plain stride policy (scene::window_starts, which preprocess uses for WOMD and nuPlan).
//
// A candidate is (start step s, ego v): v a vehicle valid at every step of [s, s + T) (T =
// window length), s on the stride grid and s < max_start. The ego's "window vehicles" are the
// other vehicles valid at s inside the selection box of scene/window.h (|x|, |y| <= range_m in
// v's frame at s). Events inside [s, s + T) (labels from sumo_reader.h):
//   * ego events: a lane change of v, a junction passage of v that turns (l, r, t, L, R), an SSM
//     merging or crossing conflict with v as either party;
//   * neighbour events: the same events of a window vehicle.
// A candidate is INTERACTIVE when it has an ego event or a neighbour event (the corpus target:
// a lane change, a merge or a junction conflict involving the ego or one of its vehicles).
// Score = 3 per ego lane change / merge / crossing, 2 per ego turn, 1 per ego SSM following
// conflict or follow label (v as follower), 1 per neighbour event.
//
// Selection (deterministic): interactive candidates by descending score (ties: a hash of
// (s, v, seed)), accepted while v has fewer than max_windows_per_vehicle windows, no window of v
// starts within min_gap_s of s, and fewer than max_egos_per_start windows start at s. Then
// non-interactive candidates in hash order under the same limits, up to plain_fraction times
// the number of interactive windows accepted (so the corpus still shows plain driving).
#pragma once

#include <cstdint>
#include <vector>

#include "interacttraj/scene/scene.h"
#include "interacttraj/scene/window.h"
#include "interacttraj/sources/sumo_reader.h"

namespace itraj::dataprep {

struct EgoSelectionOptions {
  double stride_s = 1.0;  ///< candidate window starts every stride_s
  int max_windows_per_vehicle = 4;
  double min_gap_s = 2.0;  ///< between two window starts of the same ego
  int max_egos_per_start = 8;
  double plain_fraction = 0.15;  ///< non-interactive windows per interactive window
  int32_t max_start = -1;        ///< windows start before this step (-1: no limit)
  uint64_t seed = 1;
  /// Throws itraj::Error naming the bad field.
  void validate() const;
};

struct WindowPick {
  int32_t start = 0;  ///< step of the source scene
  int32_t ego = 0;    ///< index into source.agents
  double score = 0.0;
  bool interactive = false;
};

/// The windows to cut from a source scene (FrameKind::kSource, labels filled), sorted by
/// (start, ego).
[[nodiscard]] std::vector<WindowPick> choose_windows(const scene::Scene& source, const scene::WindowOptions& window,
                                                     const EgoSelectionOptions& options);

/// scene::cut_window(source, pick.start, window, pick.ego), then: the signal states kept are
/// those of lanes in the window's map, and provenance.window_start = source's window_start +
/// pick.start (the step in the whole run, when the source is a segment).
[[nodiscard]] scene::Scene cut_sumo_window(const scene::Scene& source, const WindowPick& pick,
                                           const scene::WindowOptions& window);

/// Every window of one segment of a run (sumo_reader.h, read_sumo_segments): choose_windows with
/// max_start = segment.owned_steps (so overlapping segments never cut a window twice), then
/// cut_sumo_window for each pick. `picks`, when given, receives the picks in the same order.
/// For speed, segment.scene.map is swapped for the features near each ego while that window is
/// cut (the windows are the same as with the whole map) and restored before returning, also
/// when an exception leaves the function.
[[nodiscard]] std::vector<scene::Scene> make_sumo_windows(sources::SumoSegment& segment,
                                                          const scene::WindowOptions& window,
                                                          EgoSelectionOptions options,
                                                          std::vector<WindowPick>* picks = nullptr);

}  // namespace itraj::dataprep
