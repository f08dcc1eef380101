// The LLM path through a scripted client: the conversation sent, a good answer, a wrong-then-right
// answer (the repair round), a rule broken twice, a JSON answer, a client that fails, and the
// path as the pipeline's text::Interpreter.
#include "interacttraj/llm/interpreter.h"

#include <gtest/gtest.h>

#include "interacttraj/codes/text_format.h"
#include "interacttraj/core/error.h"
#include "interacttraj/llm/fake_client.h"
#include "interacttraj/pipeline/pipeline.h"
#include "interacttraj/text/prompt.h"
#include "test_util/answers.h"

using namespace itraj;

namespace {

const char* const kGood = test::kGoodAnswer;

// Breaks a rule: a left turn without an intersection (Map[4] = -1).
const char* kTurnWithoutIntersection =
    "Vehicle Code:\n"
    "- 'V1': [-1, 0, 0, 4, 3, 2, 2, 3, 4, 2]\n"
    "Map Code:\n"
    "- 'Map': [1, 1, 0, 0, -1, 1]\n"
    "Interaction Code:\n"
    "- 'I1': [0, 0, 0, 0, 0] | [0, 0, 0, 0, 0]\n";

}  // namespace

TEST(Messages, SystemThenExamplesThenTheQuery) {
  const auto m = llm::build_messages("The ego turns left.");
  const auto examples = text::few_shot_examples();
  ASSERT_EQ(examples.size(), 3u);
  ASSERT_EQ(m.size(), 1u + 2u * examples.size() + 1u);
  EXPECT_EQ(m[0].role, "system");
  EXPECT_EQ(m[0].content, text::build_prompt());
  for (size_t e = 0; e < examples.size(); ++e) {
    EXPECT_EQ(m[1 + 2 * e], llm::user_message(text::user_prompt(examples[e].description)));
    EXPECT_EQ(m[2 + 2 * e], llm::assistant_message(examples[e].answer));
  }
  EXPECT_EQ(m.back().role, "user");
  EXPECT_EQ(m.back().content, text::user_prompt("The ego turns left."));
  EXPECT_EQ(m.back().content.rfind("Query: The ego turns left.", 0), 0u);
  const auto bare = llm::build_messages("x", {}, /*few_shot=*/false);
  ASSERT_EQ(bare.size(), 2u);
  EXPECT_EQ(bare[0], llm::system_message(text::build_prompt()));
  EXPECT_EQ(bare[1], llm::user_message(text::user_prompt("x")));
}

TEST(Messages, FollowTheCodeOptions) {
  codes::CodeOptions eight;
  eight.num_regions = 8;
  const auto m = llm::build_messages("x", eight);
  EXPECT_EQ(m[0].content, text::build_prompt(eight));
  EXPECT_NE(m[0].content, text::build_prompt());
  EXPECT_EQ(m[2].content, text::few_shot_examples(eight)[0].answer);
}

TEST(LlmInterpreter, GoodAnswerGivesItsCodes) {
  llm::FakeLlmClient client(std::vector<std::string>{kGood});
  llm::RepairReport rep;
  const auto r = llm::interpret_with_llm(client, "The ego overtakes a slow truck.", {}, true, &rep);
  EXPECT_EQ(r.codes, codes::parse_text(kGood));
  EXPECT_TRUE(r.findings.empty());
  EXPECT_EQ(rep.calls, 1);
  EXPECT_FALSE(rep.repaired);
  // The conversation sent is build_messages' (system prompt, 3 examples, the query).
  ASSERT_EQ(client.calls().size(), 1u);
  EXPECT_EQ(client.calls()[0], llm::build_messages("The ego overtakes a slow truck."));
  EXPECT_EQ(r.notes.front(), "codes from fake");
}

