// Reading and checking a model's answer (text/answer.h), without a model: the prompt's answer
// format, JSON, unfilled samples and broken rules.
#include "interacttraj/text/answer.h"

#include <gtest/gtest.h>

#include "interacttraj/codes/text_format.h"
#include "interacttraj/core/error.h"
#include "interacttraj/text/prompt.h"
#include "test_util/answers.h"

using namespace itraj;

namespace {

const char* const kGood = test::kGoodAnswer;

}  // namespace

TEST(Answer, TextAndJsonAnswersGiveTheSameCodes) {
  const codes::SceneCodes good = codes::parse_text(kGood);
  EXPECT_EQ(text::parse_answer(kGood), good);
  EXPECT_EQ(text::parse_answer("```json\n" + codes::to_json(good) + "\n```"), good);
  EXPECT_THROW((void)text::parse_answer("Sure! The ego overtakes the truck."), Error);
}

TEST(Answer, MissingSamplesAreProblems) {
  // -1 speed samples are Psi's marker for invalid states; an LLM must fill every sample.
  std::string bad = kGood;
  bad.replace(bad.find("[0, 0, 0, 2, 2, 2, 2, 2, 2, 1]"), 30, "[0, 0, 0, 2, 2, 2, -1, 2, 2, 1]");
  EXPECT_FALSE(text::check_answer(bad).empty());
  EXPECT_THROW((void)text::parse_answer(bad), Error);
  EXPECT_TRUE(text::check_answer(kGood).empty());
}

TEST(Answer, ProblemsNameTheParserErrorOrTheRule) {
  const auto unreadable = text::check_answer("Sure! The ego overtakes the truck.");
  ASSERT_EQ(unreadable.size(), 1u);
  EXPECT_EQ(unreadable[0].rfind("the answer could not be read: ", 0), 0u) << unreadable[0];
  // A left turn without an intersection (Map[4] = -1).
  const auto rule = text::check_answer(
      "Vehicle Code:\n- 'V1': [-1, 0, 0, 4, 3, 2, 2, 3, 4, 2]\nMap Code:\n- 'Map': [1, 1, 0, 0, -1, 1]\n"
      "Interaction Code:\n- 'I1': [0, 0, 0, 0, 0] | [0, 0, 0, 0, 0]\n");
  ASSERT_FALSE(rule.empty());
  EXPECT_NE(rule[0].find("turn_needs_intersection"), std::string::npos) << rule[0];
}

TEST(Answer, FewShotAnswersPassTheirOwnCheck) {
  for (const auto& ex : text::few_shot_examples()) EXPECT_TRUE(text::check_answer(ex.answer).empty()) << ex.answer;
}
