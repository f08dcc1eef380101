// Private to the llm module: one HTTP POST over libcurl, with the outcome as a value (the
// OpenAI client decides what is retried and what is an error).
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace itraj::llm::detail {

enum class TransportOutcome {
  kOk,        // a complete HTTP response arrived (any status)
  kTimeout,   // connect or whole-request timeout
  kConnect,   // could not resolve / connect
  kPartial,   // the connection closed before the body announced by Content-Length was in
  kTooLarge,  // the body exceeded the size limit
  kOther,     // any other transfer error (connection reset, nothing received, ...): transient
  kFatal,     // an error a retry cannot fix: bad URL, unsupported scheme, TLS certificate
};

struct HttpResult {
  TransportOutcome outcome = TransportOutcome::kOther;
  std::string transport_message;  // curl's own words, for non-kOk outcomes
  long status = 0;                // HTTP status, 0 when none arrived
  std::string body;
  std::string content_type;             // the Content-Type header, "" if none
  std::optional<double> retry_after_s;  // Retry-After in seconds, when given as a number
};

struct HttpRequest {
  std::string url;
  std::vector<std::string> headers;  // "Name: value"
  std::string body;
  double timeout_s = 60;
  double connect_timeout_s = 10;
  std::size_t max_body_bytes = 64u << 20;
};

/// A libcurl easy handle, reused across the attempts of one call (keeps the connection alive).
class HttpPoster {
 public:
  HttpPoster();
  ~HttpPoster();
  HttpPoster(const HttpPoster&) = delete;
  HttpPoster& operator=(const HttpPoster&) = delete;

  [[nodiscard]] HttpResult post(const HttpRequest& request);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The text of a name=value header line's value when its name matches (case-insensitive).
[[nodiscard]] std::optional<std::string> header_value(const std::string& line, const std::string& name);

}  // namespace itraj::llm::detail
