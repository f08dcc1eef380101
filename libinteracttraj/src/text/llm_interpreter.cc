// The LLM path: prompt -> client -> answer -> codes, with one repair round.
#include "interacttraj/text/llm_interpreter.h"

#include <cctype>

#include "interacttraj/codes/text_format.h"
#include "interacttraj/codes/validate.h"
#include "interacttraj/core/error.h"
#include "interacttraj/text/prompt.h"

namespace itraj::text {

codes::SceneCodes parse_answer(const std::string& answer, const codes::CodeOptions& options) {
  codes::ParseOptions po;
  po.allow_missing_samples = false;
  const bool has_blocks = answer.find("Vehicle Code") != std::string::npos ||
                          answer.find("vehicle code") != std::string::npos ||
                          answer.find("Actor Vector") != std::string::npos;
  if (!has_blocks && answer.find("\"map_code\"") != std::string::npos) return codes::parse_json(answer, options, po);
  return codes::parse_text(answer, options, po);
}

std::vector<std::string> check_answer(const std::string& answer, const codes::CodeOptions& options) {
  std::vector<std::string> problems;
  codes::SceneCodes c;
  try {
    c = parse_answer(answer, options);
  } catch (const Error& e) {
    problems.push_back(std::string("the answer could not be read: ") + e.what());
    return problems;
  }
  for (const auto& v : codes::validate_codes(c, options, /*allow_missing_samples=*/false)) problems.push_back(v.to_string());
  return problems;
}

InterpretResult interpret_with_llm(llm::LlmClient& client, const std::string& description,
                                   const codes::CodeOptions& options, bool few_shot, llm::RepairReport* report) {
  options.validate();
  bool blank = true;
  for (char ch : description) blank = blank && std::isspace(static_cast<unsigned char>(ch));
  ITRAJ_CHECK(!blank, "interpret: the description is empty; expected an English sentence");
  llm::RepairReport local;
  llm::RepairReport* rep = report ? report : &local;
  const auto check = [&](const std::string& a) { return check_answer(a, options); };
  const std::string answer =
      llm::complete_with_repair(client, build_messages(description, options, few_shot), check, rep);
  InterpretResult r;
  r.codes = parse_answer(answer, options);
  r.findings = codes::validate_codes(r.codes, options, false);
  r.notes.push_back("codes from " + client.name());
  if (rep->repaired) {
    r.notes.push_back(format("the first answer had %zu problem(s) and was repaired in the repair round:",
                             rep->first_errors.size()));
    for (const auto& e : rep->first_errors) r.notes.push_back("  " + e);
  }
  for (size_t i = 0; i < r.codes.vehicles.size(); ++i) r.labels.push_back(i == 0 ? "the ego" : "V" + std::to_string(i + 1));
  return r;
}

}  // namespace itraj::text
