// Psi's types against simulator labels: the label rules and the confusion matrix.
#include "interacttraj/eval/label_agreement.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util/scene_builder.h"

using namespace itraj;
using scene::LaneChangeDirection;
using scene::TurnDirection;

namespace {

// Window of 50 steps: ego driving straight at 10 m/s (row 0), a vehicle 10 m ahead moving
// left by 3.5 m between 1 s and 4 s (row 1), a parked vehicle 20 m behind (row 2). Psi rows are
// nearest first: ego, the lane changer (10 m), the parked car (20 m).
scene::Scene make_window() {
  test::SceneBuilder b(50, 0.1);
  b.straight_agent({0, 0}, 0, 10);
  b.agent_from([](double t) {
    scene::AgentState s;
    const double u = std::clamp((t - 1.0) / 3.0, 0.0, 1.0);
    s.x_m = 10 + 10 * t;
    s.y_m = 3.5 * (3 * u * u - 2 * u * u * u);
    s.valid = true;
    return s;
  });
  b.straight_agent({-20, 0}, 0, 0);
  b.lane(1, {{-60, 0}, {120, 0}});
  b.lane(2, {{-60, 3.5}, {120, 3.5}});
  scene::Scene s = b.build();
  s.frame = scene::FrameKind::kEgoAtWindowStart;
  return s;
}

}  // namespace

TEST(LabelAgreement, ClassesFollowTheLabels) {
  scene::Scene w = make_window();
  w.labels.lane_changes.push_back({/*agent=*/1, /*step=*/25, LaneChangeDirection::kLeft, "speedGain"});
  const auto x = codes::extract_codes_detailed(w);
  const auto c = eval::label_classes(w, x);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0], eval::kUnlabelled);  // moving, no label at all
  EXPECT_EQ(c[1], static_cast<int>(codes::TrajectoryType::kLeftLaneChange));
  EXPECT_EQ(c[2], static_cast<int>(codes::TrajectoryType::kStop));  // speed 0 throughout
}

TEST(LabelAgreement, LabelsAtTheWindowEdgeAreNotScored) {
  scene::Scene w = make_window();
  // 1.5 s margin = 15 steps: a change at step 45 (0.4 s before the end) is not scored.
  w.labels.lane_changes.push_back({1, 45, LaneChangeDirection::kLeft, "speedGain"});
  const auto c = eval::label_classes(w, codes::extract_codes_detailed(w));
  EXPECT_EQ(c[1], eval::kUnlabelled);
}

TEST(LabelAgreement, JunctionPassagesGiveTurnsOnlyWhenWhollyInside) {
  scene::Scene w = make_window();
  w.labels.junction_passages.push_back({/*agent=*/0, /*enter=*/10, /*exit=*/30, TurnDirection::kLeft});
  w.labels.junction_passages.push_back({/*agent=*/1, /*enter=*/-5, /*exit=*/20, TurnDirection::kRight});
  const auto c = eval::label_classes(w, codes::extract_codes_detailed(w));
  EXPECT_EQ(c[0], static_cast<int>(codes::TrajectoryType::kLeftTurn));
  EXPECT_EQ(c[1], eval::kUnlabelled);  // entered before the window
}

TEST(LabelAgreement, MatrixCountsAndAgreement) {
  scene::Scene w = make_window();
  w.labels.lane_changes.push_back({1, 25, LaneChangeDirection::kLeft, "speedGain"});
  eval::ConfusionMatrix m;
  eval::add_label_agreement(w, codes::CodeOptions{}, eval::LabelAgreementOptions{}, &m);
  EXPECT_EQ(m.windows, 1);
  // Psi sees the lane changer's 3.5 m shift as a left lane change and the parked car as a stop.
  const int lc = static_cast<int>(codes::TrajectoryType::kLeftLaneChange);
  const int stop = static_cast<int>(codes::TrajectoryType::kStop);
  EXPECT_EQ(m.counts[lc][lc], 1);
  EXPECT_EQ(m.counts[stop][stop], 1);
  EXPECT_DOUBLE_EQ(m.agreement(lc), 1.0);
  EXPECT_TRUE(std::isnan(m.agreement(static_cast<int>(codes::TrajectoryType::kRightTurn))));
  eval::ConfusionMatrix twice = m;
  twice.merge(m);
  EXPECT_EQ(twice.counts[lc][lc], 2);
  EXPECT_EQ(twice.windows, 2);
  EXPECT_NE(m.to_markdown().find("| left-change-lane | 0 | 0 | 0 | 0 | 1 | 0 | 1 | 100.0% |"), std::string::npos)
      << m.to_markdown();
}

TEST(LabelAgreement, PassageOnACurvingPathIsNotScored) {
  // The ego turns its heading by 90 deg over steps 0-20 on a ring (no label) and then passes a
  // junction labelled "right" over steps 30-40: SUMO's dir is the junction movement, not the
  // window's manoeuvre, so the passage is not scored.
  test::SceneBuilder b(50, 0.1);
  b.agent_from([](double t) {
    scene::AgentState s;
    const double h = std::min(t, 2.0) / 2.0 * geometry::kPi / 2;
    s.x_m = 10 * t;
    s.heading_rad = h;
    s.valid = true;
    return s;
  });
  scene::Scene w = b.build();
  w.labels.junction_passages.push_back({0, 30, 40, TurnDirection::kRight});
  const auto c = eval::label_classes(w, codes::extract_codes_detailed(w));
  EXPECT_EQ(c[0], eval::kUnlabelled);
}

TEST(LabelAgreement, RoundaboutPassagesHaveTheirOwnUnscoredRow) {
  // Agent 0 passes a roundabout node labelled "right" (SUMO's dir for the merge into the ring)
  // wholly inside the window: its own class, not a right turn. Agent 2 (speed 0 throughout) has
  // a roundabout passage too (queued at the entry): still a stop, the stop rule comes first.
  scene::Scene w = make_window();
  w.labels.junction_passages.push_back({0, 10, 30, TurnDirection::kRight, /*roundabout=*/true});
  w.labels.junction_passages.push_back({2, 0, 49, TurnDirection::kRight, /*roundabout=*/true});
  // Agent 1's lane change away from the roundabout is still scored.
  w.labels.lane_changes.push_back({1, 25, LaneChangeDirection::kLeft, "speedGain"});
  const auto c = eval::label_classes(w, codes::extract_codes_detailed(w));
  EXPECT_EQ(c[0], eval::kRoundabout);
  EXPECT_EQ(c[1], static_cast<int>(codes::TrajectoryType::kLeftLaneChange));
  EXPECT_EQ(c[2], static_cast<int>(codes::TrajectoryType::kStop));
  eval::ConfusionMatrix m;
  eval::add_label_agreement(w, codes::CodeOptions{}, eval::LabelAgreementOptions{}, &m);
  EXPECT_EQ(m.row_total(eval::kRoundabout), 1);
  EXPECT_TRUE(std::isnan(m.agreement(eval::kRoundabout)));
  EXPECT_NE(m.to_markdown().find("| roundabout (not scored) |"), std::string::npos) << m.to_markdown();
}
