// Shards: exact round trip of every Scene field, random access, error messages, crash safety.
#include "interacttraj/io/shard.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "interacttraj/core/error.h"
#include "interacttraj/core/version.h"
#include "test_util/paths.h"
#include "test_util/scene_builder.h"
#include "test_util/shard_damage.h"

namespace itraj::io {
namespace {

namespace fs = std::filesystem;
using scene::AgentType;
using scene::Scene;
using scene::Vec2;
using test::SceneBuilder;

// ---- scenes -------------------------------------------------------------------------------------

/// A scene with every field of Scene populated with distinct, non-round values. `k` varies the
/// counts (agents, lanes, points, labels) so that consecutive scenes have different shapes.
Scene full_scene(int k) {
  const int T = 11 + k;  // different num_steps per scene
  SceneBuilder b(T, 0.1);
  b.straight_agent({1.0 / 3.0, -2.0 / 7.0}, 0.25 + k, 10.0 + 0.1 * k);
  b.straight_agent({-20.5, 3.5}, -M_PI / 3, 7.7, AgentType::kCyclist, 1.8, 0.6);
  b.straight_agent({5.0, 5.0}, 1.0, 1.3, AgentType::kPedestrian, 0.5, 0.5).invalidate(0, T);
  for (int extra = 0; extra < k; ++extra) {
    b.straight_agent({30.0 + extra, -1.0}, M_PI, 12.0, AgentType::kOther).invalidate(2, 4);
  }
  b.lane(-5, {{-50, 0}, {0, 0.1}, {50, 1e-9}}, /*exits=*/{7, 8}, /*entries=*/{-6});
  b.lane(7, {{50, 0}, {60, 2}}, {}, {-5});
  b.ego(1);
  Scene s = b.build();

  s.agents[0].id = -42;  // negative ids survive
  s.agents[0].name = "veh_0.long-name-" + std::string(300, 'x');
  s.agents[1].name = "c";
  s.agents[1].height_m = 1.1;
  s.agents[2].id = std::numeric_limits<int64_t>::min();
  // agents[2] has no valid state at all; its states are the builder's zeroed AgentState{}.
  s.agents[0].states[3].vx_mps = 1e-300;  // a tiny double keeps every bit

  for (int t = 0; t < T; ++t) s.timestamps_s.push_back(1.6e9 + 0.1 * t + k);
  s.current_time_index = 3 + k;
  s.tracks_to_predict = {0, 2};
  s.objects_of_interest = {-42, 9000000000LL};

  scene::Lane& l0 = s.map.lanes[0];
  l0.type = scene::LaneType::kFreeway;
  l0.speed_limit_mps = 29.0576;
  l0.interpolating = true;
  l0.left_neighbors = {11, 12, 13};
  l0.right_neighbors = {-14};
  scene::Lane& l1 = s.map.lanes[1];
  l1.is_junction_internal = true;
  l1.type = scene::LaneType::kBikeLane;
  for (int i = 0; i < k; ++i) {
    scene::Lane l;
    l.id = 100 + i;
    l.centerline.assign(static_cast<size_t>(i + 1), Vec2{i * 0.5, -i * 0.25});
    s.map.lanes.push_back(l);
  }
  s.map.road_lines.push_back({3, scene::RoadLineType::kSolidDoubleYellow, {{0, 1}, {2, 3}}});
  s.map.road_lines.push_back({-4, scene::RoadLineType::kPassingDoubleYellow, {}});
  s.map.road_edges.push_back({5, scene::RoadEdgeType::kMedian, {{1, 1}, {2, 2}, {3, 3.5}}});
  s.map.areas.push_back({6, scene::AreaType::kSpeedBump, {{0, 0}, {1, 0}, {1, 1}}});
  s.map.areas.push_back({-7, scene::AreaType::kDriveway, {{0, 0}, {-1, 0}, {-1, -1}, {0, -1}}});
  s.map.stop_signs.push_back({8, {-5, 7}, Vec2{12.25, -0.125}});
  s.map.stop_signs.push_back({9, {}, Vec2{0, 0}});

  s.signals.resize(static_cast<size_t>(T));
  for (int t = 0; t < T; ++t) {
    for (int j = 0; j < t % 3; ++j) {  // 0, 1, 2, 0, ... states per step
      s.signals[static_cast<size_t>(t)].push_back(
          {7 + j, static_cast<scene::SignalState>((t + j) % 9), Vec2{50.0 + j, -0.5 * t}});
    }
  }

  s.labels.lane_changes.push_back(
      {0, 4, scene::LaneChangeDirection::kRight, "strategic|urgent|" + std::string(1000, 'r')});
  s.labels.lane_changes.push_back({1, 2, scene::LaneChangeDirection::kLeft, ""});
  s.labels.junction_passages.push_back({1, 3, 7, scene::TurnDirection::kPartlyLeft});
  s.labels.junction_passages.push_back({0, 8, 9, scene::TurnDirection::kRight, /*roundabout=*/true});
  s.labels.follows.push_back({0, 1, 0, T - 1});
  s.labels.conflicts.push_back({0, 1, scene::ConflictType::kCrossing, 5, 1, 1.75, -1.0});
  s.labels.conflicts.push_back({1, 0, scene::ConflictType::kMerging, 6, -1, -1.0, 0.3});

  s.frame = scene::FrameKind::kEgoAtWindowStart;
  s.provenance.source = "sumo";
  s.provenance.file = "/data/runs/" + std::string(500, 'f') + ".fcd.xml";
  s.provenance.scenario_id = "run-" + std::to_string(k);
  s.provenance.record_offset = 1234567890123LL + k;
  s.provenance.window_start = 40 + k;
  return s;
}

/// A scene with no map, no signals, no labels, no timestamps (a generated scene).
Scene bare_scene() {
  Scene s = SceneBuilder(5, 0.5).straight_agent({0, 0}, 0, 1).build();
  s.provenance.source = "generated";
  s.provenance.scenario_id = "bare";
  return s;
}

ShardInfo example_info() {
  ShardInfo info;
  info.source = "sumo";
  info.window.window_s = 4.5;
  info.window.stride_s = 1.5;
  info.window.max_vehicles = 16;
  info.window.range_m = 75.25;
  info.window.start_s = 0.5;
  info.converter_version = "9.8.7-test";
  info.created_by = "shard_test --flag value";
  return info;
}

void write_shard(const std::string& path, const std::vector<Scene>& scenes) {
  ShardWriter w(path, example_info());
  for (const auto& s : scenes) w.write(s);
  w.close();
}

/// Runs f, expects an itraj::Error whose message contains every one of `parts`.
void expect_error(const std::function<void()>& f, std::initializer_list<std::string> parts) {
  try {
    f();
  } catch (const Error& e) {
    const std::string msg = e.what();
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
    return;
  }
  ADD_FAILURE() << "no itraj::Error thrown";
}

/// Overwrites a root attribute of an existing HDF5 file with a scalar of the given type.
void set_root_attr(const std::string& path, const char* name, const std::function<void(hid_t)>& write) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  if (H5Aexists(f, name) > 0) H5Adelete(f, name);
  write(f);
  H5Fclose(f);
}

// ---- round trip ---------------------------------------------------------------------------------

TEST(Shard, RoundTripsEveryFieldOfSeveralScenesExactly) {
  const std::string dir = test::make_temp_dir("shard");
  const std::string path = dir + "/a.h5";
  const std::vector<Scene> scenes = {full_scene(0), bare_scene(), full_scene(3), full_scene(1)};
  write_shard(path, scenes);

  ShardReader r(path);
  ASSERT_EQ(r.num_scenes(), 4);
  EXPECT_EQ(r.path(), path);
  for (int64_t i = 0; i < r.num_scenes(); ++i) {
    const Scene got = r.read(i);
    EXPECT_TRUE(got == scenes[static_cast<size_t>(i)]) << "scene " << i << " differs";
  }
  // Spot checks that make a failure readable (and guard against == comparing too little).
  const Scene s0 = r.read(0);
  EXPECT_EQ(s0.agents[0].id, -42);
  EXPECT_EQ(s0.agents[0].name.size(), 16u + 300u);
  EXPECT_EQ(s0.agents[0].states[3].vx_mps, 1e-300);
  EXPECT_EQ(s0.labels.lane_changes[0].reason.size(), 17u + 1000u);
  EXPECT_EQ(s0.map.lanes[0].left_neighbors, (std::vector<int64_t>{11, 12, 13}));
  EXPECT_EQ(s0.map.lanes[0].exit_lanes, (std::vector<int64_t>{7, 8}));
  EXPECT_EQ(s0.map.lanes[0].entry_lanes, (std::vector<int64_t>{-6}));
  EXPECT_EQ(s0.map.lanes[0].centerline[2].y, 1e-9);
  EXPECT_EQ(s0.frame, scene::FrameKind::kEgoAtWindowStart);
  EXPECT_EQ(s0.provenance.record_offset, 1234567890123LL);
  const Scene s2 = r.read(2);
  EXPECT_EQ(s2.num_steps, 14);                       // 11 + k with k = 3
  EXPECT_EQ(s2.agents.size(), 6u);                   // 3 + k
  EXPECT_EQ(s2.map.lanes.size(), 5u);                // 2 + k
  EXPECT_EQ(s2.map.lanes[4].centerline.size(), 3u);  // lane 100 + i has i + 1 points, i = 2
}

TEST(Shard, RoundTripsAnAgentWithoutAnyValidState) {
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  write_shard(path, {full_scene(0)});
  const Scene got = ShardReader(path).read(0);
  ASSERT_EQ(got.agents.size(), 3u);
  for (const auto& st : got.agents[2].states) EXPECT_FALSE(st.valid);
  EXPECT_EQ(got.agents[2].id, std::numeric_limits<int64_t>::min());
  EXPECT_EQ(got.agents[2].type, AgentType::kPedestrian);
}

TEST(Shard, RoundTripsASceneWithoutMapAsEmpty) {
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  write_shard(path, {bare_scene()});
  const Scene got = ShardReader(path).read(0);
  EXPECT_EQ(got.map.num_features(), 0u);
  EXPECT_TRUE(got.signals.empty());
  EXPECT_TRUE(got.timestamps_s.empty());
  EXPECT_TRUE(got.labels.empty());
  EXPECT_TRUE(got == bare_scene());
}

TEST(Shard, KeepsStepsWithoutSignalsDistinctFromNoSignals) {
  // signals = T empty steps is not the same Scene as signals = {}.
  Scene s = bare_scene();
  s.signals.resize(static_cast<size_t>(s.num_steps));
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  write_shard(path, {s, bare_scene()});
  ShardReader r(path);
  EXPECT_EQ(r.read(0).signals.size(), 5u);
  EXPECT_TRUE(r.read(1).signals.empty());
}

TEST(Shard, RecordsTheShardInfo) {
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  write_shard(path, {bare_scene()});
  ShardReader r(path);
  const ShardInfo& got = r.info();
  const ShardInfo want = example_info();
  EXPECT_EQ(got.source, want.source);
  EXPECT_EQ(got.converter_version, want.converter_version);
  EXPECT_EQ(got.created_by, want.created_by);
  EXPECT_EQ(got.window.window_s, 4.5);
  EXPECT_EQ(got.window.stride_s, 1.5);
  EXPECT_EQ(got.window.max_vehicles, 16);
  EXPECT_EQ(got.window.range_m, 75.25);
  EXPECT_EQ(got.window.start_s, 0.5);
}

TEST(Shard, RecordsTheLibraryVersionWhenConverterVersionIsEmpty) {
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  ShardInfo info = example_info();
  info.converter_version.clear();
  {
    ShardWriter w(path, info);
    w.write(bare_scene());
  }
  EXPECT_EQ(ShardReader(path).info().converter_version, std::string(kVersion));
}

TEST(Shard, ReadsScenesInAnyOrder) {
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  const std::vector<Scene> scenes = {full_scene(2), full_scene(0), full_scene(1)};
  write_shard(path, scenes);
  ShardReader r(path);
  EXPECT_TRUE(r.read(2) == scenes[2]);
  EXPECT_TRUE(r.read(0) == scenes[0]);
  EXPECT_TRUE(r.read(1) == scenes[1]);
  EXPECT_TRUE(r.read(2) == scenes[2]);
}

TEST(Shard, RoundTripsManyScenesAcrossChunkBoundaries) {
  // 120 scenes x 25 agents x 20 steps = 60000 state rows: the writer flushes whole chunks
  // (64 KiB / 48 B = 1365 rows) many times while scenes continue, and scenes straddle chunks.
  const std::string path = test::make_temp_dir("shard") + "/many.h5";
  auto make = [](int i) {
    SceneBuilder b(20, 0.1);
    for (int a = 0; a < 25; ++a) b.straight_agent({i + 0.5 * a, -a * 0.75}, 0.01 * a, 3.0 + i);
    b.lane(i, {{0, 0}, {i * 1.0, 2.0}});
    Scene s = b.build();
    s.provenance.scenario_id = "s" + std::to_string(i);
    return s;
  };
  {
    ShardWriter w(path, example_info());
    for (int i = 0; i < 120; ++i) w.write(make(i));
    EXPECT_EQ(w.num_scenes(), 120);
  }
  ShardReader r(path);
  ASSERT_EQ(r.num_scenes(), 120);
  for (int i : {119, 0, 57, 28, 29, 91}) EXPECT_TRUE(r.read(i) == make(i)) << "scene " << i;
}

// ---- writer behaviour ---------------------------------------------------------------------------

TEST(ShardWriter, WritesUnderThePartialNameUntilClose) {
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  ShardWriter w(path, example_info());
  w.write(bare_scene());
  EXPECT_TRUE(fs::exists(path + ".partial"));
  EXPECT_FALSE(fs::exists(path));
  w.close();
  EXPECT_FALSE(fs::exists(path + ".partial"));
  EXPECT_TRUE(fs::exists(path));
  EXPECT_EQ(ShardReader(path).num_scenes(), 1);
}

TEST(ShardWriter, DestructorCloses) {
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  {
    ShardWriter w(path, example_info());
    w.write(bare_scene());
    w.write(bare_scene());
  }
  EXPECT_FALSE(fs::exists(path + ".partial"));
  EXPECT_EQ(ShardReader(path).num_scenes(), 2);
}

TEST(ShardWriter, LeavesThePartialFileWhenUnwindingFromAnError) {
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  try {
    ShardWriter w(path, example_info());
    w.write(bare_scene());
    throw std::runtime_error("converter failed half-way");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(fs::exists(path));
  ASSERT_TRUE(fs::exists(path + ".partial"));
  // The partial file is an HDF5 file, but one that was never closed by the writer.
  expect_error([&] { ShardReader r(path + ".partial"); }, {path + ".partial", "never closed"});
}

TEST(ShardWriter, CloseTwiceIsFineAndWriteAfterCloseThrows) {
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  ShardWriter w(path, example_info());
  w.write(bare_scene());
  w.close();
  w.close();
  EXPECT_EQ(w.num_scenes(), 1);
  expect_error([&] { w.write(bare_scene()); }, {path, "after close"});
}

TEST(ShardWriter, RejectsAnInvalidSceneAndKeepsTheShardUsable) {
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  ShardWriter w(path, example_info());
  Scene bad = full_scene(0);
  bad.agents[1].states.pop_back();  // 10 states, num_steps 11
  expect_error([&] { w.write(bad); }, {path, "scene 0", "run-0", "agent 1", "expected num_steps"});
  Scene nul = bare_scene();
  nul.agents[0].name = std::string("a\0b", 3);
  expect_error([&] { w.write(nul); }, {path, "NUL"});
  w.write(full_scene(1));
  w.close();
  ShardReader r(path);
  ASSERT_EQ(r.num_scenes(), 1);
  EXPECT_TRUE(r.read(0) == full_scene(1));
}

TEST(ShardWriter, RejectsABadCompressionLevel) {
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  expect_error([&] { ShardWriter w(path, example_info(), 10); }, {path, "compression_level", "10"});
}

TEST(ShardWriter, WritesUncompressedShardsToo) {
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  {
    ShardWriter w(path, example_info(), /*compression_level=*/0);
    w.write(full_scene(2));
  }
  EXPECT_TRUE(ShardReader(path).read(0) == full_scene(2));
}

// ---- checksums ----------------------------------------------------------------------------------

/// Every dataset under the root of an HDF5 file (path, has the Fletcher-32 filter).
std::vector<std::pair<std::string, bool>> datasets_and_fletcher32(const std::string& path) {
  std::vector<std::pair<std::string, bool>> out;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0);
  if (f < 0) return out;
  auto visit = [](hid_t obj, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    if (info->type != H5O_TYPE_DATASET) return 0;
    const hid_t ds = H5Dopen2(obj, name, H5P_DEFAULT);
    const hid_t dcpl = H5Dget_create_plist(ds);
    unsigned flags = 0;
    size_t nelmts = 0;
    char fname[32];
    const bool has =
        H5Pget_filter_by_id2(dcpl, H5Z_FILTER_FLETCHER32, &flags, &nelmts, nullptr, sizeof fname, fname, nullptr) >= 0;
    H5Pclose(dcpl);
    H5Dclose(ds);
    static_cast<std::vector<std::pair<std::string, bool>>*>(data)->emplace_back(name, has);
    return 0;
  };
  {
    H5E_auto2_t func = nullptr;
    void* cd = nullptr;
    H5Eget_auto2(H5E_DEFAULT, &func, &cd);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // H5Pget_filter_by_id2 fails loudly when absent
    H5Ovisit(f, H5_INDEX_NAME, H5_ITER_NATIVE, visit, &out);
    H5Eset_auto2(H5E_DEFAULT, func, cd);
  }
  H5Fclose(f);
  return out;
}

TEST(ShardWriter, PutsAFletcher32ChecksumOnEveryDataset) {
  const std::string dir = test::make_temp_dir("shard");
  for (int level : {0, 4}) {
    const std::string path = dir + "/l" + std::to_string(level) + ".h5";
    {
      ShardWriter w(path, example_info(), level);
      w.write(full_scene(1));
    }
    const auto sets = datasets_and_fletcher32(path);
    EXPECT_GT(sets.size(), 30u);  // every column of every table, and the scene offsets
    // HDF5 refuses the Fletcher-32 filter on variable-length strings (their bytes live on the
    // global heap anyway); every other column carries the checksum.
    const std::set<std::string> strings = {"scenes/source", "scenes/file", "scenes/scenario_id", "agents/name",
                                           "labels/lane_changes/reason"};
    for (const auto& [name, has] : sets) {
      if (strings.count(name) == 0) EXPECT_TRUE(has) << name << " (level " << level << ")";
    }
    EXPECT_TRUE(ShardReader(path).checksummed());
  }
}

TEST(ShardReader, DetectsAChecksumMismatchInAnUncompressedColumn) {
  const std::string path = test::make_temp_dir("shard") + "/damaged.h5";
  {
    ShardWriter w(path, example_info(), /*compression_level=*/0);
    w.write(full_scene(2));
  }
  // One bit of the first stored length, as a bad disk block would flip it. Without a checksum
  // this reads back as a different, perfectly plausible double.
  EXPECT_GT(test::damage_first_chunk(path, "agents/length_m"), 8u);
  const ShardReader r(path);  // the file attributes and scene offsets are intact
  EXPECT_TRUE(r.checksummed());
  expect_error([&] { (void)r.read(0); }, {path, "agents/length_m", "checksum mismatch"});
}

TEST(ShardReader, ReadsAShardWrittenWithoutChecksumsAsUnchecked) {
  const std::string path = test::make_temp_dir("shard") + "/old.h5";
  write_shard(path, {full_scene(0)});
  {
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Adelete(f, "checksum"), 0);  // as written before 2026-12-22
    H5Fclose(f);
  }
  const ShardReader r(path);
  EXPECT_FALSE(r.checksummed());
  EXPECT_TRUE(r.read(0) == full_scene(0));
}