TEST(LlmInterpreter, WrongThenRightAnswerIsRepaired) {
  // First answer: not in the format at all; second: correct.
  llm::FakeLlmClient client(std::vector<std::string>{"Sure! The ego overtakes the truck.", kGood});
  llm::RepairReport rep;
  const auto r = llm::interpret_with_llm(client, "The ego overtakes a slow truck.", {}, false, &rep);
  EXPECT_EQ(r.codes, codes::parse_text(kGood));
  EXPECT_EQ(rep.calls, 2);
  EXPECT_TRUE(rep.repaired);
  ASSERT_EQ(rep.first_errors.size(), 1u);
  EXPECT_NE(rep.first_errors[0].find("the answer could not be read"), std::string::npos) << rep.first_errors[0];
  // The repair round sent the first answer back with the errors.
  ASSERT_EQ(client.calls().size(), 2u);
  const auto& second = client.calls()[1];
  ASSERT_EQ(second.size(), 2u + 2u);  // system, query, the wrong answer, the repair request
  EXPECT_EQ(second[2].role, "assistant");
  EXPECT_EQ(second[2].content, "Sure! The ego overtakes the truck.");
  EXPECT_EQ(second[3].role, "user");
  EXPECT_NE(second[3].content.find("could not be read"), std::string::npos);
  bool noted = false;
  for (const auto& n : r.notes) noted = noted || n.find("repaired") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(LlmInterpreter, RuleBrokenThenFixed) {
  llm::FakeLlmClient client(std::vector<std::string>{kTurnWithoutIntersection, kGood});
  llm::RepairReport rep;
  const auto r = llm::interpret_with_llm(client, "x", {}, false, &rep);
  EXPECT_TRUE(rep.repaired);
  ASSERT_FALSE(rep.first_errors.empty());
  EXPECT_NE(rep.first_errors[0].find("turn_needs_intersection"), std::string::npos) << rep.first_errors[0];
  EXPECT_TRUE(r.findings.empty());
}

TEST(LlmInterpreter, RuleBrokenTwiceThrows) {
  llm::FakeLlmClient client(std::vector<std::string>{kTurnWithoutIntersection, kTurnWithoutIntersection});
  llm::RepairReport rep;
  EXPECT_THROW((void)llm::interpret_with_llm(client, "The ego turns left.", {}, false, &rep), Error);
  EXPECT_EQ(rep.calls, 2);
  EXPECT_FALSE(rep.final_errors.empty());
}

TEST(LlmInterpreter, JsonAnswerIsAccepted) {
  const std::string json = "```json\n" + codes::to_json(codes::parse_text(kGood)) + "\n```";
  llm::FakeLlmClient client(std::vector<std::string>{json});
  const auto r = llm::interpret_with_llm(client, "x", {}, false);
  EXPECT_EQ(r.codes, codes::parse_text(kGood));
}

TEST(LlmInterpreter, ClientErrorsPassThrough) {
  llm::FakeLlmClient client([](const std::vector<llm::ChatMessage>&) -> std::string {
    throw Error("could not connect (is the server running, and is base_url right?)");
  });
  try {
    (void)llm::interpret_with_llm(client, "x");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("could not connect"), std::string::npos);
  }
}

// The LLM path as the pipeline's interpreter: the scene is drawn from the model's codes (not the
// offline interpreter's), and the conversation is the one interpret_with_llm sends.
TEST(LlmInterpreter, PipelineDrawsTheModelsCodes) {
  llm::FakeLlmClient client(std::vector<std::string>{kGood});
  const pipeline::PipelineOptions options;
  const auto r = pipeline::scene_from_text("The ego overtakes a slow truck.", options,
                                           llm::make_interpreter(client, options.codes, /*few_shot=*/false));
  EXPECT_EQ(r.interpretation.codes, codes::parse_text(kGood));
  EXPECT_EQ(r.generated.requested, codes::parse_text(kGood));
  EXPECT_EQ(r.interpretation.notes.front(), "codes from fake");
  ASSERT_EQ(client.calls().size(), 1u);
  EXPECT_EQ(client.calls()[0], llm::build_messages("The ego overtakes a slow truck.", options.codes, false));
  EXPECT_EQ(static_cast<int>(r.generated.scene.agents.size()), 2);
}
