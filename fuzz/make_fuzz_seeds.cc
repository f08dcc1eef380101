// Seed corpora for the shard, GeoPackage and config fuzz targets, made by the project's own code:
//   make_fuzz_seeds shard OUT_DIR    two shards written by ShardWriter (compression 4 and 9) of
//                                    small synthetic scenes that fill every table (agents, lanes
//                                    with links, road lines and edges, areas, stop signs, signals,
//                                    all four label kinds), 1 and 2 scenes;
//   make_fuzz_seeds gpkg OUT_DIR     every geometry blob of the synthetic nuPlan map of the tests
//                                    (tests/test_util/nuplan_fixture.cc: write_map_gpkg), each as
//                                    a GeoPackage blob (route byte 0) and as its bare WKB (1);
//   make_fuzz_seeds config OUT_DIR   config::to_yaml of the default config (route byte 0) and two
//                                    override lists (route byte 1).
// A seed file starts with the target's route byte where the target has one.
#include <sqlite3.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "interacttraj/config/train_config.h"
#include "interacttraj/io/shard.h"
#include "interacttraj/scene/scene.h"
#include "test_util/nuplan_fixture.h"
#include "test_util/scene_builder.h"

namespace fs = std::filesystem;
using namespace itraj;

namespace {

void write_file(const fs::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary);
  f << bytes;
  if (!f) throw std::runtime_error("cannot write " + p.string());
}

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

scene::Scene synthetic_scene(int variant) {
  test::SceneBuilder b(/*num_steps=*/8 + 4 * variant, /*dt_s=*/0.1);
  b.straight_agent({0.0, 0.0}, 0.0, 8.0);
  b.straight_agent({15.0, 3.5}, 0.0, 6.0).invalidate(0, 2);
  b.straight_agent({5.0, -6.0}, 1.5, 1.2, scene::AgentType::kPedestrian, 0.5, 0.5);
  b.lane(10, {{-20, 0}, {0, 0}, {20, 0}}, {11}, {});
  b.lane(11, {{20, 0}, {40, 2}}, {}, {10});
  b.lane(12, {{-20, 3.5}, {20, 3.5}});
  scene::Scene s = b.build();
  s.map.lanes[0].right_neighbors = {12};
  s.map.lanes[2].left_neighbors = {10};
  s.map.lanes[0].type = scene::LaneType::kSurfaceStreet;
  s.map.lanes[0].speed_limit_mps = 13.9;
  s.map.lanes[1].is_junction_internal = true;
  s.map.road_lines.push_back({20, scene::RoadLineType::kBrokenSingleWhite, {{-20, 1.75}, {20, 1.75}}});
  s.map.road_edges.push_back({21, scene::RoadEdgeType::kBoundary, {{-20, -1.75}, {20, -1.75}, {40, 0}}});
  s.map.areas.push_back({22, scene::AreaType::kCrosswalk, {{5, -2}, {8, -2}, {8, 6}, {5, 6}}});
  s.map.stop_signs.push_back({23, {10, 12}, {19.0, -1.0}});
  s.signals.assign(static_cast<size_t>(s.num_steps), {});
  for (size_t k = 0; k < s.signals.size(); ++k) {
    s.signals[k].push_back({11, k < 4 ? scene::SignalState::kStop : scene::SignalState::kGo, {20, 0}});
  }
  s.timestamps_s.clear();
  for (int k = 0; k < s.num_steps; ++k) s.timestamps_s.push_back(100.0 + 0.1 * k);
  s.labels.lane_changes.push_back({1, 3, scene::LaneChangeDirection::kRight, "speedGain"});
  s.labels.junction_passages.push_back({0, 2, 5, scene::TurnDirection::kLeft, false});
  s.labels.follows.push_back({0, 1, 0, 6});
  s.labels.conflicts.push_back({0, 2, scene::ConflictType::kCrossing, 4, 0, 1.5, -1.0});
  s.tracks_to_predict = {1};
  s.objects_of_interest = {2};
  s.provenance.source = "sumo";
  s.provenance.file = "fuzz-seed.fcd.xml";
  s.provenance.scenario_id = "seed-" + std::to_string(variant);
  return s;
}

void shard_seeds(const fs::path& out) {
  // Compressed only: an uncompressed shard preallocates whole chunks (6 MB for these scenes),
  // far beyond what a fuzzer can mutate usefully.
  for (int level : {4, 9}) {
    const fs::path p = out / ("shard-level" + std::to_string(level) + ".h5");
    io::ShardInfo info;
    info.source = "sumo";
    info.created_by = "make_fuzz_seeds";
    io::ShardWriter w(p.string(), info, level);
    for (int v = 0; v < (level == 4 ? 1 : 2); ++v) w.write(synthetic_scene(v));
    w.close();
  }
}

void gpkg_seeds(const fs::path& out) {
  const fs::path map = out / "nuplan-map.gpkg.tmp";
  test::nuplan::write_map_gpkg(map.string());
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(map.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    throw std::runtime_error("cannot open " + map.string());
  }
  // Every geometry column gpkg_geometry_columns lists, every row.
  std::vector<std::pair<std::string, std::string>> columns;
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "SELECT table_name, column_name FROM gpkg_geometry_columns", -1, &st, nullptr);
  while (sqlite3_step(st) == SQLITE_ROW) {
    columns.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)),
                         reinterpret_cast<const char*>(sqlite3_column_text(st, 1)));
  }
  sqlite3_finalize(st);
  int n = 0;
  for (const auto& [table, column] : columns) {
    const std::string sql = "SELECT \"" + column + "\" FROM \"" + table + "\"";
    sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr);
    while (sqlite3_step(st) == SQLITE_ROW) {
      const auto* blob = static_cast<const char*>(sqlite3_column_blob(st, 0));
      const std::string b(blob, static_cast<size_t>(sqlite3_column_bytes(st, 0)));
      if (b.size() < 8) continue;
      const size_t envelope[] = {0, 32, 48, 48, 64, 0, 0, 0};
      const size_t header = 8 + envelope[(static_cast<uint8_t>(b[3]) >> 1) & 7];
      write_file(out / (table + "-" + std::to_string(n) + ".gpkg"), std::string(1, '\0') + b);
      if (header <= b.size())
        write_file(out / (table + "-" + std::to_string(n) + ".wkb"), std::string(1, '\1') + b.substr(header));
      ++n;
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  fs::remove(map);
  std::printf("make_fuzz_seeds: %d geometry blobs from %zu columns\n", n, columns.size());
}

void config_seeds(const fs::path& out) {
  write_file(out / "default.yaml", std::string(1, '\0') + config::to_yaml(config::TrainConfig{}));
  write_file(out / "overrides-1.txt",
             std::string(1, '\1') + "train.lr=1e-4\ndata.train=[a, b]\nmodel.variant=lctgen_like");
  write_file(out / "overrides-2.txt", std::string(1, '\1') + "codes.max_vehicles=16\nloss.relative_distance=0.5");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s shard|gpkg|config OUT_DIR\n", argv[0]);
    return 2;
  }
  try {
    const std::string what = argv[1];
    const fs::path out = argv[2];
    fs::create_directories(out);
    if (what == "shard")
      shard_seeds(out);
    else if (what == "gpkg")
      gpkg_seeds(out);
    else if (what == "config")
      config_seeds(out);
    else
      throw std::runtime_error("unknown seed kind '" + what + "'");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_fuzz_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
