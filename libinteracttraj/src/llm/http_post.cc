#include "llm/http_post.h"

#include <curl/curl.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <mutex>

#include "interacttraj/core/error.h"

namespace itraj::llm::detail {
namespace {

void global_init_once() {
  static std::once_flag flag;
  std::call_once(flag, [] {
    const CURLcode rc = curl_global_init(CURL_GLOBAL_DEFAULT);
    ITRAJ_CHECK(rc == CURLE_OK, "libcurl could not be initialised: %s", curl_easy_strerror(rc));
  });
}

std::string trim(std::string s) {
  auto not_space = [](unsigned char c) { return !std::isspace(c); };
  s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
  s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
  return s;
}

// A local server never goes through a proxy, whatever http_proxy says; the user's own no_proxy
// list is kept.
std::string no_proxy_list() {
  std::string list = "localhost,127.0.0.1,::1";
  for (const char* var : {"no_proxy", "NO_PROXY"}) {
    const char* v = std::getenv(var);
    if (v != nullptr && *v != '\0') {
      list += ',';
      list += v;
      break;
    }
  }
  return list;
}

struct Sink {
  HttpResult* result = nullptr;
  std::size_t limit = 0;
  bool too_large = false;
};

size_t write_body(char* data, size_t size, size_t count, void* user) {
  auto* sink = static_cast<Sink*>(user);
  const size_t n = size * count;
  if (sink->result->body.size() + n > sink->limit) {
    sink->too_large = true;
    return 0;  // makes curl abort with CURLE_WRITE_ERROR
  }
  sink->result->body.append(data, n);
  return n;
}

size_t write_header(char* data, size_t size, size_t count, void* user) {
  auto* sink = static_cast<Sink*>(user);
  const size_t n = size * count;
  const std::string line(data, n);
  // A new status line (after a 100 Continue, say) starts a new set of headers.
  if (line.rfind("HTTP/", 0) == 0) {
    sink->result->content_type.clear();
    sink->result->retry_after_s.reset();
  } else if (auto v = header_value(line, "Content-Type")) {
    sink->result->content_type = *v;
  } else if (auto v = header_value(line, "Retry-After")) {
    char* end = nullptr;
    const double seconds = std::strtod(v->c_str(), &end);
    // Only the delta-seconds form; an HTTP-date falls back to our own backoff.
    if (end != v->c_str() && *end == '\0' && seconds >= 0) sink->result->retry_after_s = seconds;
  }
  return n;
}

long to_ms(double seconds) { return std::max(1L, static_cast<long>(seconds * 1000.0 + 0.5)); }

}  // namespace

std::optional<std::string> header_value(const std::string& line, const std::string& name) {
  const size_t colon = line.find(':');
  if (colon == std::string::npos || colon != name.size()) return std::nullopt;
  for (size_t i = 0; i < colon; ++i) {
    if (std::tolower(static_cast<unsigned char>(line[i])) != std::tolower(static_cast<unsigned char>(name[i]))) {
      return std::nullopt;
    }
  }
  return trim(line.substr(colon + 1));
}

struct HttpPoster::Impl {
  CURL* curl = nullptr;
};

HttpPoster::HttpPoster() : impl_(std::make_unique<Impl>()) {
  global_init_once();
  impl_->curl = curl_easy_init();
  ITRAJ_CHECK(impl_->curl != nullptr, "libcurl could not create a transfer handle (out of memory?)");
}

HttpPoster::~HttpPoster() { curl_easy_cleanup(impl_->curl); }

HttpResult HttpPoster::post(const HttpRequest& request) {
  HttpResult result;
  Sink sink{&result, request.max_body_bytes, false};
  char error_buffer[CURL_ERROR_SIZE] = {0};

  struct curl_slist* headers = nullptr;
  for (const auto& h : request.headers) headers = curl_slist_append(headers, h.c_str());
  // No "Expect: 100-continue" round trip for large prompts.
  headers = curl_slist_append(headers, "Expect:");
  const std::string no_proxy = no_proxy_list();

  CURL* c = impl_->curl;
  curl_easy_reset(c);
  curl_easy_setopt(c, CURLOPT_URL, request.url.c_str());
#if LIBCURL_VERSION_NUM >= 0x075500
  curl_easy_setopt(c, CURLOPT_PROTOCOLS_STR, "http,https");
#endif
  curl_easy_setopt(c, CURLOPT_POST, 1L);
  curl_easy_setopt(c, CURLOPT_POSTFIELDS, request.body.data());
  curl_easy_setopt(c, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(request.body.size()));
  curl_easy_setopt(c, CURLOPT_HTTPHEADER, headers);
  curl_easy_setopt(c, CURLOPT_USERAGENT, "interacttraj-llm/1");
  curl_easy_setopt(c, CURLOPT_ACCEPT_ENCODING, "");  // whatever this libcurl can decode
  // A redirect would carry the Authorization header to wherever it points: never followed.
  curl_easy_setopt(c, CURLOPT_FOLLOWLOCATION, 0L);
  curl_easy_setopt(c, CURLOPT_NOSIGNAL, 1L);  // timeouts without SIGALRM: thread-safe
  curl_easy_setopt(c, CURLOPT_TIMEOUT_MS, to_ms(request.timeout_s));
  curl_easy_setopt(c, CURLOPT_CONNECTTIMEOUT_MS, to_ms(request.connect_timeout_s));
  curl_easy_setopt(c, CURLOPT_NOPROXY, no_proxy.c_str());
  curl_easy_setopt(c, CURLOPT_ERRORBUFFER, error_buffer);
  curl_easy_setopt(c, CURLOPT_WRITEFUNCTION, &write_body);
  curl_easy_setopt(c, CURLOPT_WRITEDATA, &sink);
  curl_easy_setopt(c, CURLOPT_HEADERFUNCTION, &write_header);
  curl_easy_setopt(c, CURLOPT_HEADERDATA, &sink);

  const CURLcode rc = curl_easy_perform(c);
  curl_slist_free_all(headers);
  curl_easy_getinfo(c, CURLINFO_RESPONSE_CODE, &result.status);

  const std::string curl_words = error_buffer[0] != '\0' ? std::string(error_buffer) : curl_easy_strerror(rc);
  switch (rc) {
    case CURLE_OK:
      result.outcome = TransportOutcome::kOk;
      break;
    case CURLE_OPERATION_TIMEDOUT:
      result.outcome = TransportOutcome::kTimeout;
      break;
    case CURLE_COULDNT_RESOLVE_HOST:
    case CURLE_COULDNT_RESOLVE_PROXY:
    case CURLE_COULDNT_CONNECT:
      result.outcome = TransportOutcome::kConnect;
      break;
    case CURLE_PARTIAL_FILE:
      result.outcome = TransportOutcome::kPartial;
      break;
    case CURLE_UNSUPPORTED_PROTOCOL:
    case CURLE_URL_MALFORMAT:
    case CURLE_PEER_FAILED_VERIFICATION:
    case CURLE_SSL_CERTPROBLEM:
    case CURLE_SSL_CIPHER:
    case CURLE_SSL_CACERT_BADFILE:
    case CURLE_SSL_ISSUER_ERROR:
    case CURLE_LOGIN_DENIED:
      result.outcome = TransportOutcome::kFatal;
      break;
    default:
      result.outcome = sink.too_large ? TransportOutcome::kTooLarge : TransportOutcome::kOther;
      break;
  }
  if (result.outcome != TransportOutcome::kOk) result.transport_message = curl_words;
  return result;
}

}  // namespace itraj::llm::detail
