// Command-line reading shared by the benchmarks (bench/*.cc; not part of the library).
//
// One style for every bench: a flag's value is read strictly (the whole word must be a number of
// the asked kind), and a missing value, a malformed number or an unknown flag exits with status 2
// and a message that names the bench, the flag, what was expected and what was found:
//
//   itraj::bench::Args args("bench_x", argc, argv);
//   for (; args.more(); args.step()) {
//     if (args.is("--steps")) steps = args.int_value(1);
//     else if (args.is("--help")) { usage(); return 0; }
//     else args.unknown("see --help");
//   }
#pragma once

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace itraj::bench {

class Args {
 public:
  Args(const char* prog, int argc, char** argv) : prog_(prog), argc_(argc), argv_(argv) {}

  bool more() const { return i_ < argc_; }
  void step() { ++i_; }
  /// The current word (a flag, or a positional argument).
  const char* arg() const { return argv_[i_]; }
  bool is(const char* flag) const { return std::strcmp(argv_[i_], flag) == 0; }

  /// The value after the current flag (consumed); exits 2 when there is none.
  const char* value() {
    if (i_ + 1 >= argc_) fail("needs a value, found the end of the command line");
    flag_ = argv_[i_];
    return argv_[++i_];
  }
  /// An integer value, at least `min`.
  int int_value(long min = std::numeric_limits<int>::min()) {
    const char* s = value();
    const long v = parse_long(s, "an integer");
    if (v < min || v > std::numeric_limits<int>::max()) out_of_range(s, min);
    return static_cast<int>(v);
  }
  uint64_t u64_value() {
    const char* s = value();
    errno = 0;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(s, &end, 10);
    if (*s == '\0' || *s == '-' || *end != '\0' || errno == ERANGE) bad(s, "an unsigned integer");
    return static_cast<uint64_t>(v);
  }
  double double_value() {
    const char* s = value();
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    if (*s == '\0' || *end != '\0' || errno == ERANGE) bad(s, "a number");
    return v;
  }
  /// "1,2,4" -> {1, 2, 4}: at least one integer, each at least `min`.
  std::vector<int> int_list(long min = std::numeric_limits<int>::min()) {
    const char* s = value();
    std::vector<int> out;
    std::string item;
    for (const char* p = s;; ++p) {
      if (*p == ',' || *p == '\0') {
        long v = 0;
        if (!to_long(item.c_str(), &v)) bad(s, "a comma-separated list of integers");
        if (v < min || v > std::numeric_limits<int>::max()) out_of_range(s, min);
        out.push_back(static_cast<int>(v));
        item.clear();
        if (*p == '\0') break;
      } else {
        item += *p;
      }
    }
    return out;
  }

  /// Exits 2: the current word is not a flag this bench knows.
  [[noreturn]] void unknown(const char* hint) const {
    std::fprintf(stderr, "%s: unknown argument '%s' (%s)\n", prog_, argv_[i_], hint);
    std::exit(2);
  }

 private:
  static bool to_long(const char* s, long* v) {
    errno = 0;
    char* end = nullptr;
    *v = std::strtol(s, &end, 10);
    return *s != '\0' && *end == '\0' && errno != ERANGE;
  }
  long parse_long(const char* s, const char* expected) const {
    long v = 0;
    if (!to_long(s, &v)) bad(s, expected);
    return v;
  }
  [[noreturn]] void bad(const char* found, const char* expected) const {
    std::fprintf(stderr, "%s: %s expects %s, found '%s'\n", prog_, flag_, expected, found);
    std::exit(2);
  }
  [[noreturn]] void out_of_range(const char* found, long min) const {
    std::fprintf(stderr, "%s: %s expects integers from %ld to %d, found '%s'\n", prog_, flag_, min,
                 std::numeric_limits<int>::max(), found);
    std::exit(2);
  }
  [[noreturn]] void fail(const char* what) const {
    std::fprintf(stderr, "%s: %s %s\n", prog_, argv_[i_], what);
    std::exit(2);
  }

  const char* prog_;
  int argc_;
  char** argv_;
  int i_ = 1;
  const char* flag_ = "";
};

}  // namespace itraj::bench
