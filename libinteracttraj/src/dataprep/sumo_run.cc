#include "interacttraj/dataprep/sumo_run.h"

#include <chrono>

#include "interacttraj/sources/sumo_net.h"

namespace itraj::dataprep {

sources::SumoReadStats for_each_sumo_segment(const SumoRunOptions& o,
                                             const std::function<void(SegmentWindows&&)>& on_segment) {
  sources::SumoReadOptions ro = o.read;
  ro.overlap_s = o.window.window_s;
  const sources::SumoNet net = sources::read_sumo_net(o.inputs.net);
  sources::SumoReadStats stats;
  sources::read_sumo_segments(
      net, o.inputs, ro,
      [&](sources::SumoSegment&& seg) {
        const auto t0 = std::chrono::steady_clock::now();
        SegmentWindows out;
        out.windows = make_sumo_windows(seg, o.window, o.selection, &out.picks);
        out.cut_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        on_segment(std::move(out));
      },
      &stats);
  return stats;
}

}  // namespace itraj::dataprep
