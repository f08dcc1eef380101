// dataprep::for_each_sumo_segment: the one SUMO pipeline (preprocess --source sumo, sumo-corpus).
#include "interacttraj/dataprep/sumo_run.h"

#include <gtest/gtest.h>

#include <string>

#include "interacttraj/sources/sumo_net.h"
#include "test_util/paths.h"

namespace itraj::dataprep {
namespace {

SumoRunOptions tiny_run() {
  const std::string src = test::source_dir() + "/tests/data/sumo/";
  SumoRunOptions o;
  o.inputs.net = src + "tiny.net.xml";
  o.inputs.fcd = src + "tiny.fcd.xml";
  o.inputs.lanechanges = src + "tiny.lc.xml";
  o.inputs.ssm = src + "tiny.ssm.xml";
  o.inputs.vtypes = {src + "tiny.rou.xml"};
  o.window.window_s = 0.5;  // 5 of the run's 6 steps
  o.selection.stride_s = 0.1;
  return o;
}

// The windows are those of choosing and cutting on the whole run read at once (one segment
// here), with their picks, in order; the overlap is the window length whatever the caller set.
TEST(SumoRun, WindowsAreTheEgoSelectedWindowsOfTheRun) {
  SumoRunOptions o = tiny_run();
  o.read.overlap_s = 99.0;  // replaced by the window length
  int segments = 0;
  std::vector<scene::Scene> windows;
  std::vector<WindowPick> picks;
  const sources::SumoReadStats stats = for_each_sumo_segment(o, [&](SegmentWindows&& seg) {
    ++segments;
    ASSERT_EQ(seg.windows.size(), seg.picks.size());
    EXPECT_GE(seg.cut_seconds, 0.0);
    windows.insert(windows.end(), seg.windows.begin(), seg.windows.end());
    picks.insert(picks.end(), seg.picks.begin(), seg.picks.end());
  });
  EXPECT_EQ(segments, 1);
  EXPECT_EQ(stats.timesteps, 6);
  ASSERT_FALSE(windows.empty());

  const scene::Scene whole = sources::read_sumo(o.inputs, tiny_run().read);
  const std::vector<WindowPick> expected = choose_windows(whole, o.window, o.selection);
  ASSERT_EQ(picks.size(), expected.size());
  for (size_t i = 0; i < picks.size(); ++i) {
    EXPECT_EQ(picks[i].start, expected[i].start) << i;
    EXPECT_EQ(picks[i].ego, expected[i].ego) << i;
    EXPECT_TRUE(windows[i] == cut_sumo_window(whole, expected[i], o.window)) << "window " << i;
  }
}

}  // namespace
}  // namespace itraj::dataprep
