// One error style for the whole library (docs/architecture.md, "Errors").
//
//   ITRAJ_CHECK(cond, fmt, ...)  bad *input* (a file, a record, a config key, an LLM answer):
//                                throws itraj::Error whose message says what was expected, what
//                                was found and where (file, field, index).
//   ITRAJ_ASSERT(cond)           a *bug* (a broken invariant of our own code): prints file:line
//                                and aborts, in every build type.
//   ITRAJ_FAIL(fmt, ...)         throws itraj::Error unconditionally.
//
// Only main() catches itraj::Error (apps/common/cli.h does it once for every app).
#pragma once

#include <stdexcept>
#include <string>

namespace itraj {

/// The exception thrown for every user or data error. what() is the full message.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// printf-style formatting into a std::string (no fmt dependency).
[[nodiscard]] std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

namespace detail {
[[noreturn]] void throw_error(const char* file, int line, const std::string& message);
[[noreturn]] void assert_fail(const char* file, int line, const char* expr);
}  // namespace detail

}  // namespace itraj

#define ITRAJ_CHECK(cond, ...)                                                                   \
  do {                                                                                           \
    if (!(cond)) ::itraj::detail::throw_error(__FILE__, __LINE__, ::itraj::format(__VA_ARGS__)); \
  } while (0)

#define ITRAJ_FAIL(...) ::itraj::detail::throw_error(__FILE__, __LINE__, ::itraj::format(__VA_ARGS__))

#define ITRAJ_ASSERT(cond)                                                \
  do {                                                                    \
    if (!(cond)) ::itraj::detail::assert_fail(__FILE__, __LINE__, #cond); \
  } while (0)
