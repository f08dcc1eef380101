// The text tests' check of phrasings: each description interpreted offline under seeds 0-4, with
// no finding, and every blind-suite predicate (text/blind_suite.h) holding on its codes.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "interacttraj/text/blind_suite.h"
#include "interacttraj/text/interpreter.h"

namespace itraj::test {

struct Want {
  std::string text;
  std::vector<std::string> predicates;
};

inline void expect_all(const std::vector<Want>& cases) {
  for (const auto& w : cases) {
    for (uint64_t seed = 0; seed < 5; ++seed) {
      text::InterpretOptions io;
      io.seed = seed;
      const auto r = text::interpret_offline(w.text, {}, io);
      EXPECT_TRUE(r.findings.empty()) << w.text;
      for (const auto& p : w.predicates) {
        const auto c = text::check_predicate(p, r.codes);
        EXPECT_TRUE(c.pass) << "seed " << seed << ": \"" << w.text << "\"\n  " << p << " -> " << c.detail << "\n"
                            << text::report_text(r);
      }
    }
  }
}

}  // namespace itraj::test
