// One SUMO run -> its ego-selected training windows: the one SUMO pipeline, behind both
// `preprocess --source sumo` (dataprep/preprocess.h) and `sumo-corpus` (the per-run converter of
// scripts/make-sumo-corpus.sh). The run is read in segments (sources/sumo_reader.h) and each
// segment's windows are chosen and cut by dataprep/ego_selection.h.
#pragma once

#include <functional>
#include <vector>

#include "interacttraj/dataprep/ego_selection.h"
#include "interacttraj/scene/scene.h"
#include "interacttraj/scene/window.h"
#include "interacttraj/sources/sumo_reader.h"

namespace itraj::dataprep {

struct SumoRunOptions {
  sources::SumoInputs inputs;
  /// How the run is read; overlap_s is replaced by window.window_s (so every window that starts
  /// in a segment fits in it).
  sources::SumoReadOptions read;
  scene::WindowOptions window;
  EgoSelectionOptions selection;
};

/// The windows of one segment, in (start, ego) order, with their picks.
struct SegmentWindows {
  std::vector<scene::Scene> windows;
  std::vector<WindowPick> picks;  ///< picks[i] is the pick of windows[i]
  double cut_seconds = 0.0;       ///< time spent choosing and cutting them
};

/// Reads the net, streams the run segment by segment and calls on_segment with the windows of
/// each (make_sumo_windows), in run order. Returns the reader's statistics.
sources::SumoReadStats for_each_sumo_segment(const SumoRunOptions& options,
                                             const std::function<void(SegmentWindows&&)>& on_segment);

}  // namespace itraj::dataprep
