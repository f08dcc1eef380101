// A progress bar for long work. It draws on stderr only when stderr is a terminal, so logs and
// CI output stay clean; set ITRAJ_PROGRESS=1 to force it, ITRAJ_PROGRESS=0 to silence it.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace itraj {

class ProgressBar {
 public:
  /// total: number of units of work (0 = unknown); label: shown before the bar; unit: e.g. "rec".
  ProgressBar(std::string label, int64_t total, std::string unit = "it");
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Adds n units (thread-safe); redraws at most 10 times a second.
  void add(int64_t n = 1);
  /// Sets a short status text shown after the bar (e.g. the current file).
  void set_status(const std::string& status);
  /// Draws the final state and moves to a new line. Called by the destructor if not called.
  void finish();
  [[nodiscard]] bool enabled() const { return enabled_; }

 private:
  void draw(bool final);
  std::string label_, unit_, status_;
  int64_t total_ = 0, done_ = 0;
  bool enabled_ = false, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::mutex mu_;
};

}  // namespace itraj
