// A scripted LlmClient for tests (of this module and of every module that talks to a model):
// it answers from a list, or through a function, and records every conversation it was sent.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "interacttraj/llm/client.h"

namespace itraj::llm {

class FakeLlmClient : public LlmClient {
 public:
  using Responder = std::function<std::string(const std::vector<ChatMessage>& messages)>;

  /// Answers answers[0], answers[1], ... in order, one per complete() call; a call after the
  /// last answer throws itraj::Error ("script exhausted").
  explicit FakeLlmClient(std::vector<std::string> answers, std::string name = "fake");
  /// Answers whatever `responder` returns for the messages (it may throw itraj::Error to
  /// simulate a failing model).
  explicit FakeLlmClient(Responder responder, std::string name = "fake");

  std::string complete(const std::vector<ChatMessage>& messages) override;
  [[nodiscard]] std::string name() const override { return name_; }

  /// Appends an answer to the script.
  void push_answer(std::string answer) { answers_.push_back(std::move(answer)); }
  /// Every conversation received, in call order (also those of calls that threw).
  [[nodiscard]] const std::vector<std::vector<ChatMessage>>& calls() const { return calls_; }
  /// Scripted answers not given yet (0 with a responder).
  [[nodiscard]] std::size_t remaining() const { return answers_.size() - next_; }

 private:
  std::vector<std::string> answers_;
  std::size_t next_ = 0;
  Responder responder_;
  std::string name_;
  std::vector<std::vector<ChatMessage>> calls_;
};

}  // namespace itraj::llm
