// The prompt is generated from CodeOptions: a change of option changes the lines that state it,
// and the few-shot answers are valid codes under every option set the paper ablates.
#include "interacttraj/text/prompt.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "interacttraj/codes/text_format.h"
#include "interacttraj/core/error.h"
#include "interacttraj/codes/validate.h"
#include "test_util/paths.h"

using namespace itraj;

namespace {

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string line_starting(const std::string& prompt, const std::string& prefix) {
  for (const auto& l : lines_of(prompt)) {
    if (l.rfind(prefix, 0) == 0) return l;
  }
  return "";
}

std::vector<std::string> differing_lines(const std::string& a, const std::string& b) {
  const auto la = lines_of(a), lb = lines_of(b);
  std::vector<std::string> out;
  EXPECT_EQ(la.size(), lb.size());
  for (size_t i = 0; i < std::min(la.size(), lb.size()); ++i) {
    if (la[i] != lb[i]) out.push_back(la[i].substr(0, 40));
  }
  return out;
}

codes::CodeOptions with_regions(int n) {
  codes::CodeOptions o;
  o.num_regions = n;
  return o;
}

codes::CodeOptions with_interaction_gap(double g) {
  codes::CodeOptions o;
  o.interaction_distance_gap_m = g;
  return o;
}

}  // namespace

TEST(Prompt, DefaultStatesThePapersNumbers) {
  const std::string p = text::build_prompt();
  // 6 regions of 60 degrees, named as in the paper's prompt.
  const std::string dim0 = line_starting(p, "- dim 0: 'pos'");
  EXPECT_NE(dim0.find("[-1, 5]"), std::string::npos) << dim0;
  EXPECT_NE(
      dim0.find("[0 - 'front', 1 - 'front right', 2 - 'back right', 3 - 'back', 4 - 'back left', 5 - 'front left']"),
      std::string::npos)
      << dim0;
  EXPECT_NE(dim0.find("6 equal regions of 60 degrees"), std::string::npos) << dim0;
  // 15 m bins over 60 m: indices 0..3; 22.5 m (1.5 gaps) is index 1.
  const std::string dim1 = line_starting(p, "- dim 1: 'distance'");
  EXPECT_NE(dim1.find("[0, 3]"), std::string::npos) << dim1;
  EXPECT_NE(dim1.find("from 0 to 60 meters with 15-meter intervals"), std::string::npos) << dim1;
  EXPECT_NE(dim1.find("22.5 meters is index 1"), std::string::npos) << dim1;
  // Speeds: 2.5 m/s bins, 0..8, larger index = faster (the paper's text says the opposite).
  const std::string speed = line_starting(p, "- dim 3-8");
  EXPECT_NE(speed.find("[0, 8]"), std::string::npos) << speed;
  EXPECT_NE(speed.find("larger indices mean higher speeds"), std::string::npos) << speed;
  EXPECT_NE(speed.find("20 m/s is index 8 and 5 m/s is index 2"), std::string::npos) << speed;
  EXPECT_NE(speed.find("0 s, 1 s, 2 s, 3 s, 4 s"), std::string::npos) << speed;
  EXPECT_NE(p.find("within the range of [1, 32]"), std::string::npos);
  // The answer format of codes::parse_text.
  EXPECT_NE(p.find("- 'I1': [,,,,] | [,,,,]"), std::string::npos);
  // The paper's typo (right turn checks the left rear) is fixed.
  EXPECT_NE(p.find("When the vehicle turns right, it should pay attention to the right rear"), std::string::npos);
}

TEST(Prompt, InteractionGapChangesOnlyTheInteractionDistanceLines) {
  const std::string p15 = text::build_prompt(with_interaction_gap(15));
  const std::string p10 = text::build_prompt(with_interaction_gap(10));
  const std::string d10 = line_starting(p10, "- The values of the first code");
  const std::string d15 = line_starting(p15, "- The values of the first code");
  EXPECT_NE(d10.find("[0, 5]"), std::string::npos) << d10;  // 60 / 10 = 6 bins
  EXPECT_NE(d10.find("10-meter intervals"), std::string::npos) << d10;
  EXPECT_NE(d15.find("[0, 3]"), std::string::npos) << d15;
  // The changed lines: the interaction distance line, and the sample-0 consistency rule (with
  // unequal bin widths the interaction distance no longer equals vehicle dim 1).
  const auto diff = differing_lines(p15, p10);
  ASSERT_EQ(diff.size(), 2u);
  EXPECT_EQ(diff[0].rfind("- The values of the first code", 0), 0u);
  EXPECT_EQ(diff[1].rfind("- The first sample of the second code", 0), 0u);
  EXPECT_EQ(line_starting(p10, "- dim 1: 'distance'"), line_starting(p15, "- dim 1: 'distance'"));
}

