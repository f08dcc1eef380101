// MetricSuite: scene pairs end to end, reductions, variants, groups and merging.
#include "interacttraj/metrics/suite.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "interacttraj/core/error.h"
#include "test_sets.h"
#include "test_util/scene_builder.h"

namespace itraj::metrics {
namespace {

using itraj::test::SceneBuilder;
using test::fill_agent;
using test::Pose;

// One scene as a scene::TrajectorySet pair: real agent i drives along +x on the line y = 10 i (far apart,
// so Hungarian on initial positions pairs them by index); generated agent i is real agent i moved
// by offsets[i] metres in y (a constant error of offsets[i] at every step).
struct Pair {
  scene::TrajectorySet real, gen;
};
Pair offsets_scene(const std::vector<double>& offsets, int steps = 10) {
  Pair p;
  const int n = static_cast<int>(offsets.size());
  p.real.resize(n, steps);
  p.gen.resize(n, steps);
  for (int i = 0; i < n; ++i) {
    const double dy = offsets[static_cast<size_t>(i)];
    fill_agent(&p.real, i, [=](int t) { return Pose{1.0 * t, 10.0 * i, 0}; });
    fill_agent(&p.gen, i, [=](int t) { return Pose{1.0 * t, 10.0 * i + dy, 0}; });
  }
  return p;
}

TEST(MetricSuite, ScenePairWithPermutedGeneratedAgents) {
  // Real: A at (0,0) heading +x at 10 m/s, B at (20, 3.5) at 8 m/s. Generated: B first, shifted
  // 1 m left, then A exactly. Matching by initial position pairs A-A (ADE 0) and B-B (ADE 1).
  // Scene: mADE = (0 + 1)/2 = 0.5, minADE = 0, mFDE = 0.5, minFDE = 0; HD per pair 0 and 1 (the
  // parallel copies are 1 m apart): HD = 0.5. No boxes meet: SCR = 0.
  const scene::Scene real = SceneBuilder(50, 0.1).straight_agent({0, 0}, 0, 10).straight_agent({20, 3.5}, 0, 8).build();
  const scene::Scene gen = SceneBuilder(50, 0.1).straight_agent({20, 4.5}, 0, 8).straight_agent({0, 0}, 0, 10).build();
  MetricSuite suite;
  const SceneResult& s = suite.add(real, gen);
  EXPECT_EQ(s.num_matched, 2);
  const MetricResults r = suite.results();
  EXPECT_NEAR(r.values.at(kMade), 0.5, 1e-9);
  EXPECT_NEAR(r.values.at(kMinAde), 0.0, 1e-9);
  EXPECT_NEAR(r.values.at(kMfde), 0.5, 1e-9);
  EXPECT_NEAR(r.values.at(kMinFde), 0.0, 1e-9);
  EXPECT_NEAR(r.values.at(kHd), 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(r.values.at(kScr), 0.0);
  EXPECT_DOUBLE_EQ(r.values.at(kNumScenes), 1.0);
  EXPECT_DOUBLE_EQ(r.values.at(kNumMatched), 2.0);
  EXPECT_GT(r.values.at("MMD_position"), 0.0);  // B's start moved by 1 m
  EXPECT_NEAR(r.values.at("MMD_size"), 0.0, 1e-12);
}

TEST(MetricSuite, MinAdeIsTheMinimumOverAScenesAgentsAveragedOverScenes) {
  // Scene 1: offsets {1, 3} -> mADE_1 = 2, minADE_1 = 1. Scene 2: offsets {2, 2} -> 2 and 2.
  // mADE = (2 + 2)/2 = 2; minADE = (1 + 2)/2 = 1.5. FDE equals ADE for constant offsets.
  MetricSuite suite;
  const Pair a = offsets_scene({1, 3}), b = offsets_scene({2, 2});
  suite.add(a.real, a.gen);
  suite.add(b.real, b.gen);
  const MetricResults r = suite.results();
  EXPECT_NEAR(r.values.at(kMade), 2.0, 1e-12);
  EXPECT_NEAR(r.values.at(kMinAde), 1.5, 1e-12);
  EXPECT_NEAR(r.values.at(kMfde), 2.0, 1e-12);
  EXPECT_NEAR(r.values.at(kMinFde), 1.5, 1e-12);
}

TEST(MetricSuite, ReferenceBatchReductionPoolsAgentsPerBatch) {
  // Agent ADEs per scene: s0 {1, 4}, s1 {3}, s2 {2}, s3 {5, 6}; batches of 2 scenes.
  // Per scene (paper): mADE = mean(2.5, 3, 2, 5.5) = 3.25; minADE = mean(1, 3, 2, 5) = 2.75.
  // Reference: batch 0 pools {1, 4, 3}: mean 8/3, min 1; batch 1 pools {2, 5, 6}: mean 13/3,
  // min 2; both batches have 2 scenes: mADE = (8/3 + 13/3)/2 = 3.5, minADE = (1 + 2)/2 = 1.5.
  const std::vector<std::vector<double>> scenes = {{1, 4}, {3}, {2}, {5, 6}};
  MetricOptions o;
  MetricSuite paper(o);
  o.reduction = Reduction::kReferenceBatches;
  o.reference_batch_size = 2;
  MetricSuite ref(o);
  for (const auto& offs : scenes) {
    const Pair p = offsets_scene(offs);
    paper.add(p.real, p.gen);
    ref.add(p.real, p.gen);
  }
  EXPECT_NEAR(paper.results().values.at(kMade), 3.25, 1e-12);
  EXPECT_NEAR(paper.results().values.at(kMinAde), 2.75, 1e-12);
  EXPECT_NEAR(ref.results().values.at(kMade), 3.5, 1e-12);
  EXPECT_NEAR(ref.results().values.at(kMinAde), 1.5, 1e-12);
  // HD of parallel copies equals the offset, so the batch mean of HD is mADE's: 3.5.
  EXPECT_NEAR(ref.results().values.at(kHd), 3.5, 1e-12);
}

TEST(MetricSuite, VariantsDifferWhereTheyShould) {
  // One agent, constant 2 m offset over 10 steps (starting at the origin heading +x).
  //   paper:            ADE = 2
  //   appendix_literal: ADE = sum_t 2^2 = 40, FDE = 4, HD = 2^2 = 4
  //   reference:        agent-local frames remove the offset: ADE = 0, HD = 0
  const Pair p = offsets_scene({2});
  auto run = [&](const char* name) {
    MetricSuite s(metric_variant(name));
    s.add(p.real, p.gen);
    return s.results();
  };
  EXPECT_NEAR(run("paper").values.at(kMade), 2.0, 1e-12);
  const MetricResults lit = run("appendix_literal");
  EXPECT_NEAR(lit.values.at(kMade), 40.0, 1e-12);
  EXPECT_NEAR(lit.values.at(kMfde), 4.0, 1e-12);
  EXPECT_NEAR(lit.values.at(kHd), 4.0, 1e-12);
  const MetricResults ref = run("reference");
  EXPECT_NEAR(ref.values.at(kMade), 0.0, 1e-12);
  EXPECT_NEAR(ref.values.at(kHd), 0.0, 1e-12);
  EXPECT_EQ(ref.variant, "reference");
}

TEST(MetricSuite, ScrUnderEachVariant) {
  // Generated scene: vehicles 0 and 1 overlap by 3.5 m shift along the length at step 5 only
  // (IoU 1/8, see collision_test), vehicle 2 far away. Real scene: the same without the overlap.
  //   paper (pairs, 0.15): 0;  lctgen (agents, 0.1): 2/3;  reference (agents, 0.15): 0.
  // A 2.25 m shift (IoU 1/3): paper = 1/3 (one pair of three), reference = 2/3, appendix_literal
  // (all steps) = 0.
  auto scene_with = [](double shift) {
    Pair p;
    for (scene::TrajectorySet* s : {&p.real, &p.gen}) {
      s->resize(3, 10);
      const bool gen = s == &p.gen;
      fill_agent(s, 0, [](int t) { return Pose{0.1 * t, 0, 0}; });
      fill_agent(s, 1, [=](int t) { return Pose{0.1 * t + (gen && t == 5 ? shift : 50.0), 0, 0}; });
      fill_agent(s, 2, [](int t) { return Pose{100 + 0.1 * t, 100, 0}; });
    }
    return p;
  };
  auto scr = [](const char* name, const Pair& p) {
    MetricSuite s(metric_variant(name));
    s.add(p.real, p.gen);
    return s.results().values.at(kScr);
  };
  const Pair small = scene_with(3.5), big = scene_with(2.25);
  EXPECT_DOUBLE_EQ(scr("paper", small), 0.0);
  EXPECT_NEAR(scr("lctgen", small), 2.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(scr("reference", small), 0.0);
  EXPECT_NEAR(scr("paper", big), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(scr("reference", big), 2.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(scr("appendix_literal", big), 0.0);
  MetricSuite s;
  s.add(big.real, big.gen);
  EXPECT_DOUBLE_EQ(s.results().values.at(kScrReal), 0.0);
}

TEST(MetricSuite, VariantRegistry) {
  EXPECT_EQ(metric_variant_names(), (std::vector<std::string>{"paper", "reference", "lctgen", "appendix_literal"}));
  try {
    (void)metric_variant("papr");
    FAIL() << "expected itraj::Error";
  } catch (const itraj::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'papr'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("paper, reference, lctgen, appendix_literal"), std::string::npos) << msg;
  }
  EXPECT_DOUBLE_EQ(metric_variant("lctgen").collision.iou_threshold, 0.1);
}

TEST(MetricSuite, VehiclesOnlyByDefaultAllTypedAgentsForTheReference) {
  // A pedestrian 5 m off in the generated scene adds nothing under "paper" (vehicles only) but
  // is matched and scored under "reference" (every typed agent, valid at t0).
  const scene::Scene real = SceneBuilder(20, 0.1)
                                .straight_agent({0, 0}, 0, 10)
                                .straight_agent({0, 20}, 0, 1.5, scene::AgentType::kPedestrian, 0.5, 0.5)
                                .build();
  const scene::Scene gen = SceneBuilder(20, 0.1)
                               .straight_agent({0, 0}, 0, 10)
                               .straight_agent({0, 20}, 0, 1.0, scene::AgentType::kPedestrian, 0.5, 0.5)
                               .build();
  MetricSuite paper;
  EXPECT_EQ(paper.add(real, gen).num_matched, 1);
  MetricSuite ref(metric_variant("reference"));
  EXPECT_EQ(ref.add(real, gen).num_matched, 2);
  EXPECT_GT(ref.results().values.at(kMade), 0.0);  // the pedestrian walks slower
}

TEST(MetricSuite, GroupsAndExtraValues) {
  // Scene groups: both scenes in "all", only the second in "merge". Agent groups by real row
  // (sets not from a scene): agent 0 "straight", agent 1 "left_turn".
  MetricSuite suite;
  const Pair a = offsets_scene({1, 3}), b = offsets_scene({2, 4});
  SceneKeys ka{{"all"}, {"straight", "left_turn"}}, kb{{"all", "merge"}, {"straight", "left_turn"}};
  suite.add(a.real, a.gen, ka);
  suite.add(b.real, b.gen, kb);
  suite.add_value("consistency_type", 1.0, {"merge"});
  suite.add_value("consistency_type", 0.5);
  const MetricResults r = suite.results();
  // "merge": scene b only: mADE 3, minADE 2. "all": mADE (2 + 3)/2 = 2.5.
  EXPECT_NEAR(r.scene_groups.at("merge").at(kMade), 3.0, 1e-12);
  EXPECT_NEAR(r.scene_groups.at("merge").at(kMinAde), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.scene_groups.at("merge").at(kNumScenes), 1.0);
  EXPECT_NEAR(r.scene_groups.at("all").at(kMade), 2.5, 1e-12);
  // Agent groups pool agents: "straight" {1, 2} -> 1.5; "left_turn" {3, 4} -> 3.5.
  EXPECT_NEAR(r.agent_groups.at("straight").at("ADE"), 1.5, 1e-12);
  EXPECT_NEAR(r.agent_groups.at("left_turn").at("FDE"), 3.5, 1e-12);
  EXPECT_DOUBLE_EQ(r.agent_groups.at("left_turn").at("n_agents"), 2.0);
  // Extras: mean of the two calls overall, the one call in "merge".
  EXPECT_NEAR(r.values.at("consistency_type"), 0.75, 1e-12);
  EXPECT_NEAR(r.scene_groups.at("merge").at("consistency_type"), 1.0, 1e-12);
}

TEST(MetricSuite, MergeEqualsSinglePass) {
  // Eight random scenes, split between two suites in interleaved order with their dataset
  // indices, then merged: every value equals one pass over all of them, for both reductions.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> off(0.0, 5.0);
  std::vector<Pair> pairs;
  for (int g = 0; g < 8; ++g) {
    std::vector<double> offs(static_cast<size_t>(1 + g % 3));
    for (double& v : offs) v = off(rng);
    pairs.push_back(offsets_scene(offs));
  }
  for (const char* name : {"paper", "reference"}) {
    MetricOptions o = metric_variant(name);
    o.reference_batch_size = 3;
    MetricSuite one(o), left(o), right(o);
    for (size_t g = 0; g < pairs.size(); ++g) {
      const SceneKeys k{{g % 2 ? "odd" : "even"}, {"first"}};
      one.add(pairs[g].real, pairs[g].gen, k, static_cast<int64_t>(g));
      (g % 2 ? left : right).add(pairs[g].real, pairs[g].gen, k, static_cast<int64_t>(g));
    }
    left.merge(right);
    const MetricResults a = one.results(), b = left.results();
    ASSERT_EQ(a.values.size(), b.values.size());
    for (const auto& [k, v] : a.values) {
      if (std::isnan(v)) {
        EXPECT_TRUE(std::isnan(b.values.at(k))) << name << " " << k;
      } else {
        EXPECT_NEAR(b.values.at(k), v, 1e-12) << name << " " << k;
      }
    }
    EXPECT_NEAR(b.scene_groups.at("odd").at(kMade), a.scene_groups.at("odd").at(kMade), 1e-12);
    EXPECT_NEAR(b.agent_groups.at("first").at("ADE"), a.agent_groups.at("first").at("ADE"), 1e-12);
  }
  MetricSuite p(metric_variant("paper")), q(metric_variant("reference"));
  EXPECT_THROW(p.merge(q), itraj::Error);
}

TEST(MetricSuite, IdenticalThirtyTwoVehicleScenesScoreZeroInEveryVariant) {
  // 32 vehicles on a 4 x 8 grid, 50 steps; the generated scene is the real one in reverse order.
  // Matching undoes the permutation: every displacement, HD and MMD is 0 and SCR = SCR_real.
  SceneBuilder rb(50, 0.1), gb(50, 0.1);
  for (int i = 0; i < 32; ++i) rb.straight_agent({8.0 * (i % 8), 4.0 * (i / 8)}, 0.05 * i, 5.0 + 0.2 * i);
  for (int i = 31; i >= 0; --i) gb.straight_agent({8.0 * (i % 8), 4.0 * (i / 8)}, 0.05 * i, 5.0 + 0.2 * i);
  const scene::Scene real = rb.build(), gen = gb.build();
  for (const std::string& name : metric_variant_names()) {
    MetricSuite s(metric_variant(name));
    const SceneResult& sr = s.add(real, gen);
    EXPECT_EQ(sr.num_matched, 32) << name;
    const MetricResults r = s.results();
    for (const char* k :
         {kMade, kMinAde, kMfde, kMinFde, kHd, "MMD_position", "MMD_speed", "MMD_heading", "MMD_size"}) {
      EXPECT_NEAR(r.values.at(k), 0.0, 1e-9) << name << " " << k;
    }
    EXPECT_DOUBLE_EQ(r.values.at(kScr), r.values.at(kScrReal)) << name;
  }
}

TEST(MetricSuite, RejectsScenesOnDifferentTimeGrids) {
  const scene::Scene a = SceneBuilder(50, 0.1).straight_agent({0, 0}, 0, 10).build();
  const scene::Scene b = SceneBuilder(40, 0.1).straight_agent({0, 0}, 0, 10).build();
  const scene::Scene c = SceneBuilder(50, 0.2).straight_agent({0, 0}, 0, 10).build();
  MetricSuite s;
  EXPECT_THROW(s.add(a, b), itraj::Error);
  EXPECT_THROW(s.add(a, c), itraj::Error);
}

}  // namespace
}  // namespace itraj::metrics
