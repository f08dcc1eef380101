// One repair round: ask, check the answer, and when it fails send the errors back once.
//
// The paper parses GPT-4's answer into codes; an answer that does not parse or breaks a rule of
// the prompt is not thrown away at once but returned to the model with the list of what is wrong
// (the check is the codes parser + validator, given by the caller). Exactly one repair round:
// a model that fails twice is reported, not asked forever.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "interacttraj/llm/client.h"

namespace itraj::llm {

/// Returns the problems of an answer, one sentence each; empty when the answer is acceptable.
/// A check may also throw itraj::Error: its message then counts as the one problem.
using AnswerCheck = std::function<std::vector<std::string>(const std::string& answer)>;

/// What complete_with_repair did (filled in also when it throws).
struct RepairReport {
  int calls = 0;                          ///< complete() calls made: 1 or 2
  bool repaired = false;                  ///< the first answer failed and the second passed
  std::string first_answer;               ///< the model's first answer
  std::vector<std::string> first_errors;  ///< check(first_answer); empty when it passed
  std::string final_answer;               ///< the answer returned (or the last one, on failure)
  std::vector<std::string> final_errors;  ///< check(final_answer); non-empty only on failure
};

/// The user message of the repair round: lists `errors` and asks for a corrected answer in the
/// same format and nothing else.
[[nodiscard]] std::string repair_request(const std::vector<std::string>& errors);

/// Asks `client` once; returns the answer when check(answer) is empty. Otherwise appends the
/// answer (role "assistant") and repair_request(errors) (role "user") to the conversation, asks
/// once more and returns the second answer if it passes. Throws itraj::Error listing the errors
/// that remain when the second answer fails too (and passes on the client's own errors).
/// `report` may be null.
[[nodiscard]] std::string complete_with_repair(LlmClient& client, std::vector<ChatMessage> messages,
                                               const AnswerCheck& check, RepairReport* report = nullptr);

}  // namespace itraj::llm
