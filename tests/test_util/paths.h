// Where tests find the repository, the build tree and ../shared/fixtures.
#pragma once

#include <optional>
#include <string>

namespace itraj::test {

/// The repository root (ITRAJ_SOURCE_DIR overrides the one this build was configured from).
[[nodiscard]] std::string source_dir();
/// The build tree (ITRAJ_BINARY_DIR overrides the configured one).
[[nodiscard]] std::string binary_dir();
/// ../shared/fixtures/<relative> when it exists; nullopt otherwise (a user's own clone).
[[nodiscard]] std::optional<std::string> fixture(const std::string& relative);
/// A fresh empty directory under the build tree's Testing/tmp, unique per call.
[[nodiscard]] std::string make_temp_dir(const std::string& tag);

}  // namespace itraj::test

/// Skips the current test with a clear message when a fixture is absent.
#define ITRAJ_REQUIRE_FIXTURE(var, relative)                                                                        \
  const auto var##_opt = ::itraj::test::fixture(relative);                                                          \
  if (!var##_opt)                                                                                                   \
    GTEST_SKIP() << "fixture ../shared/fixtures/" << relative << " is absent (a clone without ../shared): skipped"; \
  const std::string var = *var##_opt
