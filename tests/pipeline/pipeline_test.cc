// The text -> codes -> map -> baseline chain.
#include "interacttraj/pipeline/pipeline.h"

#include <gtest/gtest.h>

#include <fstream>

#include "interacttraj/codes/text_format.h"
#include "interacttraj/core/error.h"
#include "test_util/paths.h"

using namespace itraj;

namespace {

// The ego alone on a straight 2+2-lane road in lane 1, plus one vehicle ahead in the same lane.
// Region 0 (front), distance bin 1 (15-30 m), parallel same, 10-12.5 m/s (bin 4) throughout,
// straight; the interaction code keeps it in front at 15-30 m.
codes::SceneCodes two_car_codes() {
  codes::SceneCodes c;
  c.map = codes::MapCode::from_array({2, 2, 0, 0, -1, 1});
  codes::VehicleCode ego;
  ego.speed = {4, 4, 4, 4, 4, 4};
  ego.type = static_cast<int>(codes::TrajectoryType::kStraight);
  codes::VehicleCode ahead;
  ahead.region = 0;
  ahead.distance = 1;
  ahead.direction = 0;
  ahead.speed = {4, 4, 4, 4, 4, 4};
  ahead.type = static_cast<int>(codes::TrajectoryType::kStraight);
  c.vehicles = {ego, ahead};
  codes::InteractionCode i0, i1;
  i1.distance = {1, 1, 1, 1, 1};
  i1.region = {0, 0, 0, 0, 0};
  c.interactions = {i0, i1};
  return c;
}

}  // namespace

TEST(Pipeline, CodesBecomeASceneWhosePsiAgrees) {
  const auto r = pipeline::scene_from_codes(two_car_codes(), pipeline::PipelineOptions{});
  EXPECT_EQ(r.scene.frame, scene::FrameKind::kEgoAtWindowStart);
  EXPECT_EQ(r.scene.num_steps, 50);
  ASSERT_EQ(r.scene.agents.size(), 2u);
  EXPECT_TRUE(r.agreement.map_agrees);
  EXPECT_EQ(r.agreement.rows, 2);
  EXPECT_EQ(r.agreement.types_agree, 2);
  EXPECT_EQ(r.agreement.interaction_rows, 1);
  EXPECT_EQ(r.agreement.final_regions_agree, 1);
  EXPECT_TRUE(r.agreement.mismatches.empty());
  // The vehicle ahead starts in the 15-30 m bin straight ahead.
  const auto& s0 = r.scene.agents[1].states[0];
  EXPECT_GE(s0.x_m, 15.0);
  EXPECT_LT(s0.x_m, 30.0);
  EXPECT_NEAR(s0.y_m, 0.0, 0.5);
}

TEST(Pipeline, CompareCodesNamesEachDisagreement) {
  const codes::SceneCodes asked = two_car_codes();
  codes::SceneCodes drawn = asked;
  drawn.vehicles[1].type = static_cast<int>(codes::TrajectoryType::kLeftTurn);
  drawn.interactions[1].region[4] = 5;
  drawn.map.ego_lane = 2;
  const auto a = pipeline::compare_codes(asked, drawn);
  EXPECT_FALSE(a.map_agrees);
  EXPECT_EQ(a.types_agree, 1);
  EXPECT_EQ(a.final_regions_agree, 0);
  ASSERT_EQ(a.mismatches.size(), 3u);
  EXPECT_EQ(a.mismatches[0], "Map[5]: asked 1, drawn 2");
  EXPECT_EQ(a.mismatches[1], "V2 type: asked straight, drawn left-turn");
  EXPECT_EQ(a.mismatches[2], "I2 final region: asked 0, drawn 5");
}

TEST(Pipeline, CompareCodesCountsSpeedBinsWithinOne) {
  const codes::SceneCodes asked = two_car_codes();
  EXPECT_EQ(pipeline::compare_codes(asked, asked).speed_samples, 12);
  EXPECT_EQ(pipeline::compare_codes(asked, asked).speeds_within_one, 12);
  codes::SceneCodes drawn = asked;
  drawn.vehicles[1].speed = {5, 3, 4, 6, 2, codes::kMissing};  // +1, -1, 0 agree; +2, -2, missing do not
  const auto a = pipeline::compare_codes(asked, drawn);
  EXPECT_EQ(a.speed_samples, 12);
  EXPECT_EQ(a.speeds_within_one, 9);
  codes::SceneCodes unasked = asked;
  unasked.vehicles[0].speed[2] = codes::kMissing;  // a request without a bin is not counted
  EXPECT_EQ(pipeline::compare_codes(unasked, asked).speed_samples, 11);
}

