// An LlmClient for any OpenAI-compatible chat endpoint: OpenAI itself, vLLM's OpenAI server, a
// llama.cpp server, Ollama (docs/llm.md shows each). It POSTs {base_url}/chat/completions over
// libcurl and returns choices[0].message.content.
//
// The API key is a secret: it goes into the Authorization header and nowhere else. It is never
// printed, logged or written, and every error message and describe() is scrubbed of it.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "interacttraj/llm/client.h"

namespace itraj::llm {

struct OpenAiOptions {
  /// The API root, up to and including the version: "https://api.openai.com/v1",
  /// "http://127.0.0.1:8080/v1". A trailing '/' is ignored, and so is a trailing
  /// "/chat/completions" (some users paste the full endpoint). http:// or https:// only.
  std::string base_url;
  /// The model name the server expects ("gpt-4o", the vLLM --served-model-name, an Ollama tag
  /// such as "llama3.1:8b"; a llama.cpp server accepts any non-empty name).
  std::string model;
  /// Sent as "Authorization: Bearer <api_key>"; empty = no Authorization header (llama.cpp,
  /// Ollama and a local vLLM need none).
  std::string api_key;

  double timeout_s = 60;          ///< whole request, per attempt [s]
  double connect_timeout_s = 10;  ///< TCP/TLS connect, per attempt [s]
  /// Retries after the first attempt, for HTTP 408, 429, 5xx and for connection errors, timeouts
  /// and bodies cut short in transfer. Other 4xx and bad answers are not retried.
  int max_retries = 3;
  double backoff_initial_s = 1.0;  ///< wait before retry k (k = 1, 2, ...): initial * 2^(k-1) ...
  double backoff_max_s = 20;       ///< ... capped here; a server's Retry-After (seconds) is honoured, capped here too

  double temperature = 0;  ///< sampling temperature; < 0 = leave the field out (server default)
  int max_tokens = 2048;   ///< answer length limit; <= 0 = leave the field out
  /// finish_reason "length" (the answer hit max_tokens) is an error by default, since a cut-off
  /// answer is not the answer the prompt asked for; true returns the partial text instead.
  bool allow_truncated_answer = false;

  /// More request headers (e.g. "OpenAI-Organization"). Their values are treated as secrets too:
  /// describe() shows only the names. "Authorization" here replaces the Bearer header.
  std::map<std::string, std::string> extra_headers;
  /// More request fields, as a JSON object text merged into the body, e.g. R"({"seed": 7})" or
  /// Ollama's R"({"options": {"num_ctx": 8192}})". Empty = none. Fields named here override ours.
  std::string extra_body_json;

  /// Called before each retry with a one-line reason ("HTTP 429; retry 1 of 3 in 2.0 s"), for apps
  /// that want to show progress. Never contains a secret. Null = silent.
  std::function<void(const std::string& message)> on_retry;

  /// `defaults` with base_url from ITRAJ_LLM_BASE_URL (else OPENAI_BASE_URL), model from
  /// ITRAJ_LLM_MODEL and api_key from ITRAJ_LLM_API_KEY (else OPENAI_API_KEY). Unset or empty
  /// variables leave the default as it is.
  [[nodiscard]] static OpenAiOptions from_env(OpenAiOptions defaults);
  /// from_env(OpenAiOptions{}).
  [[nodiscard]] static OpenAiOptions from_env();

  /// One line for logs: every field, with the key shown only as "<set>" or "<none>" and the
  /// extra header values masked.
  [[nodiscard]] std::string describe() const;
};

class OpenAiClient : public LlmClient {
 public:
  /// Validates the options (throws itraj::Error naming the bad field). Initialises libcurl once
  /// per process. One client may be used from several threads at once.
  explicit OpenAiClient(OpenAiOptions options);

  /// POSTs {model, messages, temperature, max_tokens, stream: false} to endpoint() and returns
  /// choices[0].message.content. Retries as OpenAiOptions says; throws itraj::Error naming the
  /// endpoint, the number of attempts and what was expected vs found (HTTP status and the
  /// server's error message; a body that is not JSON or is cut off; a JSON body without
  /// choices[0].message.content; a timeout; a truncated answer).
  std::string complete(const std::vector<ChatMessage>& messages) override;

  /// "openai-compatible <model> @ <base_url>".
  [[nodiscard]] std::string name() const override;

  /// {base_url}/chat/completions.
  [[nodiscard]] const std::string& endpoint() const { return endpoint_; }
  [[nodiscard]] const OpenAiOptions& options() const { return options_; }

 private:
  OpenAiOptions options_;
  std::string endpoint_;
  std::string display_endpoint_;  // endpoint_ without any user:password@ part
};

}  // namespace itraj::llm
