#include "interacttraj/llm/openai_client.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <thread>

#include "interacttraj/core/error.h"
#include "llm/http_post.h"

namespace itraj::llm {
namespace {

using nlohmann::json;

// The fixed hint appended to every request error, so that the reader knows where to look.
constexpr const char* kExpectation = "expected HTTP 200 with an OpenAI chat completion";

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// "http://user:pass@host/..." -> "http://host/...": credentials in a URL are secrets as well.
std::string without_userinfo(const std::string& url) {
  const size_t scheme = url.find("://");
  if (scheme == std::string::npos) return url;
  const size_t host_start = scheme + 3;
  const size_t path_start = url.find('/', host_start);
  const size_t at = url.rfind('@', path_start == std::string::npos ? std::string::npos : path_start);
  if (at == std::string::npos || at < host_start) return url;
  return url.substr(0, host_start) + url.substr(at + 1);
}

std::string replace_all(std::string text, const std::string& what, const std::string& with) {
  if (what.empty()) return text;
  for (size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + with.size())) {
    text.replace(pos, what.size(), with);
  }
  return text;
}

// At most `limit` bytes of `text`, on one line, for an error message.
std::string snippet(const std::string& text, size_t limit = 200) {
  std::string out;
  for (size_t i = 0; i < text.size() && i < limit; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    out += (c == '\n' || c == '\r' || c == '\t') ? ' ' : (c < 0x20 ? '?' : static_cast<char>(c));
  }
  if (text.size() > limit) out += "...";
  return out;
}

std::string seconds_text(double s) { return format("%.3g s", s); }

// The server's own explanation in an error body, in the shapes OpenAI ({"error": {"message"}}),
// llama.cpp (the same), vLLM ({"message"} or {"error": {...}}), Ollama and FastAPI ({"detail"})
// use; "" when the body has none.
std::string server_error_message(const std::string& body) {
  const json j = json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return "";
  if (auto e = j.find("error"); e != j.end()) {
    if (e->is_string()) return e->get<std::string>();
    if (e->is_object()) {
      if (auto m = e->find("message"); m != e->end() && m->is_string()) return m->get<std::string>();
    }
  }
  for (const char* key : {"message", "detail"}) {
    if (auto m = j.find(key); m != j.end()) return m->is_string() ? m->get<std::string>() : m->dump();
  }
  return "";
}

std::string describe_http_error(const detail::HttpResult& r) {
  if (r.status >= 300 && r.status <= 399) {
    return format(
        "HTTP %ld, a redirect (not followed, since it would carry the key elsewhere: set base_url "
        "to the final address)",
        r.status);
  }
  const std::string msg = server_error_message(r.body);
  if (!msg.empty()) return format("HTTP %ld (server says: \"%s\")", r.status, snippet(msg, 500).c_str());
  if (r.body.empty()) return format("HTTP %ld with an empty body", r.status);
  return format("HTTP %ld with body \"%s\"", r.status, snippet(r.body).c_str());
}

bool retryable_status(long status) { return status == 408 || status == 429 || (status >= 500 && status <= 599); }

// The text of choices[0].message.content: a string, or (some servers) an array of
// {"type": "text", "text": ...} parts.
std::optional<std::string> content_text(const json& content) {
  if (content.is_string()) return content.get<std::string>();
  if (content.is_array()) {
    std::string text;
    for (const auto& part : content) {
      if (part.is_object() && part.value("type", "") == "text" && part.contains("text") && part["text"].is_string()) {
        text += part["text"].get<std::string>();
      }
    }
    return text;
  }
  return std::nullopt;
}

}  // namespace

// ---- OpenAiOptions -------------------------------------------------------------------------

OpenAiOptions OpenAiOptions::from_env(OpenAiOptions defaults) {
  auto first_set = [](std::initializer_list<const char*> names) -> std::optional<std::string> {
    for (const char* name : names) {
      const char* v = std::getenv(name);
      if (v != nullptr && *v != '\0') return std::string(v);
    }
    return std::nullopt;
  };
  if (auto v = first_set({"ITRAJ_LLM_BASE_URL", "OPENAI_BASE_URL"})) defaults.base_url = *v;
  if (auto v = first_set({"ITRAJ_LLM_MODEL"})) defaults.model = *v;
  if (auto v = first_set({"ITRAJ_LLM_API_KEY", "OPENAI_API_KEY"})) defaults.api_key = *v;
  return defaults;
}

