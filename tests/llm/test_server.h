// An OpenAI-compatible chat server in the test process, on 127.0.0.1 and a free port, whose
// answers each test scripts: handler(index, request, response) with index = 0, 1, ... the number
// of the request. Every request is recorded. Only loopback, no fixed port.
#pragma once

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace itraj::test {

struct RecordedRequest {
  std::string method, path, body;
  httplib::Headers headers;
  [[nodiscard]] nlohmann::json json() const { return nlohmann::json::parse(body); }
  [[nodiscard]] bool has_header(const std::string& name) const { return headers.find(name) != headers.end(); }
  [[nodiscard]] std::string header(const std::string& name) const {
    auto it = headers.find(name);
    return it == headers.end() ? "" : it->second;
  }
};

/// The body of a successful chat completion carrying `content`.
inline std::string completion_body(const std::string& content, const std::string& finish_reason = "stop") {
  nlohmann::json j = {
      {"id", "chatcmpl-test"},
      {"object", "chat.completion"},
      {"model", "test-model"},
      {"choices",
       {{{"index", 0}, {"message", {{"role", "assistant"}, {"content", content}}}, {"finish_reason", finish_reason}}}},
      {"usage", {{"prompt_tokens", 10}, {"completion_tokens", 5}, {"total_tokens", 15}}}};
  return j.dump();
}

class TestServer {
 public:
  using Handler = std::function<void(int index, const httplib::Request&, httplib::Response&)>;

  explicit TestServer(Handler handler) : handler_(std::move(handler)) {
    server_.Post(R"(/.*)", [this](const httplib::Request& req, httplib::Response& res) {
      int index;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        index = static_cast<int>(recorded_.size());
        recorded_.push_back({req.method, req.path, req.body, req.headers});
      }
      handler_(index, req, res);
    });
    port_ = server_.bind_to_any_port("127.0.0.1");
    if (port_ <= 0) throw std::runtime_error("test server: could not bind 127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!server_.is_running() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (!server_.is_running()) throw std::runtime_error("test server: did not start");
  }

  ~TestServer() {
    release();
    server_.stop();
    thread_.join();
  }

  TestServer(const TestServer&) = delete;
  TestServer& operator=(const TestServer&) = delete;

  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] std::string base_url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }

  [[nodiscard]] int request_count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return static_cast<int>(recorded_.size());
  }
  [[nodiscard]] std::vector<RecordedRequest> recorded() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return recorded_;
  }

  /// For slow handlers: blocks until release() (the destructor calls it) or `max_s` passed, so
  /// that a test never waits for a sleeping handler at teardown.
  void wait_or_release(double max_s) {
    std::unique_lock<std::mutex> lock(mutex_);
    released_cv_.wait_for(lock, std::chrono::duration<double>(max_s), [this] { return released_; });
  }
  void release() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      released_ = true;
    }
    released_cv_.notify_all();
  }

 private:
  Handler handler_;
  httplib::Server server_;
  int port_ = 0;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::vector<RecordedRequest> recorded_;
  std::condition_variable released_cv_;
  bool released_ = false;
};

}  // namespace itraj::test
