// A model's answer -> codes, and its problems for the repair round.
#include "interacttraj/text/answer.h"

#include "interacttraj/codes/text_format.h"
#include "interacttraj/codes/validate.h"
#include "interacttraj/core/error.h"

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
  for (const auto& v : codes::validate_codes(c, options, /*allow_missing_samples=*/false))
    problems.push_back(v.to_string());
  return problems;
}

}  // namespace itraj::text