TEST(Pipeline, AGeneratorInstanceIsUsedAsGiven) {
  generate::GeneratorConfig gc;
  pipeline::PipelineOptions o;
  o.instance = generate::make_generator("baseline", gc);
  o.generator = "no-such-generator";  // not looked up when an instance is given
  const auto r = pipeline::scene_from_codes(two_car_codes(), o);
  EXPECT_EQ(r.generator, "baseline");
  ASSERT_EQ(r.scene.agents.size(), 2u);
  const auto by_name = pipeline::scene_from_codes(two_car_codes(), pipeline::PipelineOptions{});
  EXPECT_EQ(r.scene.agents[1].states.back().x_m, by_name.scene.agents[1].states.back().x_m);
}

TEST(Pipeline, UnbuildableMapCodeIsAClearError) {
  codes::SceneCodes c = two_car_codes();
  c.map = codes::MapCode::from_array({2, 2, 0, 0, 1, 1});  // an intersection with no crossing lanes
  try {
    (void)pipeline::scene_from_codes(c, pipeline::PipelineOptions{});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot build a road for map code [2, 2, 0, 0, 1, 1]"), std::string::npos)
        << e.what();
  }
}

TEST(Pipeline, LibraryWithoutPathIsRejected) {
  pipeline::PipelineOptions o;
  o.map_source = pipeline::MapSource::kLibrary;
  EXPECT_THROW(o.validate(), Error);
}

TEST(Pipeline, ReadsCodesFilesInBothFormatsAndNamesTheFileOnErrors) {
  const std::string dir = test::make_temp_dir("pipeline-codes");
  const codes::SceneCodes c = two_car_codes();
  {
    std::ofstream(dir + "/c.txt") << "Here are the codes.\n" << codes::to_text(c) << "\nDone.\n";
    std::ofstream(dir + "/c.json") << codes::to_json(c);
    std::ofstream(dir + "/bad.txt") << "Vehicle Code:\n- 'V1': [-1, 0, 0, 4]\n";
  }
  EXPECT_EQ(pipeline::read_codes_file(dir + "/c.txt"), c);
  EXPECT_EQ(pipeline::read_codes_file(dir + "/c.json"), c);
  try {
    (void)pipeline::read_codes_file(dir + "/bad.txt");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt"), std::string::npos) << e.what();
  }
  EXPECT_THROW(pipeline::read_codes_file(dir + "/missing.txt"), Error);
}

TEST(Pipeline, TextBecomesAScene) {
  const auto r = pipeline::scene_from_text("A car drives ahead of the ego in the same lane on a two-lane road.",
                                           pipeline::PipelineOptions{});
  EXPECT_GE(r.interpretation.codes.num_vehicles(), 2);
  EXPECT_EQ(static_cast<int>(r.generated.scene.agents.size()), r.interpretation.codes.num_vehicles());
  EXPECT_EQ(r.generated.agreement.types_agree, r.generated.agreement.rows);
}

// A caller's interpreter replaces the offline one: its codes are drawn, and it is asked once with
// the description as given.
TEST(Pipeline, TextGoesThroughTheCallersInterpreter) {
  const std::string description = "Two cars drive side by side.";
  const text::InterpretResult offline =
      text::interpret_offline("A car drives ahead of the ego in the same lane on a two-lane road.");
  // The two descriptions give different codes, so the scene shows whose codes were drawn.
  ASSERT_NE(text::interpret_offline(description).codes, offline.codes);
  std::vector<std::string> asked;
  const text::Interpreter interpreter = [&](const std::string& d) {
    asked.push_back(d);
    text::InterpretResult r = offline;
    r.notes.assign(1, "codes from the test's interpreter");
    return r;
  };
  const auto r = pipeline::scene_from_text(description, pipeline::PipelineOptions{}, interpreter);
  ASSERT_EQ(asked, std::vector<std::string>{description});
  EXPECT_EQ(r.interpretation.codes, offline.codes);
  EXPECT_EQ(r.interpretation.notes, std::vector<std::string>{"codes from the test's interpreter"});
  EXPECT_EQ(r.generated.requested, offline.codes);
  EXPECT_EQ(r.generated.scene.provenance.scenario_id, description);
  // Without one, the offline interpreter reads the description itself.
  const auto o = pipeline::scene_from_text(description, pipeline::PipelineOptions{});
  EXPECT_EQ(o.interpretation.codes, text::interpret_offline(description).codes);
}
