// complete_with_repair: with the scripted fake, and end to end against the in-process server
// (wrong format first, right format second), and FakeLlmClient itself.
#include "interacttraj/llm/repair.h"

#include <gtest/gtest.h>

#include "interacttraj/core/error.h"
#include "interacttraj/llm/fake_client.h"
#include "interacttraj/llm/openai_client.h"
#include "llm/test_server.h"

namespace itraj::llm {
namespace {

using itraj::test::completion_body;
using itraj::test::TestServer;

// A stand-in for the codes parser + validator: an answer must be one line "Map: [a, b]" with
// a, b in {1, 2, 3, 4}. Each broken rule is one error.
std::vector<std::string> check_map_line(const std::string& answer) {
  std::vector<std::string> errors;
  int a = 0, b = 0;
  char close = 0;
  if (std::sscanf(answer.c_str(), "Map: [%d, %d%c", &a, &b, &close) != 3 || close != ']') {
    return {"expected one line 'Map: [a, b]', found '" + answer + "'"};
  }
  if (a < 1 || a > 4) errors.push_back("Map[0] must be in 1..4, found " + std::to_string(a));
  if (b < 1 || b > 4) errors.push_back("Map[1] must be in 1..4, found " + std::to_string(b));
  return errors;
}

const std::vector<ChatMessage> kPrompt = {system_message("Answer with the map code."),
                                          user_message("A two-lane road.")};

TEST(CompleteWithRepair, PassingFirstAnswerMakesOneCall) {
  FakeLlmClient fake({"Map: [2, 2]"});
  RepairReport report;
  EXPECT_EQ(complete_with_repair(fake, kPrompt, check_map_line, &report), "Map: [2, 2]");
  EXPECT_EQ(fake.calls().size(), 1u);
  EXPECT_EQ(fake.calls()[0], kPrompt);
  EXPECT_EQ(report.calls, 1);
  EXPECT_FALSE(report.repaired);
  EXPECT_TRUE(report.first_errors.empty());
  EXPECT_TRUE(report.final_errors.empty());
}

TEST(CompleteWithRepair, FailingAnswerIsSentBackOnceWithItsErrors) {
  FakeLlmClient fake({"Map: [7, 0]", "Map: [3, 1]"});
  RepairReport report;
  EXPECT_EQ(complete_with_repair(fake, kPrompt, check_map_line, &report), "Map: [3, 1]");
  ASSERT_EQ(fake.calls().size(), 2u);
  // The second conversation is the prompt, the wrong answer, and the errors.
  const auto& second = fake.calls()[1];
  ASSERT_EQ(second.size(), 4u);
  EXPECT_EQ(second[0], kPrompt[0]);
  EXPECT_EQ(second[1], kPrompt[1]);
  EXPECT_EQ(second[2], assistant_message("Map: [7, 0]"));
  EXPECT_EQ(second[3].role, "user");
  EXPECT_EQ(second[3].content, repair_request({"Map[0] must be in 1..4, found 7", "Map[1] must be in 1..4, found 0"}));
  EXPECT_NE(second[3].content.find("has 2 errors:\n- Map[0] must be in 1..4, found 7\n- Map[1]"), std::string::npos);
  EXPECT_NE(second[3].content.find("same format"), std::string::npos);
  EXPECT_EQ(report.calls, 2);
  EXPECT_TRUE(report.repaired);
  EXPECT_EQ(report.first_answer, "Map: [7, 0]");
  EXPECT_EQ(report.first_errors.size(), 2u);
}

TEST(CompleteWithRepair, FailingTwiceThrowsListingTheRemainingErrors) {
  FakeLlmClient fake({"Map: [7, 2]", "Map: [2, 9]", "never asked"});
  RepairReport report;
  std::string msg;
  try {
    (void)complete_with_repair(fake, kPrompt, check_map_line, &report);
    ADD_FAILURE() << "expected an itraj::Error";
  } catch (const Error& e) {
    msg = e.what();
  }
  EXPECT_EQ(fake.calls().size(), 2u);  // exactly one repair round
  EXPECT_EQ(fake.remaining(), 1u);
  EXPECT_NE(msg.find("failed the check twice"), std::string::npos) << msg;
  EXPECT_NE(msg.find("- Map[1] must be in 1..4, found 9"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("found 7"), std::string::npos) << msg;  // the first answer's error was fixed
  EXPECT_NE(msg.find("Map: [2, 9]"), std::string::npos) << msg;
  EXPECT_EQ(report.calls, 2);
  EXPECT_FALSE(report.repaired);
  EXPECT_EQ(report.final_answer, "Map: [2, 9]");
  ASSERT_EQ(report.final_errors.size(), 1u);
}

TEST(CompleteWithRepair, ACheckThatThrowsCountsAsOneError) {
  // A parser that throws itraj::Error on bad input can be used as the check directly.
  FakeLlmClient fake({"garbage", "Map: [1, 1]"});
  auto throwing_check = [](const std::string& answer) -> std::vector<std::string> {
    if (answer == "garbage") ITRAJ_FAIL("line 1: expected 'Map:', found 'garbage'");
    return {};
  };
  EXPECT_EQ(complete_with_repair(fake, kPrompt, throwing_check), "Map: [1, 1]");
  ASSERT_EQ(fake.calls().size(), 2u);
  EXPECT_NE(fake.calls()[1][3].content.find("- line 1: expected 'Map:', found 'garbage'"), std::string::npos);
}

TEST(CompleteWithRepair, ClientErrorsPassThrough) {
  FakeLlmClient fake(std::vector<std::string>{});
  std::string msg;
  try {
    (void)complete_with_repair(fake, kPrompt, check_map_line);
  } catch (const Error& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("script exhausted"), std::string::npos) << msg;
}

TEST(CompleteWithRepair, OverHttpWrongFormatFirstRightFormatSecond) {
  TestServer server([](int index, const httplib::Request&, httplib::Response& res) {
    res.set_content(completion_body(index == 0 ? "The map code is two lanes." : "Map: [2, 2]"), "application/json");
  });
  OpenAiOptions o;
  o.base_url = server.base_url();
  o.model = "test-model";
  o.max_retries = 0;
  OpenAiClient client(o);
  RepairReport report;
  EXPECT_EQ(complete_with_repair(client, kPrompt, check_map_line, &report), "Map: [2, 2]");
  EXPECT_TRUE(report.repaired);
  ASSERT_EQ(server.request_count(), 2);
  const auto second = server.recorded()[1].json();
  ASSERT_EQ(second["messages"].size(), 4u);
  EXPECT_EQ(second["messages"][2]["role"], "assistant");
  EXPECT_EQ(second["messages"][2]["content"], "The map code is two lanes.");
  EXPECT_EQ(second["messages"][3]["role"], "user");
  const std::string repair = second["messages"][3]["content"];
  EXPECT_NE(repair.find("expected one line 'Map: [a, b]', found 'The map code is two lanes.'"), std::string::npos)
      << repair;
}

TEST(CompleteWithRepair, OverHttpRuleBreakingTwiceIsAnError) {
  TestServer server([](int index, const httplib::Request&, httplib::Response& res) {
    res.set_content(completion_body(index == 0 ? "Map: [5, 2]" : "Map: [5, 5]"), "application/json");
  });
  OpenAiOptions o;
  o.base_url = server.base_url();
  o.model = "test-model";
  o.max_retries = 0;
  OpenAiClient client(o);
  std::string msg;
  try {
    (void)complete_with_repair(client, kPrompt, check_map_line);
  } catch (const Error& e) {
    msg = e.what();
  }
  EXPECT_EQ(server.request_count(), 2);
  EXPECT_NE(msg.find("- Map[0] must be in 1..4, found 5\n- Map[1] must be in 1..4, found 5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("openai-compatible test-model @ " + server.base_url()), std::string::npos) << msg;
}

// ---- FakeLlmClient -------------------------------------------------------------------------

TEST(FakeLlmClient, AnswersInOrderRecordsCallsAndReportsExhaustion) {
  FakeLlmClient fake({"one", "two"}, "scripted");
  EXPECT_EQ(fake.name(), "scripted");
  EXPECT_EQ(fake.complete({user_message("a")}), "one");
  fake.push_answer("three");
  EXPECT_EQ(fake.complete({user_message("b")}), "two");
  EXPECT_EQ(fake.complete({user_message("c")}), "three");
  EXPECT_EQ(fake.remaining(), 0u);
  try {
    (void)fake.complete({user_message("d")});
    ADD_FAILURE() << "expected an itraj::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("script exhausted: call 4, but only 3 answers scripted"), std::string::npos)
        << e.what();
  }
  ASSERT_EQ(fake.calls().size(), 4u);
  EXPECT_EQ(fake.calls()[1][0].content, "b");
  EXPECT_EQ(fake.calls()[3][0].content, "d");
}

TEST(FakeLlmClient, ResponderSeesTheMessages) {
  FakeLlmClient fake([](const std::vector<ChatMessage>& m) { return "echo " + m.back().content; });
  EXPECT_EQ(fake.complete({system_message("s"), user_message("hi")}), "echo hi");
  EXPECT_EQ(fake.calls().size(), 1u);
}

}  // namespace
}  // namespace itraj::llm
