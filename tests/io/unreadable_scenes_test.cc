// io::UnreadableScenes: the per-shard tally of scenes that could not be read (--on-bad-shard skip).
#include "interacttraj/io/unreadable_scenes.h"

#include <gtest/gtest.h>

namespace itraj::io {
namespace {

TEST(UnreadableScenes, CountsPerShardKeepsTheFirstFailureAndSortsByPath) {
  UnreadableScenes u;
  EXPECT_TRUE(u.empty());
  EXPECT_EQ(u.total(), 0);
  EXPECT_TRUE(u.summaries().empty());
  u.add("b.h5", 7, "checksum mismatch in dataset agents/x");
  u.add("a.h5", 3, "bad layout");
  u.add("b.h5", 2, "checksum mismatch in dataset agents/y");  // not the first: only counted
  EXPECT_FALSE(u.empty());
  EXPECT_EQ(u.total(), 3);
  ASSERT_EQ(u.by_shard().size(), 2u);
  EXPECT_EQ(u.by_shard().at("b.h5").count, 2);
  EXPECT_EQ(u.by_shard().at("b.h5").first_index, 7);
  EXPECT_EQ(u.by_shard().at("b.h5").first_reason, "checksum mismatch in dataset agents/x");
  const auto s = u.summaries();
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].first, "a.h5");
  EXPECT_EQ(s[0].second, "1 scene(s) could not be read and were left out; the first, scene 3: bad layout");
  EXPECT_EQ(s[1].first, "b.h5");
  EXPECT_EQ(
      s[1].second,
      "2 scene(s) could not be read and were left out; the first, scene 7: checksum mismatch in dataset agents/x");
  EXPECT_EQ(u.summaries("window")[0].second,
            "1 window(s) could not be read and were left out; the first, window 3: bad layout");
}

}  // namespace
}  // namespace itraj::io
