// The LLM path: description -> prompt (text/prompt.h) -> any llm::LlmClient -> answer -> codes,
// with one repair round (llm/repair.h) when the answer does not parse or breaks a rule.
#pragma once

#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"
#include "interacttraj/llm/client.h"
#include "interacttraj/llm/repair.h"
#include "interacttraj/text/interpreter.h"

namespace itraj::text {

/// The codes of a model's answer: the prompt's answer format (codes::parse_text), or, when the
/// answer has no "Vehicle Code" block but holds a JSON object with "map_code", codes::parse_json.
/// Every sample must be filled (no -1 samples). Throws itraj::Error naming the line and field.
[[nodiscard]] codes::SceneCodes parse_answer(const std::string& answer,
                                             const codes::CodeOptions& options = {});

/// The problems of an answer, one sentence each: the parser's error, or every violation of
/// codes::validate_codes. Empty when the answer is acceptable. The check of the repair round.
[[nodiscard]] std::vector<std::string> check_answer(const std::string& answer,
                                                    const codes::CodeOptions& options = {});

/// Sends build_messages(description, options, few_shot) to `client` through
/// llm::complete_with_repair with check_answer as the check (one repair round), and returns the
/// answer's codes with their validator findings (empty on success) and notes naming the client
/// and whether the repair round was used. Throws itraj::Error when the client fails (network,
/// HTTP, no base URL) or when the second answer is still wrong; `report` (may be null) is filled
/// in either way.
[[nodiscard]] InterpretResult interpret_with_llm(llm::LlmClient& client, const std::string& description,
                                                 const codes::CodeOptions& options = {},
                                                 bool few_shot = true,
                                                 llm::RepairReport* report = nullptr);

}  // namespace itraj::text
