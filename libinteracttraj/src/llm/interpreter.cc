// The LLM path: prompt -> client -> answer -> codes, with one repair round.
#include "interacttraj/llm/interpreter.h"

#include <cctype>

#include "interacttraj/codes/validate.h"
#include "interacttraj/core/error.h"
#include "interacttraj/text/answer.h"
#include "interacttraj/text/prompt.h"

namespace itraj::llm {

std::vector<ChatMessage> build_messages(const std::string& description, const codes::CodeOptions& options,
                                        bool few_shot) {
  std::vector<ChatMessage> m;
  m.push_back(system_message(text::build_prompt(options)));
  if (few_shot) {
    for (const auto& ex : text::few_shot_examples(options)) {
      m.push_back(user_message(text::user_prompt(ex.description)));
      m.push_back(assistant_message(ex.answer));
    }
  }
  m.push_back(user_message(text::user_prompt(description)));
  return m;
}

text::InterpretResult interpret_with_llm(LlmClient& client, const std::string& description,
                                         const codes::CodeOptions& options, bool few_shot, RepairReport* report) {
  options.validate();
  bool blank = true;
  for (char ch : description) blank = blank && std::isspace(static_cast<unsigned char>(ch));
  ITRAJ_CHECK(!blank, "interpret: the description is empty; expected an English sentence");
  RepairReport local;
  RepairReport* rep = report ? report : &local;
  const auto check = [&](const std::string& a) { return text::check_answer(a, options); };
  const std::string answer = complete_with_repair(client, build_messages(description, options, few_shot), check, rep);
  text::InterpretResult r;
  r.codes = text::parse_answer(answer, options);
  r.findings = codes::validate_codes(r.codes, options, false);
  r.notes.push_back("codes from " + client.name());
  if (rep->repaired) {
    r.notes.push_back(
        format("the first answer had %zu problem(s) and was repaired in the repair round:", rep->first_errors.size()));
    for (const auto& e : rep->first_errors) r.notes.push_back("  " + e);
  }
  for (size_t i = 0; i < r.codes.vehicles.size(); ++i)
    r.labels.push_back(i == 0 ? "the ego" : "V" + std::to_string(i + 1));
  return r;
}

text::Interpreter make_interpreter(LlmClient& client, const codes::CodeOptions& options, bool few_shot) {
  return [&client, options, few_shot](const std::string& description) {
    return interpret_with_llm(client, description, options, few_shot);
  };
}

}  // namespace itraj::llm
