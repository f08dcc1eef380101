#include "interacttraj/llm/repair.h"

#include "interacttraj/core/error.h"

namespace itraj::llm {
namespace {

std::vector<std::string> run_check(const AnswerCheck& check, const std::string& answer) {
  try {
    return check(answer);
  } catch (const Error& e) {
    return {e.what()};
  }
}

std::string bullet_list(const std::vector<std::string>& errors) {
  std::string out;
  for (const auto& e : errors) out += "- " + e + "\n";
  return out;
}

}  // namespace

std::string repair_request(const std::vector<std::string>& errors) {
  return "Your answer has " + std::to_string(errors.size()) + (errors.size() == 1 ? " error" : " errors") + ":\n" +
         bullet_list(errors) +
         "Please give the corrected answer in exactly the same format as before, fixing every error "
         "listed, and nothing else.";
}

std::string complete_with_repair(LlmClient& client, std::vector<ChatMessage> messages, const AnswerCheck& check,
                                 RepairReport* report) {
  ITRAJ_CHECK(check != nullptr, "complete_with_repair: the check function is empty");
  RepairReport local;
  RepairReport& rep = report != nullptr ? *report : local;
  rep = RepairReport{};

  rep.calls = 1;
  rep.first_answer = client.complete(messages);
  rep.first_errors = run_check(check, rep.first_answer);
  rep.final_answer = rep.first_answer;
  if (rep.first_errors.empty()) return rep.final_answer;

  messages.push_back(assistant_message(rep.first_answer));
  messages.push_back(user_message(repair_request(rep.first_errors)));
  rep.calls = 2;
  rep.final_answer = client.complete(messages);
  rep.final_errors = run_check(check, rep.final_answer);
  if (rep.final_errors.empty()) {
    rep.repaired = true;
    return rep.final_answer;
  }
  std::string answer = rep.final_answer.substr(0, 300);
  if (rep.final_answer.size() > 300) answer += "...";
  ITRAJ_FAIL(
      "the answer of %s failed the check twice (%zu error%s in the first answer, sent back once for repair); "
      "expected an answer that passes, found %zu remaining error%s:\n%sthe second answer was:\n%s",
      client.name().c_str(), rep.first_errors.size(), rep.first_errors.size() == 1 ? "" : "s", rep.final_errors.size(),
      rep.final_errors.size() == 1 ? "" : "s", bullet_list(rep.final_errors).c_str(), answer.c_str());
}

}  // namespace itraj::llm