OpenAiOptions OpenAiOptions::from_env() { return from_env(OpenAiOptions{}); }

std::string OpenAiOptions::describe() const {
  std::string headers;
  for (const auto& [name, value] : extra_headers) {
    if (!headers.empty()) headers += ", ";
    headers += name + "=<masked>";
  }
  return format(
      "base_url=%s model=%s api_key=%s timeout_s=%g connect_timeout_s=%g max_retries=%d "
      "backoff_initial_s=%g backoff_max_s=%g temperature=%g max_tokens=%d allow_truncated_answer=%s "
      "extra_headers=[%s] extra_body_json=%s",
      without_userinfo(base_url).c_str(), model.c_str(), api_key.empty() ? "<none>" : "<set>", timeout_s,
      connect_timeout_s, max_retries, backoff_initial_s, backoff_max_s, temperature, max_tokens,
      allow_truncated_answer ? "true" : "false", headers.c_str(),
      extra_body_json.empty() ? "<none>" : extra_body_json.c_str());
}

// ---- OpenAiClient --------------------------------------------------------------------------

OpenAiClient::OpenAiClient(OpenAiOptions options) : options_(std::move(options)) {
  const OpenAiOptions& o = options_;
  std::string base = o.base_url;
  ITRAJ_CHECK(!base.empty(),
              "LLM options: base_url is empty; expected e.g. https://api.openai.com/v1 or "
              "http://127.0.0.1:8080/v1 (or set ITRAJ_LLM_BASE_URL)");
  ITRAJ_CHECK(starts_with(base, "http://") || starts_with(base, "https://"),
              "LLM options: base_url must start with http:// or https://, found \"%s\"",
              without_userinfo(base).c_str());
  ITRAJ_CHECK(base.find_first_of(" \r\n\t") == std::string::npos, "LLM options: base_url contains white space: \"%s\"",
              without_userinfo(base).c_str());
  while (ends_with(base, "/")) base.pop_back();
  if (ends_with(base, "/chat/completions")) base.resize(base.size() - std::string("/chat/completions").size());
  endpoint_ = base + "/chat/completions";
  display_endpoint_ = without_userinfo(endpoint_);

  ITRAJ_CHECK(!o.model.empty(),
              "LLM options: model is empty; expected the name the server serves, e.g. gpt-4o, the vLLM "
              "--served-model-name or an Ollama tag (a llama.cpp server accepts any name); or set ITRAJ_LLM_MODEL");
  ITRAJ_CHECK(o.timeout_s > 0 && std::isfinite(o.timeout_s), "LLM options: timeout_s must be > 0, found %g",
              o.timeout_s);
  ITRAJ_CHECK(o.connect_timeout_s > 0 && std::isfinite(o.connect_timeout_s),
              "LLM options: connect_timeout_s must be > 0, found %g", o.connect_timeout_s);
  ITRAJ_CHECK(o.max_retries >= 0 && o.max_retries <= 100, "LLM options: max_retries must be in [0, 100], found %d",
              o.max_retries);
  ITRAJ_CHECK(o.backoff_initial_s >= 0 && o.backoff_max_s >= 0 && std::isfinite(o.backoff_max_s),
              "LLM options: backoff_initial_s and backoff_max_s must be >= 0, found %g and %g", o.backoff_initial_s,
              o.backoff_max_s);
  ITRAJ_CHECK(o.temperature <= 2, "LLM options: temperature must be in [0, 2] (or < 0 to omit it), found %g",
              o.temperature);
  ITRAJ_CHECK(o.api_key.find_first_of("\r\n") == std::string::npos,
              "LLM options: api_key contains a line break (a pasting accident?)");
  for (const auto& [name, value] : o.extra_headers) {
    ITRAJ_CHECK(!name.empty() && name.find_first_of(":\r\n \t") == std::string::npos,
                "LLM options: extra header name \"%s\" is not a valid HTTP header name", snippet(name).c_str());
    ITRAJ_CHECK(value.find_first_of("\r\n") == std::string::npos,
                "LLM options: the value of extra header \"%s\" contains a line break", name.c_str());
  }
  if (!o.extra_body_json.empty()) {
    const json extra = json::parse(o.extra_body_json, nullptr, /*allow_exceptions=*/false);
    ITRAJ_CHECK(extra.is_object(), "LLM options: extra_body_json must be a JSON object, found \"%s\"",
                snippet(o.extra_body_json).c_str());
  }
}

