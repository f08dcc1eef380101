// Ego/window selection for the SUMO corpus on small synthetic scenes with hand-placed labels.
#include <gtest/gtest.h>

#include "interacttraj/dataprep/ego_selection.h"
#include "test_util/scene_builder.h"

namespace itraj::dataprep {
namespace {

using test::SceneBuilder;

// Three cars driving east at 10 m/s for 20 s (200 steps): 0 at y = 0, 1 ten metres ahead in the
// next lane, 2 five hundred metres away. Agent 1 changes lanes at step 105.
scene::Scene three_cars() {
  scene::Scene s = SceneBuilder(200, 0.1)
                       .straight_agent({0, 0}, 0, 10)
                       .straight_agent({10, 3.5}, 0, 10)
                       .straight_agent({500, 0}, 0, 10)
                       .build();
  scene::LaneChangeLabel lc;
  lc.agent = 1;
  lc.step = 105;
  s.labels.lane_changes.push_back(lc);
  return s;
}

scene::WindowOptions five_seconds() {
  scene::WindowOptions w;
  w.window_s = 5.0;  // T = 50
  return w;
}

TEST(SumoWindows, InteractiveWindowsContainTheEvent) {
  EgoSelectionOptions o;
  o.plain_fraction = 0.0;
  o.max_windows_per_vehicle = 1;
  const auto picks = choose_windows(three_cars(), five_seconds(), o);
  // Agent 1 (own lane change, score 3) and agent 0 (neighbour within 50 m, score 1) get one
  // window each, around step 105; agent 2 is 500 m away and never sees an event.
  ASSERT_EQ(picks.size(), 2u);
  for (const WindowPick& p : picks) {
    EXPECT_TRUE(p.interactive);
    EXPECT_NE(p.ego, 2);
    EXPECT_LE(p.start, 105);
    EXPECT_GE(p.start + 49, 105);
    EXPECT_EQ(p.start % 10, 0);  // the 1 s stride
    EXPECT_DOUBLE_EQ(p.score, p.ego == 1 ? 3.0 : 1.0);
  }
}

TEST(SumoWindows, LimitsPerVehicleAndPerStartAndPlainQuota) {
  EgoSelectionOptions o;
  o.max_windows_per_vehicle = 3;
  o.min_gap_s = 1.0;
  o.plain_fraction = 0.5;
  const auto picks = choose_windows(three_cars(), five_seconds(), o);
  // Interactive candidates: starts 60..100 (the 5 starts whose window holds step 105) for
  // agents 0 and 1, at most 3 each -> 6; plain quota floor(0.5 * 6) = 3 more.
  int interactive = 0, plain = 0;
  std::map<int, int> per_ego;
  for (const WindowPick& p : picks) {
    (p.interactive ? interactive : plain) += 1;
    ++per_ego[p.ego];
  }
  EXPECT_EQ(interactive, 6);
  EXPECT_EQ(plain, 3);
  for (const auto& [ego, n] : per_ego) EXPECT_LE(n, 3) << ego;
  // Sorted by (start, ego).
  for (size_t i = 1; i < picks.size(); ++i) {
    EXPECT_TRUE(picks[i - 1].start < picks[i].start ||
                (picks[i - 1].start == picks[i].start && picks[i - 1].ego < picks[i].ego));
  }
  // One ego per start.
  o.max_egos_per_start = 1;
  o.plain_fraction = 0.0;
  const auto one = choose_windows(three_cars(), five_seconds(), o);
  std::map<int, int> per_start;
  for (const WindowPick& p : one) EXPECT_EQ(++per_start[p.start], 1);
}

TEST(SumoWindows, EgoMustBeValidOverTheWholeWindow) {
  scene::Scene s = SceneBuilder(100, 0.1).straight_agent({0, 0}, 0, 10).invalidate(30, 40).build();
  scene::LaneChangeLabel lc;
  lc.agent = 0;
  lc.step = 35;
  s.labels.lane_changes.push_back(lc);
  EgoSelectionOptions o;
  o.plain_fraction = 0;
  // Every 5 s window that holds step 35 also holds an invalid step: none qualifies.
  EXPECT_TRUE(choose_windows(s, five_seconds(), o).empty());
  o.max_start = 0;  // and max_start bounds the starts
  EXPECT_TRUE(choose_windows(three_cars(), five_seconds(), o).empty());
}

TEST(SumoWindows, CutKeepsSignalsOfWindowLanesAndRunProvenance) {
  scene::Scene s = SceneBuilder(100, 0.1)
                       .straight_agent({0, 0}, 0, 10)
                       .lane(7, {{-10, 0}, {60, 0}})
                       .lane(8, {{1000, 0}, {1100, 0}})
                       .build();
  s.signals.assign(100, {});
  for (auto& step : s.signals) {
    scene::SignalLaneState a, b;
    a.lane_id = 7;
    b.lane_id = 8;
    step = {a, b};
  }
  s.provenance.window_start = 1200;  // a segment that starts at run step 1200
  WindowPick p;
  p.start = 20;
  p.ego = 0;
  const scene::Scene w = cut_sumo_window(s, p, five_seconds());
  ASSERT_EQ(w.signals.size(), 50u);
  ASSERT_EQ(w.signals[0].size(), 1u);  // lane 8 is 1 km away: not in the window's map
  EXPECT_EQ(w.signals[0][0].lane_id, 7);
  EXPECT_EQ(w.provenance.window_start, 1220);
  EXPECT_EQ(w.frame, scene::FrameKind::kEgoAtWindowStart);
}

}  // namespace
}  // namespace itraj::dataprep
