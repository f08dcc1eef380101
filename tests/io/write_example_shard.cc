// Writes the shard that tests/io/read_shard_example_test.sh reads with
// scripts/read_shard_example.py. Usage: io_write_example_shard OUT.h5
//
// Scene 1 (the one the test reads): scenario_id "example-1", 3 agents, 20 steps, ego_index 1,
// the ego's box centre at step 0 is (12.5, -3.25); agent 2 is invalid at steps [0, 6), so
// 20 + 20 + 14 = 54 states are valid.
#include <cstdio>
#include <exception>

#include "interacttraj/io/shard.h"
#include "test_util/scene_builder.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT.h5\n", argv[0]);
    return 2;
  }
  try {
    itraj::io::ShardInfo info;
    info.source = "test";
    itraj::io::ShardWriter w(argv[1], info);
    for (int i = 0; i < 3; ++i) {
      itraj::test::SceneBuilder b(/*num_steps=*/10 + 10 * (i % 2), /*dt_s=*/0.1);
      b.straight_agent({-4.0, 0.0}, 0.0, 5.0);
      b.straight_agent({12.5, -3.25}, 0.5, 8.0);
      b.straight_agent({0.0, 7.0}, 3.0, 2.0).invalidate(0, 6);
      for (int extra = 0; extra < 2 * (i / 2); ++extra) b.straight_agent({extra * 3.0, 1.0}, 0.0, 1.0);
      b.ego(1);
      itraj::scene::Scene s = b.build();
      s.provenance.scenario_id = "example-" + std::to_string(i);
      w.write(s);
    }
    w.close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
