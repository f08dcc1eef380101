// The abstract "prompt in, text out" interface every language model sits behind.
//
// llm::build_messages (interpreter.h) turns the text module's prompt into a list of chat
// messages, a client turns it into the model's answer, and text::parse_answer reads the answer. Implementations: OpenAiClient
// (openai_client.h, any OpenAI-compatible HTTP endpoint) and FakeLlmClient (fake_client.h,
// scripted answers for tests). The offline interpreter does not go through this interface: it
// turns text into codes directly.
#pragma once

#include <string>
#include <vector>

namespace itraj::llm {

/// One chat message. role is "system", "user" or "assistant" (the OpenAI roles); content is
/// UTF-8 text.
struct ChatMessage {
  std::string role;
  std::string content;

  bool operator==(const ChatMessage& other) const { return role == other.role && content == other.content; }
};

[[nodiscard]] inline ChatMessage system_message(std::string content) { return {"system", std::move(content)}; }
[[nodiscard]] inline ChatMessage user_message(std::string content) { return {"user", std::move(content)}; }
[[nodiscard]] inline ChatMessage assistant_message(std::string content) { return {"assistant", std::move(content)}; }

/// A language model: the conversation so far in, the model's next answer (its text only) out.
class LlmClient {
 public:
  virtual ~LlmClient();

  /// The model's answer to `messages` (in order, oldest first). Throws itraj::Error when no
  /// answer could be had (network, HTTP or protocol errors, a truncated answer); the message
  /// says what was expected and what was found, and never contains a secret.
  virtual std::string complete(const std::vector<ChatMessage>& messages) = 0;

  /// A short human-readable description for logs and reports, e.g.
  /// "openai-compatible gpt-4o @ https://api.openai.com/v1". Never contains a secret.
  [[nodiscard]] virtual std::string name() const = 0;
};

}  // namespace itraj::llm