TEST(ShardWriter, ReplacesAnExistingShardOnClose) {
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  write_shard(path, {bare_scene(), bare_scene()});
  write_shard(path, {full_scene(0)});
  ShardReader r(path);
  ASSERT_EQ(r.num_scenes(), 1);
  EXPECT_TRUE(r.read(0) == full_scene(0));
}

TEST(ShardWriter, NamesTheFileWhenItCannotBeCreated) {
  const std::string path = test::make_temp_dir("shard") + "/no/such/dir/a.h5";
  expect_error([&] { ShardWriter w(path, example_info()); }, {path + ".partial", "cannot create"});
}

// ---- reader errors ------------------------------------------------------------------------------

TEST(ShardReader, FailsOnAMissingFile) {
  const std::string path = test::make_temp_dir("shard") + "/missing.h5";
  expect_error([&] { ShardReader r(path); }, {path, "no such file"});
}

TEST(ShardReader, FailsOnAFileThatIsNotHdf5) {
  const std::string path = test::make_temp_dir("shard") + "/text.h5";
  std::ofstream(path) << "this is not an HDF5 file\n";
  expect_error([&] { ShardReader r(path); }, {path, "not an HDF5 file"});
}

TEST(ShardReader, FailsOnAWrongMagic) {
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  write_shard(path, {bare_scene()});
  set_root_attr(path, "magic", [](hid_t f) {
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, 9);
    const hid_t sp = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(f, "magic", t, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, t, "otherfmt");
    H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
  });
  expect_error([&] { ShardReader r(path); }, {path, "magic 'otherfmt'", std::string("expected '") + kShardMagic + "'"});
}

