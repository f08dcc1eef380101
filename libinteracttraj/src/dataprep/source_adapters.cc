#include "source_adapters.h"

#include <algorithm>

#include "interacttraj/core/error.h"
#include "interacttraj/dataprep/sumo_run.h"
#include "interacttraj/scene/window.h"
#include "interacttraj/sources/nuplan_reader.h"

namespace itraj::dataprep {

int64_t convert_sumo(const PreprocessOptions& o, const WindowSink& on_window) {
  SumoRunOptions run;
  run.inputs.net = o.sumo_net;
  run.inputs.fcd = o.sumo_fcd;
  run.inputs.lanechanges = o.sumo_lanechanges;
  run.inputs.ssm = o.sumo_ssm;
  if (!o.sumo_routes.empty()) run.inputs.vtypes.push_back(o.sumo_routes);
  run.read.segment_s = kSumoSegmentS;
  run.window = o.window;
  run.selection.stride_s = std::min(1.0, o.window.stride_s);
  int64_t segments = 0;
  for_each_sumo_segment(run, [&](SegmentWindows&& seg) {
    segments += 1;
    for (const scene::Scene& w : seg.windows) on_window(w);
  });
  return segments;
}

int64_t convert_nuplan(const PreprocessOptions& o, const WindowSink& on_window) {
  sources::NuplanOptions no;
  no.db_path = o.nuplan_db;
  no.map_path = o.nuplan_map;
  int64_t scenes = 0;
  sources::for_each_nuplan_scene(no, [&](scene::Scene&& s) {
    scenes += 1;
    for (int32_t start : scene::window_starts(s, o.window)) {
      on_window(scene::cut_window(s, start, o.window));
    }
  });
  return scenes;
}

}  // namespace itraj::dataprep
