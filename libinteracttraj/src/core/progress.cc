#include "interacttraj/core/progress.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace itraj {

ProgressBar::ProgressBar(std::string label, int64_t total, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total) {
  const char* env = std::getenv("ITRAJ_PROGRESS");
  if (env != nullptr && std::strcmp(env, "0") == 0) {
    enabled_ = false;
  } else if (env != nullptr && std::strcmp(env, "1") == 0) {
    enabled_ = true;
  } else {
    enabled_ = isatty(STDERR_FILENO) != 0;
  }
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::add(int64_t n) {
  std::lock_guard<std::mutex> lock(mu_);
  done_ += n;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ > std::chrono::milliseconds(100)) {
    last_draw_ = now;
    draw(false);
  }
}

void ProgressBar::set_status(const std::string& status) {
  std::lock_guard<std::mutex> lock(mu_);
  status_ = status;
}

void ProgressBar::finish() {
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_) return;
  finished_ = true;
  if (enabled_) {
    draw(true);
    std::fputc('\n', stderr);
  }
}

void ProgressBar::draw(bool /*final*/) {
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = secs > 0 ? static_cast<double>(done_) / secs : 0.0;
  char line[512];
  if (total_ > 0) {
    const int width = 30;
    const double frac = static_cast<double>(done_) / static_cast<double>(total_);
    const int filled = static_cast<int>(frac * width + 0.5);
    char bar[64];
    for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '.';
    bar[width] = 0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0.0;
    std::snprintf(line, sizeof(line), "\r%s [%s] %lld/%lld %s %.1f %s/s eta %.0fs %s\033[K", label_.c_str(), bar,
                  static_cast<long long>(done_), static_cast<long long>(total_), "", rate, unit_.c_str(), eta,
                  status_.c_str());
  } else {
    std::snprintf(line, sizeof(line), "\r%s %lld %s %.1f %s/s %s\033[K", label_.c_str(), static_cast<long long>(done_),
                  unit_.c_str(), rate, unit_.c_str(), status_.c_str());
  }
  std::fputs(line, stderr);
  std::fflush(stderr);
}

}  // namespace itraj