TEST(ShardReader, FailsOnAnHdf5FileWithoutMagic) {
  const std::string path = test::make_temp_dir("shard") + "/plain.h5";
  H5Fclose(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  expect_error([&] { ShardReader r(path); }, {path, "without a 'magic'", kShardMagic});
}

TEST(ShardReader, FailsOnAnotherSchemaVersionWithAHint) {
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  write_shard(path, {bare_scene()});
  set_root_attr(path, "schema_version", [](hid_t f) {
    const int64_t v = kShardSchemaVersion + 1;
    const hid_t sp = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(f, "schema_version", H5T_STD_I64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_INT64, &v);
    H5Aclose(a);
    H5Sclose(sp);
  });
  expect_error([&] { ShardReader r(path); }, {path, "schema_version " + std::to_string(kShardSchemaVersion + 1),
                                              "expected " + std::to_string(kShardSchemaVersion), "HINT", "preprocess"});
}

TEST(ShardReader, FailsOnAnIndexOutOfRange) {
  const std::string path = test::make_temp_dir("shard") + "/a.h5";
  write_shard(path, {bare_scene(), bare_scene()});
  ShardReader r(path);
  expect_error([&] { (void)r.read(2); }, {path, "scene index 2 out of range", "[0, 2)"});
  expect_error([&] { (void)r.read(-1); }, {path, "scene index -1 out of range"});
}

TEST(ShardReader, ReadsAnEmptyShard) {
  const std::string path = test::make_temp_dir("shard") + "/empty.h5";
  write_shard(path, {});
  ShardReader r(path);
  EXPECT_EQ(r.num_scenes(), 0);
  expect_error([&] { (void)r.read(0); }, {path, "[0, 0)"});
}

// ---- list_shards --------------------------------------------------------------------------------

TEST(ListShards, ListsTheH5FilesOfADirectorySorted) {
  const std::string dir = test::make_temp_dir("shard");
  for (const char* name : {"b.h5", "a.h5", "c.h5.partial", "notes.txt"}) std::ofstream(dir + "/" + name) << "x";
  fs::create_directories(dir + "/sub.h5");  // a directory is not a shard
  EXPECT_EQ(list_shards(dir), (std::vector<std::string>{dir + "/a.h5", dir + "/b.h5"}));
  EXPECT_EQ(list_shards(dir + "/b.h5"), (std::vector<std::string>{dir + "/b.h5"}));
  expect_error([&] { (void)list_shards(dir + "/missing"); }, {dir + "/missing", "does not exist"});
}

}  // namespace
}  // namespace itraj::io
