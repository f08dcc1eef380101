// Internal: how preprocess.cc drives the SUMO and nuPlan readers. Each calls on_window for every
// window it cuts and returns the number of source scenes read.
#pragma once

#include <cstdint>
#include <functional>

#include "interacttraj/dataprep/preprocess.h"
#include "interacttraj/scene/scene.h"

namespace itraj::dataprep {

using WindowSink = std::function<void(const scene::Scene& window)>;

/// SUMO: the run is streamed in segments of kSumoSegmentS seconds (overlapping by one window),
/// windows are chosen around egos "so that interactions are frequent" (dataprep/ego_selection.h,
/// default EgoSelectionOptions with stride = options.window.stride_s capped at 1 s).
int64_t convert_sumo(const PreprocessOptions& o, const WindowSink& on_window);
inline constexpr double kSumoSegmentS = 120.0;

/// nuPlan: one source scene per nuPlan `scene`, the ego (agent 0, from ego_pose) windowed with
/// scene::window_starts / cut_window.
int64_t convert_nuplan(const PreprocessOptions& o, const WindowSink& on_window);

}  // namespace itraj::dataprep
