// build-map-library: the maps of the windows of some shards, stored with their map codes, for
// retrieval by code (mapgen/library.h; the library format is in docs/maps.md).
//
//   build-map-library --data data/womd --output data/maps/womd [--max-maps 20000]
//
// Prints how many maps were stored and a histogram of their codes. Exit status: 0 success,
// 1 bad flags, 2 bad input (the message names the file), 3 some windows skipped, or shards left
// out by --on-bad-shard skip (listed).
#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "common/cli.h"
#include "interacttraj/mapgen/library.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Store the map of every window of some interacttraj shards, with its map code (Psi), in a "
      "map library that retrieval picks the nearest map from.\n"
      "  build-map-library --data data/womd --output data/maps/womd",
      "build-map-library"};
  std::vector<std::string> data;
  std::string output;
  long long max_maps = -1;
  int top = 40;
  itraj::mapgen::LibraryBuildOptions o;
  app.add_option("--data", data, "shard files (.h5) or directories of shards")->required();
  app.add_option("--output", output, "library directory to write (index.json + maps.h5)")->required();
  app.add_option("--max-maps", max_maps, "stop after this many maps (default: all)");
  app.add_option("--lane-width-m", o.codes.lane_width_m, "lane width Psi assumes")->capture_default_str();
  app.add_option("--intersection-gap-m", o.codes.intersection_distance_gap_m,
                 "map code dim 4 bin width in metres (paper: 15)")
      ->capture_default_str();
  app.add_option("--on-bad-shard", o.on_bad_shard,
                 "a shard that cannot be read: error (stop, naming it) or skip (leave it out, list it, exit 3)")
      ->check(CLI::IsMember({"error", "skip"}))
      ->capture_default_str();
  app.add_option("--top", top, "codes shown in the histogram (most frequent first)")->capture_default_str();
  for (int i = 0; i < argc; ++i) o.created_by += (i ? " " : "") + std::string(argv[i]);

  return itraj::apps::run(app, argc, argv, [&] {
    o.max_maps = max_maps;
    const auto r = itraj::mapgen::build_map_library(data, output, o);
    std::printf("build-map-library: %lld maps from %lld windows of %lld shard(s) -> %s (%lld skipped)\n",
                static_cast<long long>(r.maps), static_cast<long long>(r.scenes_seen), static_cast<long long>(r.shards),
                output.c_str(), static_cast<long long>(r.skipped));
    std::vector<std::pair<std::array<int, 6>, int64_t>> h(r.histogram.begin(), r.histogram.end());
    std::stable_sort(h.begin(), h.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
    std::printf("%zu distinct codes [same, opposite, up, down, distance bin, ego lane]:\n", h.size());
    for (size_t i = 0; i < h.size() && static_cast<int>(i) < top; ++i) {
      const auto& c = h[i].first;
      std::printf("  [%d, %d, %d, %d, %2d, %d]  %6lld  %5.1f%%\n", c[0], c[1], c[2], c[3], c[4], c[5],
                  static_cast<long long>(h[i].second),
                  100.0 * static_cast<double>(h[i].second) / static_cast<double>(r.maps));
    }
    if (static_cast<int>(h.size()) > top) std::printf("  ... %zu more codes\n", h.size() - static_cast<size_t>(top));
    for (const auto& s : r.skip_reasons) std::fprintf(stderr, "  skipped: %s\n", s.c_str());
    if (r.skipped > static_cast<int64_t>(r.skip_reasons.size()))
      std::fprintf(stderr, "  ... %lld more skipped\n",
                   static_cast<long long>(r.skipped) - static_cast<long long>(r.skip_reasons.size()));
    for (const auto& [file, reason] : r.skipped_shards)
      std::fprintf(stderr, "  skipped shard %s: %s\n", file.c_str(), reason.c_str());
    return r.skipped == 0 && r.skipped_shards.empty() ? 0 : 3;
  });
}
