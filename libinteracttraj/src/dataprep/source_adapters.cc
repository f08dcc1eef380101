#include "source_adapters.h"

#include <algorithm>

#include "interacttraj/core/error.h"
#include "interacttraj/scene/window.h"
#include "interacttraj/sources/nuplan_reader.h"
#include "interacttraj/sources/sumo_net.h"
#include "interacttraj/sources/sumo_reader.h"
#include "interacttraj/dataprep/ego_selection.h"

namespace itraj::dataprep {

int64_t convert_sumo(const PreprocessOptions& o, const WindowSink& on_window) {
  sources::SumoInputs in;
  in.net = o.sumo_net;
  in.fcd = o.sumo_fcd;
  in.lanechanges = o.sumo_lanechanges;
  in.ssm = o.sumo_ssm;
  if (!o.sumo_routes.empty()) in.vtypes.push_back(o.sumo_routes);
  sources::SumoReadOptions ro;
  ro.segment_s = kSumoSegmentS;
  ro.overlap_s = o.window.window_s;
  const sources::SumoNet net = sources::read_sumo_net(in.net);
  EgoSelectionOptions sel;
  sel.stride_s = std::min(1.0, o.window.stride_s);
  int64_t segments = 0;
  sources::read_sumo_segments(net, in, ro, [&](sources::SumoSegment&& seg) {
    segments += 1;
    for (const scene::Scene& w : make_sumo_windows(seg, o.window, sel)) on_window(w);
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