std::string OpenAiClient::name() const {
  return "openai-compatible " + options_.model + " @ " + without_userinfo(options_.base_url);
}

std::string OpenAiClient::complete(const std::vector<ChatMessage>& messages) {
  const OpenAiOptions& o = options_;

  // Every text that can reach a message passes through here: the key and the extra header values
  // are replaced, wherever a server may have echoed them.
  auto scrub = [&](std::string text) {
    text = replace_all(std::move(text), o.api_key, "<redacted>");
    for (const auto& [name, value] : o.extra_headers) text = replace_all(std::move(text), value, "<redacted>");
    return text;
  };
  auto fail = [&](int attempts, const std::string& what) {
    ITRAJ_FAIL("LLM request to %s (model %s) failed after %d attempt%s: %s", display_endpoint_.c_str(), o.model.c_str(),
               attempts, attempts == 1 ? "" : "s", scrub(what).c_str());
  };

  // ---- the request
  ITRAJ_CHECK(!messages.empty(), "LLM request to %s: expected at least one message, found none",
              display_endpoint_.c_str());
  json body = json::object();
  body["model"] = o.model;
  json& list = body["messages"] = json::array();
  for (size_t i = 0; i < messages.size(); ++i) {
    ITRAJ_CHECK(!messages[i].role.empty(), "LLM request to %s: message %zu has an empty role",
                display_endpoint_.c_str(), i);
    list.push_back({{"role", messages[i].role}, {"content", messages[i].content}});
  }
  if (o.temperature >= 0) body["temperature"] = o.temperature;
  if (o.max_tokens > 0) body["max_tokens"] = o.max_tokens;
  body["stream"] = false;
  if (!o.extra_body_json.empty()) body.update(json::parse(o.extra_body_json));

  detail::HttpRequest request;
  request.url = endpoint_;
  request.timeout_s = o.timeout_s;
  request.connect_timeout_s = o.connect_timeout_s;
  try {
    request.body = body.dump();
  } catch (const json::type_error& e) {
    ITRAJ_FAIL("LLM request to %s: a message is not valid UTF-8 (%s)", display_endpoint_.c_str(), e.what());
  }
  request.headers.push_back("Content-Type: application/json");
  request.headers.push_back("Accept: application/json");
  bool own_authorization = false;
  for (const auto& [name, value] : o.extra_headers) {
    if (detail::header_value(name + ":", "Authorization")) own_authorization = true;
    request.headers.push_back(name + ": " + value);
  }
  if (!o.api_key.empty() && !own_authorization) request.headers.push_back("Authorization: Bearer " + o.api_key);

  // ---- the attempts
  detail::HttpPoster poster;
  const int attempts = o.max_retries + 1;
  for (int attempt = 1;; ++attempt) {
    const detail::HttpResult r = poster.post(request);
    std::string failure;  // non-empty: this attempt failed in a way a retry may fix
    switch (r.outcome) {
      case detail::TransportOutcome::kOk:
        if (r.status >= 200 && r.status <= 299) break;
        if (!retryable_status(r.status)) {
          fail(attempt, describe_http_error(r) + "; " + kExpectation + " (a 4xx other than 408/429 is not retried)");
        }
        failure = describe_http_error(r);
        break;
      case detail::TransportOutcome::kTimeout:
        failure = format("no complete answer within timeout_s = %s (connect_timeout_s = %s): %s",
                         seconds_text(o.timeout_s).c_str(), seconds_text(o.connect_timeout_s).c_str(),
                         r.transport_message.c_str());
        failure = "timed out: " + failure;
        break;
      case detail::TransportOutcome::kConnect:
        failure = "could not connect (is the server running, and is base_url right?): " + r.transport_message;
        break;
      case detail::TransportOutcome::kPartial:
        failure = "the body was truncated (the connection closed before the announced length arrived): " +
                  r.transport_message;
        break;
      case detail::TransportOutcome::kOther:
        failure = "connection error: " + r.transport_message;
        break;
      case detail::TransportOutcome::kTooLarge:
        fail(attempt, format("the response body exceeds %zu bytes; %s", request.max_body_bytes, kExpectation));
        break;
      case detail::TransportOutcome::kFatal:
        fail(attempt, "transfer error a retry cannot fix: " + r.transport_message);
        break;
    }

    if (failure.empty()) {
      // ---- a 2xx answer: read the chat completion
      const std::string where = format("HTTP %ld, %zu bytes%s%s", r.status, r.body.size(),
                                       r.content_type.empty() ? "" : ", ", r.content_type.c_str());
      if (r.body.empty()) fail(attempt, "found an empty body (" + where + "); " + kExpectation);
      json j;
      try {
        j = json::parse(r.body);
      } catch (const json::parse_error& e) {
        const bool at_end = e.byte >= r.body.size();
        std::string what = at_end ? "found a body whose JSON ends early (truncated?)" : "found a body that is not JSON";
        what += " (" + where + "): \"" + snippet(r.body) + "\"";
        if (starts_with(r.body, "data:")) what += " -- this looks like a stream; the request asks for stream=false";
        fail(attempt, what + "; " + kExpectation);
      }
      if (!j.is_object()) fail(attempt, "found JSON that is not an object (" + where + "); " + kExpectation);
      if (j.contains("error") && !j.contains("choices")) {
        fail(attempt, "found an error object (" + where + "): \"" + snippet(server_error_message(r.body), 500) +
                          "\"; " + kExpectation);
      }
      const auto choices = j.find("choices");
      if (choices == j.end() || !choices->is_array() || choices->empty()) {
        fail(attempt, std::string("expected choices[0].message.content, found ") +
                          (choices == j.end()    ? "no \"choices\""
                           : choices->is_array() ? "an empty \"choices\" array"
                                                 : "\"choices\" that is not an array") +
                          " (" + where + "): \"" + snippet(r.body) + "\"");
      }
      const json& choice = (*choices)[0];
      const std::string finish =
          choice.is_object() && choice.contains("finish_reason") && choice["finish_reason"].is_string()
              ? choice["finish_reason"].get<std::string>()
              : "";
      const json* message = nullptr;
      if (choice.is_object()) {
        if (auto m = choice.find("message"); m != choice.end() && m->is_object()) message = &*m;
      }
      std::optional<std::string> text;
      if (message != nullptr) {
        if (auto c = message->find("content"); c != message->end()) text = content_text(*c);
      }
      if (!text) {
        std::string found = message == nullptr ? "choices[0] without a \"message\" object"
                                               : "choices[0].message without a text \"content\"";
        if (message != nullptr && message->contains("tool_calls")) found += " (it holds tool_calls)";
        if (message != nullptr && message->contains("reasoning_content")) found += " (it holds only reasoning_content)";
        if (!finish.empty()) found += ", finish_reason \"" + finish + "\"";
        fail(attempt, "expected choices[0].message.content (a string), found " + found + " (" + where + "): \"" +
                          snippet(r.body) + "\"");
      }
      if (finish == "length" && !o.allow_truncated_answer) {
        fail(attempt, format("the answer was truncated: finish_reason \"length\" (the model hit max_tokens = %d "
                             "after %zu characters); expected a complete answer -- raise max_tokens, or set "
                             "allow_truncated_answer to take the partial text",
                             o.max_tokens, text->size()));
      }
      return *text;
    }

    // ---- a failure a retry may fix
    if (attempt >= attempts) fail(attempt, failure + "; " + kExpectation);
    double wait = o.backoff_initial_s * std::pow(2.0, attempt - 1);
    std::string why;
    if (r.retry_after_s) {
      wait = *r.retry_after_s;
      why = format(" (Retry-After %g s)", *r.retry_after_s);
    }
    wait = std::min(wait, o.backoff_max_s);
    if (o.on_retry) {
      o.on_retry(scrub(format("LLM %s: %s; retry %d of %d in %s%s", display_endpoint_.c_str(), failure.c_str(), attempt,
                              o.max_retries, seconds_text(wait).c_str(), why.c_str())));
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(wait));
  }
}

}  // namespace itraj::llm
