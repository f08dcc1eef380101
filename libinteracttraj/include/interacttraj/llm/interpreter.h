// The LLM path of text -> codes: description -> the prompt's conversation (text/prompt.h) -> any
// LlmClient -> answer -> codes (text/answer.h), with one repair round (llm/repair.h) when the
// answer does not parse or breaks a rule. The offline interpreter (text/interpreter.h) needs none
// of this; the pipeline takes either as a text::Interpreter.
#pragma once

#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/llm/client.h"
#include "interacttraj/llm/repair.h"
#include "interacttraj/text/interpreter.h"

namespace itraj::llm {

/// The conversation to send: the system prompt (text::build_prompt), then (when few_shot) one
/// user/assistant pair per text::few_shot_examples entry, then text::user_prompt(description).
[[nodiscard]] std::vector<ChatMessage> build_messages(const std::string& description,
                                                      const codes::CodeOptions& options = {}, bool few_shot = true);

/// Sends build_messages(description, options, few_shot) to `client` through complete_with_repair
/// with text::check_answer as the check (one repair round), and returns the answer's codes with
/// their validator findings (empty on success) and notes naming the client and whether the repair
/// round was used. Throws itraj::Error when the client fails (network, HTTP, no base URL) or when
/// the second answer is still wrong; `report` (may be null) is filled in either way.
[[nodiscard]] text::InterpretResult interpret_with_llm(LlmClient& client, const std::string& description,
                                                       const codes::CodeOptions& options = {}, bool few_shot = true,
                                                       RepairReport* report = nullptr);

/// interpret_with_llm(client, description, options, few_shot) as a text::Interpreter, for
/// pipeline::scene_from_text. `client` is held by reference: it must outlive the result.
[[nodiscard]] text::Interpreter make_interpreter(LlmClient& client, const codes::CodeOptions& options = {},
                                                 bool few_shot = true);

}  // namespace itraj::llm
