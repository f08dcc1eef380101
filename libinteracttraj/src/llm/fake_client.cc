#include "interacttraj/llm/fake_client.h"

#include "interacttraj/core/error.h"

namespace itraj::llm {

FakeLlmClient::FakeLlmClient(std::vector<std::string> answers, std::string name)
    : answers_(std::move(answers)), name_(std::move(name)) {}

FakeLlmClient::FakeLlmClient(Responder responder, std::string name)
    : responder_(std::move(responder)), name_(std::move(name)) {
  ITRAJ_CHECK(responder_ != nullptr, "FakeLlmClient: the responder is empty");
}

std::string FakeLlmClient::complete(const std::vector<ChatMessage>& messages) {
  calls_.push_back(messages);
  if (responder_) return responder_(messages);
  ITRAJ_CHECK(next_ < answers_.size(), "FakeLlmClient '%s': script exhausted: call %zu, but only %zu answer%s scripted",
              name_.c_str(), calls_.size(), answers_.size(), answers_.size() == 1 ? "" : "s");
  return answers_[next_++];
}

}  // namespace itraj::llm
