// OpenAiClient against an in-process OpenAI-compatible server on 127.0.0.1: the request it
// sends, and every way an answer can go wrong (slow, truncated, not JSON, no choices, HTTP
// errors with and without retries).
#include "interacttraj/llm/openai_client.h"

#include <gtest/gtest.h>

#include <chrono>

#include "interacttraj/core/error.h"
#include "llm/test_server.h"

namespace itraj::llm {
namespace {

using itraj::test::completion_body;
using itraj::test::TestServer;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Tiny backoff so that retries cost milliseconds.
OpenAiOptions test_options(const TestServer& server) {
  OpenAiOptions o;
  o.base_url = server.base_url();
  o.model = "test-model";
  o.timeout_s = 5;
  o.connect_timeout_s = 2;
  o.max_retries = 2;
  o.backoff_initial_s = 0.001;
  o.backoff_max_s = 0.01;
  return o;
}

const std::vector<ChatMessage> kConversation = {system_message("You write codes."),
                                                user_message("Two cars; the ego overtakes on the left.")};

// The message of the itraj::Error that `f` throws ("" and a test failure when it does not).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an itraj::Error";
  return "";
}

TEST(OpenAiClient, SendsTheChatCompletionRequestAndReturnsTheContent) {
  TestServer server([](int, const httplib::Request&, httplib::Response& res) {
    res.set_content(completion_body("V1: [0, 1, 2]"), "application/json");
  });
  OpenAiOptions o = test_options(server);
  o.api_key = "fake.key.01234";
  o.temperature = 0.25;
  o.max_tokens = 300;
  OpenAiClient client(o);
  EXPECT_EQ(client.endpoint(), server.base_url() + "/chat/completions");

  EXPECT_EQ(client.complete(kConversation), "V1: [0, 1, 2]");

  ASSERT_EQ(server.request_count(), 1);
  const auto req = server.recorded()[0];
  EXPECT_EQ(req.method, "POST");
  EXPECT_EQ(req.path, "/v1/chat/completions");
  EXPECT_EQ(req.header("Authorization"), "Bearer fake.key.01234");
  EXPECT_EQ(req.header("Content-Type"), "application/json");
  const auto j = req.json();
  EXPECT_EQ(j["model"], "test-model");
  EXPECT_DOUBLE_EQ(j["temperature"].get<double>(), 0.25);
  EXPECT_EQ(j["max_tokens"], 300);
  EXPECT_EQ(j["stream"], false);
  ASSERT_EQ(j["messages"].size(), 2u);
  EXPECT_EQ(j["messages"][0]["role"], "system");
  EXPECT_EQ(j["messages"][0]["content"], "You write codes.");
  EXPECT_EQ(j["messages"][1]["role"], "user");
  EXPECT_EQ(j["messages"][1]["content"], "Two cars; the ego overtakes on the left.");
}

TEST(OpenAiClient, SendsNoAuthorizationHeaderWithoutAKey) {
  // llama.cpp's server and Ollama need no key.
  TestServer server([](int, const httplib::Request&, httplib::Response& res) {
    res.set_content(completion_body("ok"), "application/json");
  });
  OpenAiClient client(test_options(server));
  EXPECT_EQ(client.complete(kConversation), "ok");
  ASSERT_EQ(server.request_count(), 1);
  EXPECT_FALSE(server.recorded()[0].has_header("Authorization"));
}

TEST(OpenAiClient, SendsExtraHeadersAndBodyFieldsAndOmitsDisabledFields) {
  TestServer server([](int, const httplib::Request&, httplib::Response& res) {
    res.set_content(completion_body("ok"), "application/json");
  });
  OpenAiOptions o = test_options(server);
  o.base_url += "/chat/completions/";  // the full endpoint pasted, with a slash: still the same endpoint
  o.extra_headers = {{"OpenAI-Organization", "org-123"}};
  o.extra_body_json = R"({"seed": 7, "options": {"num_ctx": 8192}})";
  o.temperature = -1;  // leave it to the server (o-series models reject it)
  o.max_tokens = 0;
  OpenAiClient client(o);
  EXPECT_EQ(client.complete(kConversation), "ok");
  const auto req = server.recorded()[0];
  EXPECT_EQ(req.path, "/v1/chat/completions");
  EXPECT_EQ(req.header("OpenAI-Organization"), "org-123");
  const auto j = req.json();
  EXPECT_EQ(j["seed"], 7);
  EXPECT_EQ(j["options"]["num_ctx"], 8192);
  EXPECT_FALSE(j.contains("temperature"));
  EXPECT_FALSE(j.contains("max_tokens"));
}

TEST(OpenAiClient, AcceptsContentAsAnArrayOfTextParts) {
  TestServer server([](int, const httplib::Request&, httplib::Response& res) {
    res.set_content(R"({"choices":[{"message":{"role":"assistant","content":[{"type":"text","text":"Map: "},)"
                    R"({"type":"text","text":"[2, 2]"}]},"finish_reason":"stop"}]})",
                    "application/json");
  });
  OpenAiClient client(test_options(server));
  EXPECT_EQ(client.complete(kConversation), "Map: [2, 2]");
}

TEST(OpenAiClient, SlowAnswerTimesOutWithinTheTimeout) {
  TestServer* self = nullptr;
  TestServer server([&self](int, const httplib::Request&, httplib::Response& res) {
    self->wait_or_release(3.0);  // far beyond the 0.3 s timeout
    res.set_content(completion_body("late"), "application/json");
  });
  self = &server;
  OpenAiOptions o = test_options(server);
  o.timeout_s = 0.3;
  o.max_retries = 0;
  OpenAiClient client(o);
  const auto t0 = Clock::now();
  const std::string msg = error_of([&] { (void)client.complete(kConversation); });
  const double elapsed = seconds_since(t0);
  // One attempt of 0.3 s; 1.5 s leaves room for a loaded machine but not for the 3 s answer.
  EXPECT_GE(elapsed, 0.25);
  EXPECT_LT(elapsed, 1.5);
  EXPECT_NE(msg.find("timed out"), std::string::npos) << msg;
  EXPECT_NE(msg.find("timeout_s = 0.3 s"), std::string::npos) << msg;
  EXPECT_NE(msg.find(client.endpoint()), std::string::npos) << msg;
  EXPECT_NE(msg.find("after 1 attempt:"), std::string::npos) << msg;
  EXPECT_EQ(server.request_count(), 1);
}

TEST(OpenAiClient, TimeoutIsRetriedAndTheSecondAttemptAnswers) {
  TestServer* self = nullptr;
  TestServer server([&self](int index, const httplib::Request&, httplib::Response& res) {
    if (index == 0) self->wait_or_release(3.0);
    res.set_content(completion_body(index == 0 ? "late" : "in time"), "application/json");
  });
  self = &server;
  OpenAiOptions o = test_options(server);
  o.timeout_s = 0.3;
  o.max_retries = 1;
  std::vector<std::string> retries;
  o.on_retry = [&](const std::string& m) { retries.push_back(m); };
  OpenAiClient client(o);
  EXPECT_EQ(client.complete(kConversation), "in time");
  EXPECT_EQ(server.request_count(), 2);
  ASSERT_EQ(retries.size(), 1u);
  EXPECT_NE(retries[0].find("timed out"), std::string::npos) << retries[0];
  EXPECT_NE(retries[0].find("retry 1 of 1"), std::string::npos) << retries[0];
}

TEST(OpenAiClient, BodyShorterThanItsContentLengthIsATruncationErrorAndIsRetried) {
  // Content-Length announces 1000 bytes; the server sends 40 and closes the connection.
  TestServer server([](int, const httplib::Request&, httplib::Response& res) {
    res.set_content_provider(1000, "application/json", [](size_t, size_t, httplib::DataSink& sink) {
      const std::string part = completion_body("cut").substr(0, 40);
      sink.write(part.data(), part.size());
      return false;  // abort: httplib closes the connection
    });
  });
  OpenAiOptions o = test_options(server);
  o.max_retries = 1;
  OpenAiClient client(o);
  const std::string msg = error_of([&] { (void)client.complete(kConversation); });
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  EXPECT_NE(msg.find("after 2 attempts"), std::string::npos) << msg;
  EXPECT_EQ(server.request_count(), 2);
}

TEST(OpenAiClient, JsonCutOffMidwayIsReportedAsEndingEarlyAndNotRetried) {
  // A complete HTTP response whose JSON stops in the middle: the server's fault, not the wire's.
  TestServer server([](int, const httplib::Request&, httplib::Response& res) {
    const std::string full = completion_body("V1: [0, 1]");
    res.set_content(full.substr(0, full.size() / 2), "application/json");
  });
  OpenAiClient client(test_options(server));
  const std::string msg = error_of([&] { (void)client.complete(kConversation); });
  EXPECT_NE(msg.find("JSON ends early"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected HTTP 200 with an OpenAI chat completion"), std::string::npos) << msg;
  EXPECT_EQ(server.request_count(), 1);
}

TEST(OpenAiClient, NonJsonBodyIsReportedWithItsTypeAndStart) {
  TestServer server([](int, const httplib::Request&, httplib::Response& res) {
    res.set_content("<html><body>Welcome to nginx!</body></html>", "text/html");
  });
  OpenAiClient client(test_options(server));
  const std::string msg = error_of([&] { (void)client.complete(kConversation); });
  EXPECT_NE(msg.find("not JSON"), std::string::npos) << msg;
  EXPECT_NE(msg.find("text/html"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Welcome to nginx"), std::string::npos) << msg;
  EXPECT_NE(msg.find(client.endpoint()), std::string::npos) << msg;
  EXPECT_EQ(server.request_count(), 1);
}

TEST(OpenAiClient, JsonWithoutChoicesNamesWhatWasExpected) {
  TestServer server([](int, const httplib::Request&, httplib::Response& res) {
    res.set_content(R"({"id": "x", "object": "chat.completion"})", "application/json");
  });
  OpenAiClient client(test_options(server));
  const std::string msg = error_of([&] { (void)client.complete(kConversation); });
  EXPECT_NE(msg.find("expected choices[0].message.content"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no \"choices\""), std::string::npos) << msg;
  EXPECT_EQ(server.request_count(), 1);
}

TEST(OpenAiClient, NullContentIsReportedWithTheFinishReason) {
  TestServer server([](int, const httplib::Request&, httplib::Response& res) {
    res.set_content(R"({"choices":[{"message":{"role":"assistant","content":null,"tool_calls":[]},)"
                    R"("finish_reason":"tool_calls"}]})",
                    "application/json");
  });
  OpenAiClient client(test_options(server));
  const std::string msg = error_of([&] { (void)client.complete(kConversation); });
  EXPECT_NE(msg.find("without a text \"content\""), std::string::npos) << msg;
  EXPECT_NE(msg.find("tool_calls"), std::string::npos) << msg;
}

TEST(OpenAiClient, AnswerCutAtMaxTokensIsAnErrorUnlessAllowed) {
  TestServer server([](int, const httplib::Request&, httplib::Response& res) {
    res.set_content(completion_body("V1: [0, 1,", "length"), "application/json");
  });
  OpenAiOptions o = test_options(server);
  o.max_tokens = 16;
  {
    OpenAiClient client(o);
    const std::string msg = error_of([&] { (void)client.complete(kConversation); });
    EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
    EXPECT_NE(msg.find("max_tokens = 16"), std::string::npos) << msg;
    EXPECT_EQ(server.request_count(), 1);  // deterministic: not retried
  }
  o.allow_truncated_answer = true;
  OpenAiClient client(o);
  EXPECT_EQ(client.complete(kConversation), "V1: [0, 1,");
}

TEST(OpenAiClient, RateLimitThenSuccessIsRetried) {
  TestServer server([](int index, const httplib::Request&, httplib::Response& res) {
    if (index == 0) {
      res.status = 429;
      res.set_content(R"({"error": {"message": "Rate limit reached", "type": "rate_limit"}})", "application/json");
      return;
    }
    res.set_content(completion_body("second time lucky"), "application/json");
  });
  std::vector<std::string> retries;
  OpenAiOptions o = test_options(server);
  o.on_retry = [&](const std::string& m) { retries.push_back(m); };
  OpenAiClient client(o);
  EXPECT_EQ(client.complete(kConversation), "second time lucky");
  EXPECT_EQ(server.request_count(), 2);
  ASSERT_EQ(retries.size(), 1u);
  EXPECT_NE(retries[0].find("HTTP 429"), std::string::npos) << retries[0];
  EXPECT_NE(retries[0].find("Rate limit reached"), std::string::npos) << retries[0];
}

TEST(OpenAiClient, RetryAfterSecondsAreHonoured) {
  TestServer server([](int index, const httplib::Request&, httplib::Response& res) {
    if (index == 0) {
      res.status = 429;
      res.set_header("Retry-After", "1");
      return;
    }
    res.set_content(completion_body("ok"), "application/json");
  });
  OpenAiOptions o = test_options(server);
  o.backoff_max_s = 5;  // the cap is above the server's 1 s, so the client waits the full second
  OpenAiClient client(o);
  const auto t0 = Clock::now();
  EXPECT_EQ(client.complete(kConversation), "ok");
  EXPECT_GE(seconds_since(t0), 0.95);  // our own backoff alone would be 1 ms
  EXPECT_EQ(server.request_count(), 2);
}

TEST(OpenAiClient, RetryAfterIsCappedByBackoffMax) {
  TestServer server([](int index, const httplib::Request&, httplib::Response& res) {
    if (index == 0) {
      res.status = 503;
      res.set_header("Retry-After", "120");
      return;
    }
    res.set_content(completion_body("ok"), "application/json");
  });
  std::vector<std::string> retries;
  OpenAiOptions o = test_options(server);  // backoff_max_s = 0.01
  o.on_retry = [&](const std::string& m) { retries.push_back(m); };
  OpenAiClient client(o);
  const auto t0 = Clock::now();
  EXPECT_EQ(client.complete(kConversation), "ok");
  EXPECT_LT(seconds_since(t0), 2.0);
  ASSERT_EQ(retries.size(), 1u);
  EXPECT_NE(retries[0].find("in 0.01 s (Retry-After 120 s)"), std::string::npos) << retries[0];
}

TEST(OpenAiClient, ServerErrorEveryTimeFailsAfterMaxRetriesPlusOneAttempts) {
  TestServer server([](int, const httplib::Request&, httplib::Response& res) {
    res.status = 500;
    res.set_content(R"({"error": {"message": "CUDA out of memory", "code": 500}})", "application/json");
  });
  OpenAiOptions o = test_options(server);
  o.max_retries = 2;
  std::vector<std::string> retries;
  o.on_retry = [&](const std::string& m) { retries.push_back(m); };
  OpenAiClient client(o);
  const std::string msg = error_of([&] { (void)client.complete(kConversation); });
  EXPECT_EQ(server.request_count(), 3);  // 1 + max_retries
  EXPECT_EQ(retries.size(), 2u);
  EXPECT_NE(msg.find("after 3 attempts"), std::string::npos) << msg;
  EXPECT_NE(msg.find("HTTP 500"), std::string::npos) << msg;
  EXPECT_NE(msg.find("CUDA out of memory"), std::string::npos) << msg;
}

TEST(OpenAiClient, BadRequestIsNotRetried) {
  // vLLM's error shape: the message at the top level.
  TestServer server([](int, const httplib::Request&, httplib::Response& res) {
    res.status = 400;
    res.set_content(R"({"object": "error", "message": "The model `gpt-5` does not exist.", "code": 404})",
                    "application/json");
  });
  OpenAiClient client(test_options(server));
  const std::string msg = error_of([&] { (void)client.complete(kConversation); });
  EXPECT_EQ(server.request_count(), 1);
  EXPECT_NE(msg.find("after 1 attempt:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("HTTP 400"), std::string::npos) << msg;
  EXPECT_NE(msg.find("The model `gpt-5` does not exist."), std::string::npos) << msg;
  EXPECT_NE(msg.find("not retried"), std::string::npos) << msg;
}

TEST(OpenAiClient, RedirectIsNotFollowed) {
  TestServer server(
      [](int, const httplib::Request&, httplib::Response& res) { res.set_redirect("http://127.0.0.1:1/elsewhere"); });
  OpenAiClient client(test_options(server));
  const std::string msg = error_of([&] { (void)client.complete(kConversation); });
  EXPECT_EQ(server.request_count(), 1);
  EXPECT_NE(msg.find("redirect"), std::string::npos) << msg;
}

TEST(OpenAiClient, ConnectionRefusedIsRetriedThenReported) {
  int port = 0;
  {
    TestServer gone([](int, const httplib::Request&, httplib::Response&) {});
    port = gone.port();
  }  // stopped: nothing listens on `port` now
  OpenAiOptions o;
  o.base_url = "http://127.0.0.1:" + std::to_string(port) + "/v1";
  o.model = "m";
  o.max_retries = 2;
  o.backoff_initial_s = 0.001;
  o.backoff_max_s = 0.01;
  int retries = 0;
  o.on_retry = [&](const std::string&) { ++retries; };
  OpenAiClient client(o);
  const std::string msg = error_of([&] { (void)client.complete(kConversation); });
  EXPECT_EQ(retries, 2);
  EXPECT_NE(msg.find("could not connect"), std::string::npos) << msg;
  EXPECT_NE(msg.find("after 3 attempts"), std::string::npos) << msg;
  EXPECT_NE(msg.find(o.base_url + "/chat/completions"), std::string::npos) << msg;
}

// ---- the key policy ------------------------------------------------------------------------

constexpr const char* kSecret = "FAKE.SECRET.abcdef";

TEST(OpenAiKeyPolicy, ServerEchoOfTheKeyIsRedactedFromTheError) {
  TestServer server([](int, const httplib::Request& req, httplib::Response& res) {
    res.status = 401;
    // Servers do quote keys back ("Incorrect API key provided: sk-..."): this one echoes it whole.
    res.set_content(
        nlohmann::json(
            {{"error", {{"message", "Incorrect API key provided: " + req.get_header_value("Authorization")}}}})
            .dump(),
        "application/json");
  });
  OpenAiOptions o = test_options(server);
  o.api_key = kSecret;
  OpenAiClient client(o);
  const std::string msg = error_of([&] { (void)client.complete(kConversation); });
  EXPECT_NE(msg.find("HTTP 401"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Incorrect API key provided: Bearer <redacted>"), std::string::npos) << msg;
  EXPECT_EQ(msg.find(kSecret), std::string::npos) << msg;
  EXPECT_EQ(msg.find("SECRET"), std::string::npos) << msg;
}

TEST(OpenAiKeyPolicy, NoErrorMessageOrDescriptionContainsTheKey) {
  int port = 0;
  {
    TestServer gone([](int, const httplib::Request&, httplib::Response&) {});
    port = gone.port();
  }
  OpenAiOptions o;
  o.base_url = "http://user:hunter2pass@127.0.0.1:" + std::to_string(port) + "/v1";
  o.model = "m";
  o.api_key = kSecret;
  o.max_retries = 1;
  o.backoff_initial_s = 0;
  o.extra_headers = {{"X-Api-Key", "header-secret-987"}};
  std::vector<std::string> retries;
  o.on_retry = [&](const std::string& m) { retries.push_back(m); };
  OpenAiClient client(o);
  const std::string msg = error_of([&] { (void)client.complete(kConversation); });
  ASSERT_EQ(retries.size(), 1u);
  for (const std::string& text : {msg, retries[0], client.name(), o.describe()}) {
    EXPECT_EQ(text.find(kSecret), std::string::npos) << text;
    EXPECT_EQ(text.find("header-secret-987"), std::string::npos) << text;
    EXPECT_EQ(text.find("hunter2pass"), std::string::npos) << text;
  }
  EXPECT_NE(o.describe().find("api_key=<set>"), std::string::npos) << o.describe();
  EXPECT_NE(o.describe().find("X-Api-Key=<masked>"), std::string::npos) << o.describe();
  EXPECT_NE(msg.find("127.0.0.1:" + std::to_string(port)), std::string::npos) << msg;
  o.api_key.clear();
  EXPECT_NE(o.describe().find("api_key=<none>"), std::string::npos) << o.describe();
}

// ---- options -------------------------------------------------------------------------------

TEST(OpenAiOptions, BadOptionsAreRejectedNamingTheField) {
  OpenAiOptions o;
  o.model = "m";
  EXPECT_NE(error_of([&] { OpenAiClient c(o); }).find("base_url is empty"), std::string::npos);
  o.base_url = "ftp://127.0.0.1/v1";
  EXPECT_NE(error_of([&] { OpenAiClient c(o); }).find("must start with http:// or https://, found \"ftp://"),
            std::string::npos);
  o.base_url = "http://127.0.0.1:8080/v1";
  o.model.clear();
  EXPECT_NE(error_of([&] { OpenAiClient c(o); }).find("model is empty"), std::string::npos);
  o.model = "m";
  o.timeout_s = 0;
  EXPECT_NE(error_of([&] { OpenAiClient c(o); }).find("timeout_s must be > 0, found 0"), std::string::npos);
  o.timeout_s = 1;
  o.max_retries = -1;
  EXPECT_NE(error_of([&] { OpenAiClient c(o); }).find("max_retries must be in [0, 100], found -1"), std::string::npos);
  o.max_retries = 0;
  o.extra_body_json = "[1, 2]";
  EXPECT_NE(error_of([&] { OpenAiClient c(o); }).find("extra_body_json must be a JSON object"), std::string::npos);
  o.extra_body_json.clear();
  OpenAiClient ok(o);
  EXPECT_EQ(ok.endpoint(), "http://127.0.0.1:8080/v1/chat/completions");
  EXPECT_EQ(ok.name(), "openai-compatible m @ http://127.0.0.1:8080/v1");
}

// Sets environment variables for one test and restores them afterwards.
class EnvGuard {
 public:
  explicit EnvGuard(std::vector<std::string> names) : names_(std::move(names)) {
    for (const auto& n : names_) {
      const char* v = std::getenv(n.c_str());
      saved_.push_back(v ? std::optional<std::string>(v) : std::nullopt);
      unsetenv(n.c_str());
    }
  }
  ~EnvGuard() {
    for (size_t i = 0; i < names_.size(); ++i) {
      if (saved_[i])
        setenv(names_[i].c_str(), saved_[i]->c_str(), 1);
      else
        unsetenv(names_[i].c_str());
    }
  }

 private:
  std::vector<std::string> names_;
  std::vector<std::optional<std::string>> saved_;
};

TEST(OpenAiOptions, FromEnvPrefersItrajVariablesAndKeepsDefaults) {
  EnvGuard guard({"ITRAJ_LLM_BASE_URL", "OPENAI_BASE_URL", "ITRAJ_LLM_MODEL", "ITRAJ_LLM_API_KEY", "OPENAI_API_KEY"});
  OpenAiOptions defaults;
  defaults.base_url = "http://127.0.0.1:8080/v1";
  defaults.model = "default-model";
  defaults.max_retries = 7;

  // Nothing set: the defaults as they are.
  OpenAiOptions o = OpenAiOptions::from_env(defaults);
  EXPECT_EQ(o.base_url, "http://127.0.0.1:8080/v1");
  EXPECT_EQ(o.model, "default-model");
  EXPECT_EQ(o.api_key, "");

  // The OpenAI names alone are used ...
  setenv("OPENAI_BASE_URL", "https://api.openai.com/v1", 1);
  setenv("OPENAI_API_KEY", "sk-openai", 1);
  setenv("ITRAJ_LLM_MODEL", "", 1);  // empty = unset
  o = OpenAiOptions::from_env(defaults);
  EXPECT_EQ(o.base_url, "https://api.openai.com/v1");
  EXPECT_EQ(o.api_key, "sk-openai");
  EXPECT_EQ(o.model, "default-model");

  // ... and the ITRAJ_ names win over them.
  setenv("ITRAJ_LLM_BASE_URL", "http://127.0.0.1:11434/v1", 1);
  setenv("ITRAJ_LLM_API_KEY", "ollama", 1);
  setenv("ITRAJ_LLM_MODEL", "llama3.1:8b", 1);
  o = OpenAiOptions::from_env(defaults);
  EXPECT_EQ(o.base_url, "http://127.0.0.1:11434/v1");
  EXPECT_EQ(o.api_key, "ollama");
  EXPECT_EQ(o.model, "llama3.1:8b");
  EXPECT_EQ(o.max_retries, 7);
}

}  // namespace
}  // namespace itraj::llm
