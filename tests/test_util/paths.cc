#include "test_util/paths.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>

namespace itraj::test {

std::string source_dir() {
  const char* s = std::getenv("ITRAJ_SOURCE_DIR");
  return s != nullptr ? s : ITRAJ_TEST_SOURCE_DIR;
}

std::string binary_dir() {
  const char* s = std::getenv("ITRAJ_BINARY_DIR");
  return s != nullptr ? s : ITRAJ_TEST_BINARY_DIR;
}

std::optional<std::string> fixture(const std::string& relative) {
  const auto p = std::filesystem::path(source_dir()) / ".." / "shared" / "fixtures" / relative;
  if (!std::filesystem::exists(p)) return std::nullopt;
  return std::filesystem::weakly_canonical(p).string();
}

std::string make_temp_dir(const std::string& tag) {
  static std::atomic<int> counter{0};
  const auto p = std::filesystem::path(binary_dir()) / "Testing" / "tmp" /
                 (tag + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

}  // namespace itraj::test
