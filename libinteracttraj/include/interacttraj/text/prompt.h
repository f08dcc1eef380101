// The paper's interaction-aware prompt (appendix "LLM Prompt Details"), generated from the code
// book so that every number in it (bins, ranges, regions and their names, speed bins, sample
// interval, vehicle limit) is the one the extractor and the validator use. docs/prompt.md shows
// the default prompt in full and lists where and why it differs from the paper's.
#pragma once

#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"

namespace itraj::text {

/// The system prompt: the role, the desired answer format, the meaning of every code dimension,
/// the traffic rules, the interaction nomenclature and the generation rules of the three codes.
[[nodiscard]] std::string build_prompt(const codes::CodeOptions& options = {});

/// A worked example: a description and the full answer (Summary, Explanation and the three code
/// blocks) that is correct under the options (tests run the codes validator on it).
struct FewShotExample {
  std::string description;
  codes::SceneCodes codes;
  std::string answer;
};

/// The few-shot examples (3): an overtake on a one-way road, a yield at an intersection and a
/// cut-in with a follower. Their codes come from the offline interpreter under `options`, so
/// they change with the options too.
[[nodiscard]] std::vector<FewShotExample> few_shot_examples(const codes::CodeOptions& options = {});

/// The user message for a description: "Query: <description>" plus the reminder to answer in the
/// format above.
[[nodiscard]] std::string user_prompt(const std::string& description);

// The conversation made of these (system prompt, few-shot pairs, the query) is
// llm::build_messages (llm/interpreter.h): the chat message type belongs to the optional llm module.

}  // namespace itraj::text
