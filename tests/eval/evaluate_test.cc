// The evaluation loop on a small shard written here, with figures derived by hand.
#include "interacttraj/eval/evaluate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/core/error.h"
#include "interacttraj/eval/breakdown.h"
#include "interacttraj/io/shard.h"
#include "test_util/paths.h"
#include "test_util/scene_builder.h"
#include "test_util/shard_damage.h"

namespace itraj::eval {
namespace {

using geometry::Vec2;
using nlohmann::json;

// The 3-lane road of the baseline tests: lane 1 on y = 0, lane 2 on y = -3.5, lane 3 on y = +3.5.
test::SceneBuilder road(int steps = 50) {
  test::SceneBuilder b(steps, 0.1);
  b.lane(1, {{-100, 0}, {200, 0}}).lane(2, {{-100, -3.5}, {200, -3.5}}).lane(3, {{-100, 3.5}, {200, 3.5}});
  return b;
}

scene::Scene finish(scene::Scene s, const std::string& id) {
  s.frame = scene::FrameKind::kEgoAtWindowStart;
  s.provenance.scenario_id = id;
  s.provenance.source = "test";
  return s;
}

// Scene A: every vehicle exactly where and how fast the baseline puts it: the ego at the origin,
// V2 at (22.5, 0) (front, bin 1 centre), V3 at (-22.5, 0) (back, bin 1 centre), all on lane 1 at
// 11.25 m/s (speed bin 4 centre). Labelled like a SUMO scene: V3 (agent 2) follows the ego for
// the whole window and changes lanes to the left at step 20 (a label only: it does not move).
// Also a pedestrian (no code row, not compared).
scene::Scene scene_a() {
  scene::Scene s = road()
                       .straight_agent({0, 0}, 0, 11.25)
                       .straight_agent({22.5, 0}, 0, 11.25)
                       .straight_agent({-22.5, 0}, 0, 11.25)
                       .straight_agent({5, 8}, -geometry::kPi / 2, 1.2, scene::AgentType::kPedestrian, 0.5, 0.5)
                       .build();
  s.labels.follows.push_back({/*follower=*/2, /*leader=*/0, 0, 49});
  s.labels.lane_changes.push_back({2, 20, scene::LaneChangeDirection::kLeft, "speedGain"});
  s = finish(std::move(s), "exact");
  s.provenance.source = "sumo";
  return s;
}

// Scene B: V2 at (20, 0) instead of the bin centre 22.5: the baseline's V2 runs 2.5 m ahead of
// the real one at every step (same speed): ADE = FDE = 2.5 m; the symmetric Hausdorff distance
// is 2.5 m too (the first real point and the last generated point are 2.5 m from the other set).
scene::Scene scene_b() {
  return finish(road().straight_agent({0, 0}, 0, 11.25).straight_agent({20, 0}, 0, 11.25).build(), "offset");
}

std::string write_dataset() {
  const std::string dir = test::make_temp_dir("eval");
  std::filesystem::create_directories(dir + "/test");
  io::ShardInfo info;
  info.source = "test";
  io::ShardWriter w(dir + "/test/shard-000.h5", info, 0);
  w.write(scene_a());
  w.write(scene_b());
  w.close();
  return dir;
}

EvaluateOptions options_for(const std::string& dir) {
  EvaluateOptions o;
  o.data = dir;
  o.split = "test";
  o.progress = false;
  return o;
}

TEST(Evaluate, HandCheckedFiguresOnATwoSceneShard) {
  const std::string dir = write_dataset();
  const EvaluationResult r = evaluate(options_for(dir));
  EXPECT_EQ(r.n_scenes, 2);
  EXPECT_EQ(r.n_failed, 0);
  EXPECT_EQ(r.generator, "baseline");
  // Scene A: three agents with ADE 0; scene B: the ego 0 and V2 2.5 -> scene mean 1.25.
  // mADE = (0 + 1.25) / 2; minADE = 0 in both scenes. FDE and HD the same way.
  const auto& v = r.metrics.values;
  EXPECT_NEAR(v.at("mADE"), 0.625, 1e-6);
  EXPECT_NEAR(v.at("minADE"), 0.0, 1e-6);
  EXPECT_NEAR(v.at("mFDE"), 0.625, 1e-6);
  EXPECT_NEAR(v.at("minFDE"), 0.0, 1e-6);
  EXPECT_NEAR(v.at("HD"), 0.625, 1e-6);
  EXPECT_EQ(v.at("SCR"), 0.0);  // 22.5 m gaps: no box ever overlaps
  EXPECT_EQ(v.at("SCR_real"), 0.0);
  EXPECT_EQ(v.at("n_matched_agents"), 5.0);
  // Psi types: all five vehicles straight; ADE mean (0, 0, 0, 0, 2.5) = 0.5.
  ASSERT_EQ(r.per_type.size(), 6u);
  EXPECT_EQ(r.per_type.at("straight").n_agents, 5);
  EXPECT_NEAR(r.per_type.at("straight").ade, 0.5, 1e-6);
  EXPECT_EQ(r.per_type.at("left-turn").n_agents, 0);
  EXPECT_TRUE(std::isnan(r.per_type.at("left-turn").ade));
  // Labels (scene A only): V3 has the lane-change label, the ego and V2 none.
  EXPECT_EQ(r.per_type_label.at("left-change-lane").n_agents, 1);
  EXPECT_EQ(r.per_type_label.at("no-label").n_agents, 2);
  EXPECT_EQ(r.per_type_label.count("straight"), 0u);
  // Follow: scene A the ego follows V2 (front, steady bin 1) and V3 follows the ego (back; also
  // its label); scene B the ego follows V2. Three actors, all with ADE 0, in two scenes.
  const GroupSummary& follow = r.per_interaction.at("follow");
  EXPECT_EQ(follow.n_agents, 3);
  EXPECT_EQ(follow.n_scenes, 2);
  EXPECT_NEAR(follow.ade, 0.0, 1e-6);
  EXPECT_NEAR(follow.scene.at("mADE"), 0.625, 1e-6);  // the scene groups are both scenes
  EXPECT_EQ(r.per_interaction.at("overtake").n_agents, 0);
  EXPECT_EQ(r.per_interaction.at("merge").n_agents, 0);
  EXPECT_EQ(r.per_interaction.at("yield").n_agents, 0);
  // The baseline keeps every bin of these scenes: consistency 1 in every field.
  // Counts: 6 map dims x 2 scenes; 3 non-ego rows; speeds 6 x 5 rows; types 5; interactions 5 x 3.
  EXPECT_EQ(r.consistency.fields.at("map_ego_lane").total, 2);
  EXPECT_EQ(r.consistency.fields.at("vehicle_region").total, 3);
  EXPECT_EQ(r.consistency.fields.at("vehicle_speed").total, 30);
  EXPECT_EQ(r.consistency.fields.at("vehicle_type").total, 5);
  EXPECT_EQ(r.consistency.fields.at("interaction_region").total, 15);
  EXPECT_EQ(r.consistency.overall().agree, r.consistency.overall().total);
  // The two looser views (speed within one bin, the final region alone) are counted beside the
  // exact fields and left out of overall().
  EXPECT_EQ(r.consistency.fields.at("vehicle_speed_within_one").total, 30);
  EXPECT_EQ(r.consistency.fields.at("vehicle_speed_within_one").agree, 30);
  EXPECT_EQ(r.consistency.fields.at("interaction_final_region").total, 3);
  EXPECT_EQ(r.consistency.fields.at("interaction_final_region").agree, 3);
  int64_t exact = 0;
  for (const auto& [k, f] : r.consistency.fields) {
    if (k != "vehicle_speed_within_one" && k != "interaction_final_region") exact += f.total;
  }
  EXPECT_EQ(r.consistency.overall().total, exact);
  EXPECT_EQ(r.generator_counters.at("vehicles"), 5);
  EXPECT_EQ(r.generator_counters.at("free_placements"), 0);
  EXPECT_EQ(r.data.shards.size(), 1u);
  EXPECT_EQ(r.data.scenes_available, 2);
  ASSERT_EQ(r.data.sources.size(), 1u);
  EXPECT_EQ(r.data.sources[0], "test");
}

TEST(Evaluate, JsonHasTheDocumentedKeys) {
  const std::string dir = write_dataset();
  EvaluateOptions o = options_for(dir);
  o.evaluator.hungarian = true;
  const EvaluationResult r = evaluate(o);
  const json j = json::parse(to_json(r));
  for (const char* k : {"mADE",
                        "minADE",
                        "mFDE",
                        "minFDE",
                        "SCR",
                        "SCR_real",
                        "HD",
                        "MMD",
                        "per_type",
                        "per_type_label",
                        "per_interaction",
                        "consistency",
                        "consistency_counts",
                        "n_scenes",
                        "n_failed",
                        "failures",
                        "generator",
                        "generator_counters",
                        "variant",
                        "matching",
                        "hungarian",
                        "data",
                        "skipped",
                        "seconds"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["n_scenes"], 2);
  EXPECT_NEAR(j["mADE"].get<double>(), 0.625, 1e-6);
  EXPECT_TRUE(j["per_type"]["left-turn"]["ADE"].is_null());  // NaN -> null
  EXPECT_EQ(j["per_type"]["straight"]["n_agents"], 5);
  EXPECT_EQ(j["consistency"]["overall"], 1.0);
  EXPECT_EQ(j["consistency_counts"]["vehicle_speed"]["total"], 30);
  for (const char* k : {"position", "speed", "heading", "size"}) EXPECT_TRUE(j["MMD"].contains(k)) << k;
  // Hungarian matching on initial positions pairs the same vehicles here (22.5 m apart).
  EXPECT_NEAR(j["hungarian"]["mADE"].get<double>(), 0.625, 1e-6);
  EXPECT_EQ(j["data"]["split"], "test");
  const std::string table = format_table(r);
  EXPECT_NE(table.find("mADE"), std::string::npos);
  EXPECT_NE(table.find("per interaction"), std::string::npos);
}

TEST(Evaluate, ThreadsAndMaxScenes) {
  const std::string dir = write_dataset();
  EvaluateOptions o = options_for(dir);
  o.threads = 2;
  const EvaluationResult two = evaluate(o);
  EXPECT_EQ(two.n_scenes, 2);
  EXPECT_NEAR(two.metrics.values.at("mADE"), 0.625, 1e-9);
  o.threads = 1;
  o.max_scenes = 1;
  const EvaluationResult one = evaluate(o);
  EXPECT_EQ(one.n_scenes, 1);
  EXPECT_NEAR(one.metrics.values.at("mADE"), 0.0, 1e-6);  // scene A alone
  // every = 2 keeps scenes 0, 2, ...: scene A only; every = 1 keeps both again.
  o.max_scenes = 0;
  o.every = 2;
  const EvaluationResult every2 = evaluate(o);
  EXPECT_EQ(every2.n_scenes, 1);
  EXPECT_NEAR(every2.metrics.values.at("mADE"), 0.0, 1e-6);
  o.every = 0;
  EXPECT_THROW((void)evaluate(o), Error);
}

TEST(Evaluate, BadInputsNameTheProblem) {
  const std::string dir = write_dataset();
  auto message = [](const EvaluateOptions& o) {
    try {
      (void)evaluate(o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EvaluateOptions o = options_for(dir + "/no-such-dir");
  EXPECT_NE(message(o).find("no-such-dir"), std::string::npos) << message(o);
  o = options_for(dir);
  o.split = "validation";
  EXPECT_NE(message(o).find("splits in"), std::string::npos) << message(o);
  EXPECT_NE(message(o).find("test"), std::string::npos) << message(o);
  o = options_for(dir);
  o.generator = "magic";
  EXPECT_NE(message(o).find("baseline"), std::string::npos) << message(o);
  o = options_for(dir);
  o.evaluator.variant = "nope";
  EXPECT_NE(message(o).find("paper"), std::string::npos) << message(o);
  // A directory without shards.
  std::filesystem::create_directories(dir + "/empty");
  o = options_for(dir);
  o.split = "empty";
  EXPECT_NE(message(o).find("no shard"), std::string::npos) << message(o);
}

TEST(Evaluate, ABadShardStopsTheRunOrIsSkippedAndListed) {
  const std::string dir = write_dataset();
  // A second shard, cut to its first 100 bytes: not a readable HDF5 file any more.
  const std::string bad = dir + "/test/shard-001.h5";
  {
    std::ifstream in(dir + "/test/shard-000.h5", std::ios::binary);
    std::string head(100, '\0');
    in.read(head.data(), 100);
    std::ofstream(bad, std::ios::binary) << head;
  }
  EvaluateOptions o = options_for(dir);
  try {
    (void)evaluate(o);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("shard-001.h5"), std::string::npos) << m;
    EXPECT_NE(m.find("--on-bad-shard skip"), std::string::npos) << m;
  }
  o.on_bad_shard = "skip";
  const EvaluationResult r = evaluate(o);
  EXPECT_EQ(r.n_scenes, 2);  // the good shard's two scenes
  EXPECT_NEAR(r.metrics.values.at("mADE"), 0.625, 1e-9);
  ASSERT_EQ(r.data.skipped.size(), 1u);
  EXPECT_EQ(r.data.skipped[0].file, bad);
  EXPECT_FALSE(r.data.skipped[0].reason.empty());
  const json j = json::parse(to_json(r));
  ASSERT_EQ(j["skipped"].size(), 1u);
  EXPECT_EQ(j["skipped"][0]["file"], bad);
  EXPECT_NE(format_table(r).find("skipped shard"), std::string::npos);
  o.on_bad_shard = "ignore";
  EXPECT_THROW((void)evaluate(o), Error);
}

TEST(Evaluate, AChecksumMismatchStopsTheRunOrLeavesTheShardsScenesOut) {
  const std::string dir = write_dataset();
  // A copy of the shard with one bit of its states flipped on disk: it opens (attributes and
  // scene offsets are intact), but no scene's states can be read.
  const std::string damaged = dir + "/test/shard-001.h5";
  std::filesystem::copy_file(dir + "/test/shard-000.h5", damaged);
  test::damage_first_chunk(damaged, "states/state", 100);
  EvaluateOptions o = options_for(dir);
  try {
    (void)evaluate(o);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("shard-001.h5 scene 0"), std::string::npos) << m;
    EXPECT_NE(m.find("states/state"), std::string::npos) << m;
    EXPECT_NE(m.find("checksum mismatch"), std::string::npos) << m;
    EXPECT_NE(m.find("--on-bad-shard skip"), std::string::npos) << m;
  }
  o.on_bad_shard = "skip";
  const EvaluationResult r = evaluate(o);
  EXPECT_EQ(r.n_scenes, 2);  // the intact shard's two scenes, with their figures
  EXPECT_EQ(r.n_failed, 0);
  EXPECT_NEAR(r.metrics.values.at("mADE"), 0.625, 1e-9);
  ASSERT_EQ(r.data.skipped.size(), 1u);
  EXPECT_EQ(r.data.skipped[0].file, damaged);
  EXPECT_NE(r.data.skipped[0].reason.find("2 scene(s)"), std::string::npos) << r.data.skipped[0].reason;
  EXPECT_NE(r.data.skipped[0].reason.find("checksum mismatch"), std::string::npos) << r.data.skipped[0].reason;
  const json j = json::parse(to_json(r));
  ASSERT_EQ(j["skipped"].size(), 1u);
  EXPECT_EQ(j["skipped"][0]["file"], damaged);
}

TEST(Evaluate, SceneWithoutLanesFallsBackAndIsCounted) {
  // No lanes at all: the baseline places both vehicles freely at their bin centres (the ego at
  // the origin heading +x, V2 at (22.5, 0) heading +x), so scene B's figures come back even
  // without a map: ADE 0 and 2.5.
  scene::Scene s = scene_b();
  s.map = scene::Map{};
  SceneEvaluator ev;
  auto g = generate::make_generator("baseline");
  ev.add(s, *g);
  const EvaluationResult r = ev.result();
  EXPECT_EQ(r.n_scenes, 1);
  EXPECT_NEAR(r.metrics.values.at("mADE"), 1.25, 1e-6);
  EXPECT_EQ(r.generator_counters.at("free_placements"), 2);
}

TEST(Evaluate, GeneratorBreakingTheContractIsReported) {
  // A generator that drops rows: the evaluator refuses the scene with a message.
  class Dropper final : public generate::Generator {
   public:
    std::string name() const override { return "dropper"; }
    scene::Scene generate(const codes::SceneCodes&, const scene::Map&, const scene::Scene* real) override {
      scene::Scene s = *real;
      s.agents.resize(1);
      return s;
    }
  };
  Dropper d;
  SceneEvaluator ev;
  try {
    ev.add(scene_b(), d);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("one per row"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ev.result().n_scenes, 0);
}

// The baseline, except that it writes `value` into one field of one valid generated state of the
// scene `target` (scenario id): agent `agent`, step `step`.
class Corrupting final : public generate::Generator {
 public:
  enum class Field { kX, kWidth };
  Corrupting(std::string target, size_t agent, size_t step, Field field, double value)
      : inner_(generate::make_generator("baseline")),
        target_(std::move(target)),
        agent_(agent),
        step_(step),
        field_(field),
        value_(value) {}
  std::string name() const override { return "corrupting"; }
  scene::Scene generate(const codes::SceneCodes& c, const scene::Map& m, const scene::Scene* real) override {
    scene::Scene s = inner_->generate(c, m, real);
    if (real->provenance.scenario_id == target_) {
      EXPECT_TRUE(s.agents.at(agent_).states.at(step_).valid);  // else the test proves nothing
      if (field_ == Field::kX) s.agents[agent_].states[step_].x_m = value_;
      if (field_ == Field::kWidth) s.agents[agent_].width_m = value_;
    }
    return s;
  }
  std::map<std::string, int64_t> last_counters() const override { return inner_->last_counters(); }

 private:
  std::unique_ptr<generate::Generator> inner_;
  std::string target_;
  size_t agent_, step_;
  Field field_;
  double value_;
};

TEST(Evaluate, NonFiniteGeneratedStateFailsTheSceneAndSparesTheOthers) {
  // A registered generator that puts a NaN into x of agent 1 at step 17 of scene A ("exact").
  static const bool registered = [] {
    generate::register_generator(
        "test-nan-x", "baseline with a NaN in scene 'exact'", [](const generate::GeneratorConfig&) {
          return std::make_unique<Corrupting>("exact", 1, 17, Corrupting::Field::kX, std::nan(""));
        });
    return true;
  }();
  ASSERT_TRUE(registered);
  const std::string dir = write_dataset();
  for (int threads : {1, 2}) {
    EvaluateOptions o = options_for(dir);
    o.generator = "test-nan-x";
    o.threads = threads;
    const EvaluationResult r = evaluate(o);
    EXPECT_EQ(r.n_scenes, 1) << threads;
    EXPECT_EQ(r.n_failed, 1) << threads;
    ASSERT_EQ(r.failures.size(), 1u);
    EXPECT_NE(r.failures[0].find("scenario 'exact': generator 'corrupting' returned a non-finite x_m (nan) for "
                                 "agent 1 at step 17"),
              std::string::npos)
        << r.failures[0];
    // Scene B alone (the ego 0 and V2 2.5 m): mADE = mFDE = HD = 1.25, finite, not null.
    EXPECT_NEAR(r.metrics.values.at("mADE"), 1.25, 1e-6) << threads;
    EXPECT_NEAR(r.metrics.values.at("mFDE"), 1.25, 1e-6);
    EXPECT_NEAR(r.metrics.values.at("HD"), 1.25, 1e-6);
    EXPECT_EQ(r.metrics.values.at("n_matched_agents"), 2.0);
    // Breakdowns and consistency hold scene B only: 2 straight vehicles, ADE (0 + 2.5) / 2.
    EXPECT_EQ(r.per_type.at("straight").n_agents, 2);
    EXPECT_NEAR(r.per_type.at("straight").ade, 1.25, 1e-6);
    EXPECT_EQ(r.consistency.fields.at("map_ego_lane").total, 1);
    EXPECT_EQ(r.generator_counters.at("vehicles"), 2);
    const json j = json::parse(to_json(r));
    EXPECT_FALSE(j["mADE"].is_null());
    EXPECT_EQ(j["n_failed"], 1);
  }
}

TEST(Evaluate, RejectedGeneratedSceneLeavesTheAccumulatedFiguresAlone) {
  SceneEvaluator ev;
  auto g = generate::make_generator("baseline");
  ev.add(scene_b(), *g);  // ADE 0 and 2.5: mADE 1.25
  const EvaluationResult before = ev.result();
  auto message = [&](generate::Generator& gen) {
    try {
      ev.add(scene_a(), gen);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  Corrupting inf_x("exact", 2, 49, Corrupting::Field::kX, std::numeric_limits<double>::infinity());
  EXPECT_NE(message(inf_x).find("returned a non-finite x_m (inf) for agent 2 at step 49"), std::string::npos)
      << message(inf_x);
  // A zero-width box would never collide (SCR silently 0): refused as well.
  Corrupting zero_w("exact", 0, 0, Corrupting::Field::kWidth, 0.0);
  EXPECT_NE(message(zero_w).find("agent 0 with box length_m 4.5 width_m 0"), std::string::npos) << message(zero_w);
  const EvaluationResult after = ev.result();
  EXPECT_EQ(after.n_scenes, 1);
  EXPECT_NEAR(after.metrics.values.at("mADE"), 1.25, 1e-9);
  ASSERT_EQ(after.metrics.values.size(), before.metrics.values.size());
  for (const auto& [k, v] : before.metrics.values) {
    const double w = after.metrics.values.at(k);
    EXPECT_TRUE(v == w || (std::isnan(v) && std::isnan(w))) << k << ": " << v << " then " << w;
  }
  EXPECT_EQ(after.per_type.at("straight").n_agents, before.per_type.at("straight").n_agents);
  EXPECT_EQ(after.consistency.overall().total, before.consistency.overall().total);
  EXPECT_EQ(after.generator_counters, before.generator_counters);
}

TEST(Evaluate, NonFiniteRealStateOutsidePsiIsRejectedByTheMetrics) {
  // A real vehicle that is not valid at step 0 gets no code row (Psi never reads it), but the
  // metric suite extracts it (SCR_real reads it): its NaN must not reach the accumulators.
  scene::Scene s = scene_b();
  {
    test::SceneBuilder b(50, 0.1);
    b.straight_agent({-40, 3.5}, 0, 11.25).invalidate(0, 3);
    s.agents.push_back(b.build().agents[0]);
  }
  s.agents[2].states[30].y_m = std::nan("");
  SceneEvaluator ev;
  auto g = generate::make_generator("baseline");
  try {
    ev.add(s, *g);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("metrics: real trajectories: agent row 2 (scene agent 2) step 30: valid "
                                         "state has a non-finite y (nan)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(ev.result().n_scenes, 0);
}

TEST(Breakdown, LabelTypesFollowTheMapping) {
  scene::Scene s = road()
                       .straight_agent({0, 0}, 0, 10)
                       .straight_agent({10, 0}, 0, 10)
                       .straight_agent({20, 0}, 0, 10)
                       .straight_agent({30, 0}, 0, 10)
                       .build();
  EXPECT_EQ(label_types(s), std::vector<std::string>(4));  // no labels, not SUMO: nothing
  s.provenance.source = "sumo";
  s.labels.junction_passages.push_back({0, 10, 30, scene::TurnDirection::kLeft});
  s.labels.lane_changes.push_back({0, 5, scene::LaneChangeDirection::kRight, ""});  // the turn wins
  s.labels.junction_passages.push_back({1, 10, 30, scene::TurnDirection::kStraight});
  s.labels.lane_changes.push_back({1, 40, scene::LaneChangeDirection::kRight, ""});  // beats 's'
  s.labels.junction_passages.push_back({2, 45, 60, scene::TurnDirection::kRight});   // 0.5 s in window
  // SUMO's 'r' at a roundabout node (the merge into the ring) is not a right turn.
  s.labels.junction_passages.push_back({3, 0, 20, scene::TurnDirection::kRight, /*roundabout=*/true});
  const auto t = label_types(s);
  EXPECT_EQ(t[0], "left-turn");
  EXPECT_EQ(t[1], "right-change-lane");
  EXPECT_EQ(t[2], "no-label");  // its passage lasts steps 45..49 only (< 1 s)
  EXPECT_EQ(t[3], "roundabout");
}

TEST(Breakdown, OvertakeMergeAndYieldRules) {
  // Overtake: V2 starts 5 m behind the ego in the left lane at 15 m/s while the ego does
  // 10 m/s: relative +5 m/s, at (-5, 3.5) (bearing 145 deg: back left), at 2 s at (5, 3.5)
  // (35 deg: front left). No intersection, so no yield; not straight ahead, so no follow.
  {
    const scene::Scene s = road().straight_agent({0, 0}, 0, 10).straight_agent({-5, 3.5}, 0, 15).build();
    const auto psi = codes::extract_codes_detailed(s);
    const auto in = detect_interactions(s, psi, codes::CodeOptions{});
    ASSERT_EQ(in.size(), 1u);
    EXPECT_EQ(in[0].type, InteractionType::kOvertake);
    EXPECT_EQ(in[0].actor, 1);
    EXPECT_EQ(in[0].other, 0);
  }
  // Merge: V2 starts front right at (5, -3.5) (bearing -35 deg) and changes lanes left into the
  // ego's lane (a quintic from y = -3.5 to 0 over 1..4 s) at the ego's speed: its left lane
  // change ends in region front, 5 m ahead (bin 0). Nothing else applies (it is never straight
  // ahead at every sample, never behind).
  {
    const scene::Scene s = road()
                               .straight_agent({0, 0}, 0, 10)
                               .agent_from([](double t) {
                                 const double u = std::clamp((t - 1.0) / 3.0, 0.0, 1.0);
                                 scene::AgentState st;
                                 st.x_m = 5 + 10 * t;
                                 st.y_m = -3.5 + 3.5 * u * u * u * (10 - 15 * u + 6 * u * u);
                                 st.heading_rad = 0;
                                 return st;
                               })
                               .build();
    const auto psi = codes::extract_codes_detailed(s);
    ASSERT_EQ(psi.codes.vehicles[1].type, static_cast<int>(codes::TrajectoryType::kLeftLaneChange));
    const auto in = detect_interactions(s, psi, codes::CodeOptions{});
    ASSERT_EQ(in.size(), 1u);
    EXPECT_EQ(in[0].type, InteractionType::kMerge);
    EXPECT_EQ(in[0].actor, 1);
  }
  // Yield (labels): a CROSSING conflict that agent 1 passed first: agent 0 yielded.
  {
    scene::Scene s = road().straight_agent({0, 0}, 0, 10).straight_agent({30, -20}, geometry::kPi / 2, 10).build();
    s.labels.conflicts.push_back({0, 1, scene::ConflictType::kCrossing, 20, /*first_agent=*/1, 1.5, 0.8});
    const auto psi = codes::extract_codes_detailed(s);
    const auto in = detect_interactions(s, psi, codes::CodeOptions{});
    ASSERT_FALSE(in.empty());
    EXPECT_EQ(in.back().type, InteractionType::kYield);
    EXPECT_EQ(in.back().actor, 0);
    EXPECT_EQ(in.back().other, 1);
    EXPECT_TRUE(in.back().from_label);
  }
}

TEST(EvaluateApp, WritesJsonAndRejectsBadData) {
  const std::string bin = test::binary_dir() + "/bin/evaluate";
  if (!std::filesystem::exists(bin)) GTEST_SKIP() << "apps not built: " << bin;
  const std::string dir = write_dataset();
  const std::string out = dir + "/metrics.json";
  const std::string cmd = bin + " --generator baseline --data " + dir + " --split test --output " + out +
                          " --no-progress > " + dir + "/stdout.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream f(out);
  const json j = json::parse(f);
  EXPECT_EQ(j["n_scenes"], 2);
  EXPECT_NEAR(j["mADE"].get<double>(), 0.625, 1e-6);
  std::ifstream t(dir + "/stdout.txt");
  std::stringstream table;
  table << t.rdbuf();
  EXPECT_NE(table.str().find("per type"), std::string::npos);
  const int bad = std::system((bin + " --data " + dir + "/missing --no-progress > /dev/null 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(bad), 2);
  const int unknown =
      std::system((bin + " --generator nope --data " + dir + " --split test > " + dir + "/err.txt 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(unknown), 2);
  std::ifstream e(dir + "/err.txt");
  std::stringstream err;
  err << e.rdbuf();
  EXPECT_NE(err.str().find("baseline"), std::string::npos) << err.str();
}

}  // namespace
}  // namespace itraj::eval