TEST(Prompt, RegionCountChangesTheRegionLines) {
  const std::string p4 = text::build_prompt(with_regions(4));
  const std::string p6 = text::build_prompt(with_regions(6));
  const std::string p8 = text::build_prompt(with_regions(8));
  EXPECT_NE(line_starting(p4, "- dim 0").find("[0 - 'front', 1 - 'right', 2 - 'back', 3 - 'left']"), std::string::npos);
  EXPECT_NE(line_starting(p4, "- dim 0").find("4 equal regions of 90 degrees"), std::string::npos);
  EXPECT_NE(line_starting(p8, "- dim 0").find("[-1, 7]"), std::string::npos);
  EXPECT_NE(line_starting(p8, "- dim 0").find("6 - 'left', 7 - 'front left'"), std::string::npos);
  EXPECT_NE(line_starting(p8, "- dim 0").find("8 equal regions of 45 degrees"), std::string::npos);
  EXPECT_NE(line_starting(p4, "- The values of the second code").find("3 means the left"), std::string::npos);
  // Exactly the two region lines differ between 6 and 8 regions.
  const auto diff = differing_lines(p6, p8);
  ASSERT_EQ(diff.size(), 2u);
  EXPECT_EQ(diff[0].rfind("- dim 0", 0), 0u);
  EXPECT_EQ(diff[1].rfind("- The values of the second code", 0), 0u);
}

TEST(Prompt, SpeedAndSampleOptionsReachThePrompt) {
  codes::CodeOptions o;
  o.speed_gap_mps = 2.0;
  o.sample_interval_s = 0.5;
  const std::string p = text::build_prompt(o);
  const std::string speed = line_starting(p, "- dim 3-8");
  EXPECT_NE(speed.find("[0, 10]"), std::string::npos) << speed;  // 20 / 2
  EXPECT_NE(speed.find("0 s, 0.5 s, 1 s, 1.5 s, 2 s"), std::string::npos) << speed;
  EXPECT_NE(line_starting(p, "- If a vehicle moves at a slow speed").find("less than 4 m/s"), std::string::npos);
}

TEST(Prompt, InvalidOptionsThrow) { EXPECT_THROW(text::build_prompt(with_regions(1)), Error); }

// The few-shot answers parse and obey every rule, under the paper's options and its ablations.
class FewShot : public ::testing::TestWithParam<codes::CodeOptions> {};

TEST_P(FewShot, AnswersParseAndValidate) {
  const codes::CodeOptions o = GetParam();
  const auto examples = text::few_shot_examples(o);
  ASSERT_EQ(examples.size(), 3u);
  for (const auto& ex : examples) {
    SCOPED_TRACE(ex.description + "\n" + ex.answer);
    codes::ParseOptions po;
    po.allow_missing_samples = false;
    const codes::SceneCodes parsed = codes::parse_text(ex.answer, o, po);
    EXPECT_EQ(parsed, ex.codes);
    EXPECT_TRUE(codes::validate_codes(parsed, o, false).empty());
    EXPECT_EQ(ex.answer.rfind("Summary: ", 0), 0u);
    EXPECT_NE(ex.answer.find("Explanation:"), std::string::npos);
  }
  // What each example shows (hand-checked against its description): the overtake's ego changes
  // lanes to the left on a 2-lane one-way road; the yield's crossing car is perpendicular down
  // (from the left) with the ego stopped; the cut-in car changes lanes to the right.
  EXPECT_EQ(examples[0].codes.vehicles[0].type, static_cast<int>(codes::TrajectoryType::kLeftLaneChange));
  EXPECT_EQ(examples[0].codes.map.same_direction_lanes, 2);
  EXPECT_EQ(examples[0].codes.map.opposite_lanes, 0);
  EXPECT_EQ(examples[1].codes.vehicles[0].type, static_cast<int>(codes::TrajectoryType::kStop));
  EXPECT_EQ(examples[1].codes.vehicles[1].direction, static_cast<int>(codes::Direction::kPerpendicularDown));
  EXPECT_TRUE(examples[1].codes.map.has_intersection());
  EXPECT_EQ(examples[2].codes.vehicles[1].type, static_cast<int>(codes::TrajectoryType::kRightLaneChange));
}

INSTANTIATE_TEST_SUITE_P(Options, FewShot,
                         ::testing::Values(codes::CodeOptions{}, with_regions(4), with_regions(8),
                                           with_interaction_gap(10), with_interaction_gap(20)));

TEST(FewShot, RegionCountChangesTheAnswers) {
  // The yield example's crossing car starts front left: region 5 of 6, region 7 of 8.
  const auto six = text::few_shot_examples(with_regions(6));
  const auto eight = text::few_shot_examples(with_regions(8));
  EXPECT_EQ(codes::region_name(six[1].codes.vehicles[1].region, 6), "front left");
  EXPECT_EQ(six[1].codes.vehicles[1].region, 5);
  EXPECT_EQ(eight[1].codes.vehicles[1].region, 7);
}

// docs/prompt.md shows the default prompt in full; it must be the one the code writes.
TEST(Prompt, DocsShowTheCurrentDefaultPrompt) {
  std::ifstream in(test::source_dir() + "/docs/prompt.md");
  ASSERT_TRUE(in) << "docs/prompt.md";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const size_t section = doc.find("## The default prompt, in full");
  ASSERT_NE(section, std::string::npos);
  const size_t open = doc.find("```text\n", section);
  ASSERT_NE(open, std::string::npos);
  const size_t close = doc.find("\n```", open + 8);
  ASSERT_NE(close, std::string::npos);
  const std::string shown = doc.substr(open + 8, close - open - 8);
  std::string expected = text::build_prompt();
  while (!expected.empty() && expected.back() == '\n') expected.pop_back();
  EXPECT_EQ(shown, expected) << "regenerate the block with: interpret --show-prompt --text x";
}
