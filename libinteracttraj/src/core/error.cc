#include "interacttraj/core/error.h"

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace itraj {

std::string format(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, copy);
  va_end(copy);
  std::string out;
  if (n > 0) {
    std::vector<char> buf(static_cast<size_t>(n) + 1);
    std::vsnprintf(buf.data(), buf.size(), fmt, args);
    out.assign(buf.data(), static_cast<size_t>(n));
  }
  va_end(args);
  return out;
}

namespace detail {

void throw_error(const char* /*file*/, int /*line*/, const std::string& message) {
  // The message is for users: it names their file and field, not our source line.
  throw Error(message);
}

void assert_fail(const char* file, int line, const char* expr) {
  std::fprintf(stderr, "interacttraj internal error: %s:%d: assertion '%s' failed\n", file, line, expr);
  std::abort();
}

}  // namespace detail
}  // namespace itraj
