// io::ShardSequence: the shard rotation shared by preprocess and sumo-corpus.
#include "interacttraj/io/shard_sequence.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "interacttraj/core/error.h"
#include "interacttraj/io/shard.h"
#include "test_util/paths.h"
#include "test_util/scene_builder.h"

namespace itraj::io {
namespace {

namespace fs = std::filesystem;

scene::Scene scene_with_x(double x0) {
  scene::Scene s = test::SceneBuilder(5, 0.1).straight_agent({x0, 0}, 0, 1).build();
  s.provenance.scenario_id = "s" + std::to_string(static_cast<int>(x0));
  return s;
}

TEST(ShardSequence, RotatesEveryNScenesInOrderAndNamesTheShards) {
  const std::string dir = test::make_temp_dir("shard_sequence");
  ShardInfo info;
  info.source = "test";
  {
    ShardSequence seq(dir, "run", info, 2, 1);
    EXPECT_TRUE(seq.shards().empty());
    EXPECT_TRUE(fs::is_empty(dir));  // nothing until the first write
    for (int i = 0; i < 5; ++i) seq.write(scene_with_x(i));
    ASSERT_EQ(seq.shards().size(), 3u);
    EXPECT_EQ(seq.shards()[0].name, "run-00000.h5");
    EXPECT_EQ(seq.shards()[1].name, "run-00001.h5");
    EXPECT_EQ(seq.shards()[2].name, "run-00002.h5");
    EXPECT_EQ(seq.shards()[0].scenes, 2);
    EXPECT_EQ(seq.shards()[1].scenes, 2);
    EXPECT_EQ(seq.shards()[2].scenes, 1);
    seq.close();
    // After close, a write starts the next shard.
    seq.write(scene_with_x(5));
    EXPECT_EQ(seq.shards().size(), 4u);
  }  // the destructor closes run-00003.h5
  int k = 0;
  for (const char* name : {"run-00000.h5", "run-00001.h5", "run-00002.h5", "run-00003.h5"}) {
    const ShardReader r((fs::path(dir) / name).string());
    for (long long i = 0; i < r.num_scenes(); ++i, ++k) {
      EXPECT_EQ(r.read(i).provenance.scenario_id, "s" + std::to_string(k)) << name;
    }
  }
  EXPECT_EQ(k, 6);
}

TEST(ShardSequence, RejectsFewerThanOneScenePerShard) {
  EXPECT_THROW(ShardSequence("/nonexistent", "x", ShardInfo{}, 0, 1), itraj::Error);
}

}  // namespace
}  // namespace itraj::io
