#include "interacttraj/core/error.h"

#include <gtest/gtest.h>

#include <string>

TEST(Format, FormatsLikePrintf) {
  EXPECT_EQ(itraj::format("%s=%d (%.2f)", "x", 3, 1.5), "x=3 (1.50)");
  // Longer than any fixed buffer the implementation might use internally.
  const std::string long_text(5000, 'a');
  EXPECT_EQ(itraj::format("%s", long_text.c_str()).size(), 5000u);
}

TEST(Check, ThrowsErrorWithTheFormattedMessage) {
  try {
    ITRAJ_CHECK(1 + 1 == 3, "file '%s': field %s expected %d, found %d", "a.h5", "n", 3, 2);
    FAIL() << "ITRAJ_CHECK did not throw";
  } catch (const itraj::Error& e) {
    EXPECT_STREQ(e.what(), "file 'a.h5': field n expected 3, found 2");
  }
}

TEST(Check, PassesWhenTheConditionHolds) { EXPECT_NO_THROW(ITRAJ_CHECK(true, "unused")); }

TEST(Assert, AbortsOnABrokenInvariant) { EXPECT_DEATH(ITRAJ_ASSERT(2 < 1), "assertion '2 < 1' failed"); }
