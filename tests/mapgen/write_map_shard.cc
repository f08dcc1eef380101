// Writes a shard of four procedurally built windows (for the build-map-library app test):
// codes [2, 1, 0, 0, -1, 1] twice, [3, 2, 2, 1, 1, 2] and [1, 0, 1, 0, 0, 1].
#include <array>
#include <cstdio>

#include "interacttraj/io/shard.h"
#include "interacttraj/mapgen/builder.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT.h5\n", argv[0]);
    return 1;
  }
  using itraj::codes::MapCode;
  itraj::io::ShardInfo info;
  info.source = "generated";
  itraj::io::ShardWriter w(argv[1], info);
  for (const auto& a : {std::array<int, 6>{2, 1, 0, 0, -1, 1}, std::array<int, 6>{2, 1, 0, 0, -1, 1},
                        std::array<int, 6>{3, 2, 2, 1, 1, 2}, std::array<int, 6>{1, 0, 1, 0, 0, 1}}) {
    w.write(itraj::mapgen::map_scene(itraj::mapgen::build_map(MapCode::from_array(a), {})));
  }
  w.close();
  return 0;
}
