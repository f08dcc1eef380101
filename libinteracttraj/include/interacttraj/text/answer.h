// Reading and checking a model's answer: the prompt's answer format (or JSON) -> codes, and the
// problems of an answer as the repair round sends them back. No network here: the LLM path that
// uses these is llm::interpret_with_llm (llm/interpreter.h).
#pragma once

#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"

namespace itraj::text {

/// The codes of a model's answer: the prompt's answer format (codes::parse_text), or, when the
/// answer has no "Vehicle Code" block but holds a JSON object with "map_code", codes::parse_json.
/// Every sample must be filled (no -1 samples). Throws itraj::Error naming the line and field.
[[nodiscard]] codes::SceneCodes parse_answer(const std::string& answer, const codes::CodeOptions& options = {});

/// The problems of an answer, one sentence each: the parser's error, or every violation of
/// codes::validate_codes. Empty when the answer is acceptable. The check of the repair round.
[[nodiscard]] std::vector<std::string> check_answer(const std::string& answer, const codes::CodeOptions& options = {});

}  // namespace itraj::text
