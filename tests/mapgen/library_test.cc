// The map library: built from a shard of procedurally built windows with known codes, exact and
// weighted nearest retrieval, the ego-lane move, and errors that name the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/core/error.h"
#include "interacttraj/io/shard.h"
#include "interacttraj/mapgen/builder.h"
#include "interacttraj/mapgen/library.h"
#include "interacttraj/scene/window.h"
#include "test_util/paths.h"
#include "test_util/shard_damage.h"

namespace itraj::mapgen {
namespace {

namespace fs = std::filesystem;
using codes::CodeOptions;
using codes::MapCode;

MapCode code(int same, int opp, int up, int down, int dist, int ego) {
  return MapCode::from_array({same, opp, up, down, dist, ego});
}

MapCode psi(const scene::Map& m) { return codes::extract_map_code(map_scene(m), CodeOptions{}); }

void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// The windows of the test shard, in order (index = library entry, except the skipped scene 7).
const std::vector<MapCode>& shard_codes() {
  static const std::vector<MapCode> c = {
      code(2, 1, 0, 0, -1, 1),  // 0
      code(3, 2, 0, 0, -1, 1),  // 1
      code(2, 2, 2, 1, 1, 1),   // 2: "A" below
      code(1, 1, 1, 1, 3, 1),   // 3
      code(4, 0, 0, 0, -1, 2),  // 4
      code(2, 1, 0, 0, -1, 1),  // 5: the same code as 0 (ties go to 0)
      code(2, 1, 1, 0, 2, 2),   // 6: written in a source frame (moved and rotated)
      code(2, 2, 3, 1, 2, 1),   // 7 -> entry 7 (scene 8 of the shard; scene 7 is skipped)
  };
  return c;
}

class MapLibraryTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(test::make_temp_dir("mapgen_library"));
    shard_ = new std::string(*dir_ + "/windows.h5");
    io::ShardInfo info;
    info.source = "generated";
    io::ShardWriter w(*shard_, info);
    int k = 0;
    for (const MapCode& c : shard_codes()) {
      scene::Scene s = map_scene(build_map(c, CodeOptions{}));
      s.provenance.scenario_id = "scenario-" + std::to_string(k);
      s.provenance.window_start = 10 * k;
      if (k == 6) {
        // Ego at (100, -50) heading 30 degrees: Psi is frame-free, the library moves it back.
        const auto tf = geometry::Transform2d::into_frame({100, -50}, geometry::kPi / 6).inverse();
        s = scene::transform_scene(s, tf);
        s.frame = scene::FrameKind::kSource;
      }
      if (k == 7) {  // a window whose ego is not valid at step 0: skipped
        scene::Scene bad = s;
        bad.agents[0].states[0] = scene::AgentState{};
        bad.provenance.scenario_id = "no-ego";
        w.write(bad);
      }
      w.write(s);
      ++k;
    }
    w.close();
    lib_ = new std::string(*dir_ + "/lib");
    LibraryBuildOptions o;
    o.progress = false;
    o.created_by = "library_test";
    report_ = new LibraryBuildReport(build_map_library({*shard_}, *lib_, o));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete shard_;
    delete lib_;
    delete report_;
  }
  static std::string* dir_;
  static std::string* shard_;
  static std::string* lib_;
  static LibraryBuildReport* report_;
};
std::string* MapLibraryTest::dir_ = nullptr;
std::string* MapLibraryTest::shard_ = nullptr;
std::string* MapLibraryTest::lib_ = nullptr;
LibraryBuildReport* MapLibraryTest::report_ = nullptr;

TEST_F(MapLibraryTest, BuildStoresEveryWindowWithItsCode) {
  EXPECT_EQ(report_->shards, 1);
  EXPECT_EQ(report_->scenes_seen, 9);
  EXPECT_EQ(report_->maps, 8);
  EXPECT_EQ(report_->skipped, 1);
  ASSERT_EQ(report_->skip_reasons.size(), 1u);
  EXPECT_NE(report_->skip_reasons[0].find("scene 7"), std::string::npos) << report_->skip_reasons[0];
  EXPECT_EQ(report_->histogram.at(code(2, 1, 0, 0, -1, 1).to_array()), 2);  // entries 0 and 5
  EXPECT_EQ(report_->histogram.size(), 7u);

  const MapLibrary lib(*lib_);
  ASSERT_EQ(lib.size(), 8);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(lib.entries()[static_cast<size_t>(i)].code, shard_codes()[static_cast<size_t>(i)]) << "entry " << i;
  }
  // Provenance: entry 7 is scene 8 of the shard, window_start from the scene.
  EXPECT_EQ(lib.entries()[7].scene, 8);
  EXPECT_EQ(lib.entries()[7].scenario_id, "scenario-7");
  EXPECT_EQ(lib.entries()[3].window_start, 30);
  EXPECT_EQ(lib.entries()[0].file, *shard_);
  EXPECT_EQ(lib.entries()[0].ego_lane_id, 101);
  // The stored map is the window's map unchanged (entry 0 was built in the ego frame).
  EXPECT_TRUE(lib.map(0) == build_map(shard_codes()[0], CodeOptions{}));
  // maps.h5 is a shard of one-step, one-agent scenes.
  const io::ShardReader r(*lib_ + "/maps.h5");
  EXPECT_EQ(r.num_scenes(), 8);
  const scene::Scene s = r.read(2);
  EXPECT_EQ(s.num_steps, 1);
  EXPECT_EQ(s.agents.size(), 1u);
  EXPECT_EQ(s.frame, scene::FrameKind::kEgoAtWindowStart);
  EXPECT_EQ(lib.options().intersection_distance_gap_m, 15.0);
}

TEST_F(MapLibraryTest, ExactRetrieval) {
  const MapLibrary lib(*lib_);
  for (int i : {1, 2, 3, 4, 7}) {
    const MapCode want = shard_codes()[static_cast<size_t>(i)];
    const RetrievedMap r = lib.nearest(want);
    EXPECT_EQ(r.index, i);
    EXPECT_EQ(r.distance, 0.0);
    EXPECT_EQ(r.code, want);
    EXPECT_FALSE(r.shifted);
    EXPECT_EQ(psi(r.map), want);
  }
  // Entries 0 and 5 share a code: the lower index wins.
  EXPECT_EQ(lib.nearest(shard_codes()[0]).index, 0);
  // Entry 6 was stored in its window frame: returned with the ego at the origin heading +x.
  const RetrievedMap r6 = lib.nearest(shard_codes()[6]);
  EXPECT_EQ(r6.index, 6);
  EXPECT_EQ(psi(r6.map), shard_codes()[6]);
}

TEST_F(MapLibraryTest, NearestByTheWeightedDistance) {
  const MapLibrary lib(*lib_);
  // want [2, 2, 2, 1, 2, 1]. Entry 2 = [2, 2, 2, 1, 1, 1] differs only in the intersection bin
  // (1 bin x weight 2 = 2); entry 7 = [2, 2, 3, 1, 2, 1] only in the up lanes (1 x 1 = 1).
  const MapCode want = code(2, 2, 2, 1, 2, 1);
  const RetrievedMap r = lib.nearest(want);
  EXPECT_EQ(r.index, 7);
  EXPECT_DOUBLE_EQ(r.ranking_distance, 1.0);
  EXPECT_DOUBLE_EQ(r.distance, 1.0);
  EXPECT_EQ(r.library_code, code(2, 2, 3, 1, 2, 1));
  // With the intersection dim weighted 0.5 instead, entry 2 is nearer (0.5 < 1).
  const RetrievedMap r2 = lib.nearest(want, {1, 1, 1, 1, 0.5, 1});
  EXPECT_EQ(r2.index, 2);
  EXPECT_DOUBLE_EQ(r2.distance, 0.5);
  // With uniform weights both are at 1: the tie goes to the lower index, 2.
  EXPECT_EQ(lib.nearest(want, {1, 1, 1, 1, 1, 1}).index, 2);
  // The ranking is nearest first, ties by index.
  const auto top = lib.ranked(want, 3, {1, 1, 1, 1, 1, 1});
  ASSERT_EQ(top.size(), 3u);
  EXPECT_EQ(top[0].first, 2);
  EXPECT_EQ(top[1].first, 7);
  // "No intersection" is far from every bin: want [1, 1, 1, 1, 0, 1]: entry 3 [1, 1, 1, 1, 3, 1]
  // costs 3 bins x 2 = 6; entry 0 [2, 1, 0, 0, -1, 1] costs 1 + 1 + 1 + 2 x (max bin 3 + 1) = 11;
  // entry 2 [2, 2, 2, 1, 1, 1] costs 1 + 1 + 1 + 0 + 2 = 5 and is the nearest.
  const auto all = lib.ranked(code(1, 1, 1, 1, 0, 1), -1);
  ASSERT_EQ(all.size(), 8u);
  EXPECT_EQ(all[0], (std::pair<int64_t, double>{2, 5.0}));
  for (const auto& [i, d] : all) {
    if (i == 3) EXPECT_DOUBLE_EQ(d, 6.0);
    if (i == 0) EXPECT_DOUBLE_EQ(d, 11.0);
  }
}

TEST_F(MapLibraryTest, EgoLaneMove) {
  const MapLibrary lib(*lib_);
  // want [3, 2, 0, 0, -1, 3]: entry 1 = [3, 2, 0, 0, -1, 1] is at distance 0 once the ego moves
  // to lane 3, whose centreline is 7 m to the left in the stored frame.
  const RetrievedMap r = lib.nearest(code(3, 2, 0, 0, -1, 3));
  EXPECT_EQ(r.index, 1);
  EXPECT_TRUE(r.shifted);
  EXPECT_EQ(r.code, code(3, 2, 0, 0, -1, 3));
  EXPECT_EQ(psi(r.map), code(3, 2, 0, 0, -1, 3));  // Psi of what is returned, recomputed here
  EXPECT_DOUBLE_EQ(r.distance, 0.0);
  const geometry::Vec2 o = r.transform.apply_point({0.0, 7.0});
  EXPECT_NEAR(o.x, 0.0, 1e-9);
  EXPECT_NEAR(o.y, 0.0, 1e-9);
  // More lanes requested than the road has: the leftmost (3 of 3); the ego-lane term remains.
  const RetrievedMap r5 = lib.nearest(code(3, 2, 0, 0, -1, 5));
  EXPECT_EQ(r5.index, 1);
  EXPECT_EQ(r5.code, code(3, 2, 0, 0, -1, 3));
  EXPECT_DOUBLE_EQ(r5.distance, 2.0);
  // At an intersection: entry 2 with the ego in lane 2; the junction centre stays in bin 1.
  const RetrievedMap ri = lib.nearest(code(2, 2, 2, 1, 1, 2));
  EXPECT_EQ(ri.index, 2);
  EXPECT_TRUE(ri.shifted);
  EXPECT_EQ(psi(ri.map), code(2, 2, 2, 1, 1, 2));
  // The entry stored from a rotated source frame, moved from lane 2 to lane 1.
  const RetrievedMap rr = lib.retrieve(6, code(2, 1, 1, 0, 2, 1));
  EXPECT_TRUE(rr.shifted);
  EXPECT_EQ(psi(rr.map), code(2, 1, 1, 0, 2, 1));
  // A request the stored lane already satisfies is not moved.
  EXPECT_FALSE(lib.retrieve(6, code(2, 1, 1, 0, 2, 2)).shifted);
}

TEST_F(MapLibraryTest, MaxMaps) {
  LibraryBuildOptions o;
  o.progress = false;
  o.max_maps = 3;
  const std::string out = *dir_ + "/lib3";
  EXPECT_EQ(build_map_library({*shard_}, out, o).maps, 3);
  EXPECT_EQ(MapLibrary(out).size(), 3);
}

TEST_F(MapLibraryTest, ABadShardStopsTheBuildOrIsSkippedAndListed) {
  // A second input: the first 200 bytes of the good shard, not a readable HDF5 file.
  const std::string bad = *dir_ + "/cut.h5";
  {
    std::ifstream in(*shard_, std::ios::binary);
    std::string head(200, '\0');
    in.read(head.data(), 200);
    std::ofstream(bad, std::ios::binary) << head;
  }
  LibraryBuildOptions o;
  o.progress = false;
  try {
    (void)build_map_library({*shard_, bad}, *dir_ + "/lib-bad", o);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cut.h5"), std::string::npos) << e.what();
  }
  o.on_bad_shard = "skip";
  const LibraryBuildReport r = build_map_library({*shard_, bad}, *dir_ + "/lib-skip", o);
  EXPECT_EQ(r.shards, 1);
  EXPECT_EQ(r.maps, 8);  // everything of the good shard
  ASSERT_EQ(r.skipped_shards.size(), 1u);
  EXPECT_EQ(r.skipped_shards[0].first, bad);
  EXPECT_FALSE(r.skipped_shards[0].second.empty());
  // Only bad shards: an error, whatever the mode.
  EXPECT_THROW((void)build_map_library({bad}, *dir_ + "/lib-none", o), Error);
}

TEST_F(MapLibraryTest, AChecksumMismatchStopsTheBuildOrLeavesTheShardsScenesOut) {
  // A copy of the good shard with one bit of its scenes table flipped on disk: it opens, but
  // none of its scenes can be read.
  const std::string damaged = *dir_ + "/damaged.h5";
  std::filesystem::copy_file(*shard_, damaged, std::filesystem::copy_options::overwrite_existing);
  test::damage_first_chunk(damaged, "scenes/dt_s", 2);
  LibraryBuildOptions o;
  o.progress = false;
  try {
    (void)build_map_library({*shard_, damaged}, *dir_ + "/lib-damaged", o);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("damaged.h5 scene 0"), std::string::npos) << m;
    EXPECT_NE(m.find("checksum mismatch"), std::string::npos) << m;
    EXPECT_NE(m.find("--on-bad-shard skip"), std::string::npos) << m;
  }
  o.on_bad_shard = "skip";
  const LibraryBuildReport r = build_map_library({*shard_, damaged}, *dir_ + "/lib-damaged-skip", o);
  EXPECT_EQ(r.maps, 8);  // everything of the intact shard
  ASSERT_EQ(r.skipped_shards.size(), 1u);
  EXPECT_EQ(r.skipped_shards[0].first, damaged);
  EXPECT_NE(r.skipped_shards[0].second.find("9 scene(s)"), std::string::npos) << r.skipped_shards[0].second;
  EXPECT_NE(r.skipped_shards[0].second.find("checksum mismatch"), std::string::npos) << r.skipped_shards[0].second;
  EXPECT_EQ(MapLibrary(*dir_ + "/lib-damaged-skip").size(), 8);
}

TEST(MapCodeDistance, Definition) {
  const CodeOptions o;
  // Lanes: |2-3| + |1-1| + |0-2| + |0-0| = 3; bins 1 vs 3: 2 x 2 = 4; ego 1 vs 2: 1.
  EXPECT_DOUBLE_EQ(map_code_distance(code(2, 1, 0, 0, 1, 1), code(3, 1, 2, 0, 3, 2), kReferenceWeights, o), 8.0);
  // None vs bin 0: 2 x (3 + 1) = 8 (the reference would give 2 x |-1 - 0| = 2).
  EXPECT_DOUBLE_EQ(map_code_distance(code(2, 1, 0, 0, -1, 1), code(2, 1, 0, 0, 0, 1), kReferenceWeights, o), 8.0);
  EXPECT_DOUBLE_EQ(map_code_distance(code(2, 1, 0, 0, -1, 1), code(2, 1, 0, 0, -1, 1), kReferenceWeights, o), 0.0);
  // The ranking distance counts the ego lane the move will reach: want lane 3 of a 4-lane road
  // vs a stored lane 1 of 4: 0; vs a 2-lane road: lane 2 -> 1 (and 2 lanes short -> 2).
  EXPECT_DOUBLE_EQ(retrieval_distance(code(4, 0, 0, 0, -1, 3), code(4, 0, 0, 0, -1, 1), kReferenceWeights, o), 0.0);
  EXPECT_DOUBLE_EQ(retrieval_distance(code(4, 0, 0, 0, -1, 3), code(2, 0, 0, 0, -1, 1), kReferenceWeights, o), 3.0);
  EXPECT_THROW((void)map_code_distance(code(1, 0, 0, 0, -1, 1), code(1, 0, 0, 0, -1, 1), {1, 1, 1, 1, -2, 1}, o),
               Error);
}

// ---- Errors name the file -----------------------------------------------------------------------

std::string error_of(const std::string& dir) {
  try {
    const MapLibrary lib(dir);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST_F(MapLibraryTest, MissingLibrary) {
  const std::string missing = *dir_ + "/no-such-library";
  const std::string e = error_of(missing);
  EXPECT_NE(e.find(missing), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
  // A directory without an index.
  const std::string empty_dir = test::make_temp_dir("mapgen_noindex");
  const std::string e2 = error_of(empty_dir);
  EXPECT_NE(e2.find(empty_dir + "/index.json"), std::string::npos) << e2;
  // A file instead of a directory.
  const std::string e3 = error_of(*shard_);
  EXPECT_NE(e3.find("not a directory"), std::string::npos) << e3;
}

// A copy of the test library whose index is replaced by `text`.
std::string library_with_index(const std::string& lib, const std::string& tag, const std::string& text) {
  const std::string d = test::make_temp_dir(tag);
  fs::copy_file(lib + "/maps.h5", d + "/maps.h5");
  write_file(d + "/index.json", text);
  return d;
}

TEST_F(MapLibraryTest, CorruptIndex) {
  const std::string d = library_with_index(*lib_, "mapgen_corrupt", "{\"format\": \"interacttraj-map-lib");
  const std::string e = error_of(d);
  EXPECT_NE(e.find(d + "/index.json"), std::string::npos) << e;
  EXPECT_NE(e.find("not valid JSON"), std::string::npos) << e;

  const std::string wrong =
      library_with_index(*lib_, "mapgen_wrongfmt", R"({"format": "something-else", "version": 1})");
  EXPECT_NE(error_of(wrong).find("expected \"interacttraj-map-library\""), std::string::npos) << error_of(wrong);

  // A malformed entry is named.
  std::ifstream in(*lib_ + "/index.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t p = text.find("\"code\"");
  ASSERT_NE(p, std::string::npos);
  const size_t open = text.find('[', p);
  text.replace(open, 1, "[7, ");  // the first code now has 7 numbers
  const std::string bad = library_with_index(*lib_, "mapgen_badentry", text);
  const std::string e4 = error_of(bad);
  EXPECT_NE(e4.find("maps[0]"), std::string::npos) << e4;
  EXPECT_NE(e4.find(bad + "/index.json"), std::string::npos) << e4;
}

TEST_F(MapLibraryTest, EmptyLibraryAndCountMismatch) {
  const char* opts = R"("code_options": {"lane_width_m": 3.5, "intersection_distance_gap_m": 15, "distance_range_m": 60,
      "lane_match_max_distance_m": 3, "lane_match_max_heading_rad": 0.785, "section_half_width_m": 40,
      "lane_dedupe_m": 1, "max_lane_gap_m": 6, "max_median_width_m": 25, "junction_link_m": 3, "arm_touch_m": 5,
      "corridor_half_width_m": 10, "max_lane_count": 10})";
  const std::string empty = library_with_index(
      *lib_, "mapgen_empty",
      std::string(R"({"format": "interacttraj-map-library", "version": 1, "maps_file": "maps.h5", "num_maps": 0, )") +
          opts + R"(, "maps": []})");
  const std::string e = error_of(empty);
  EXPECT_NE(e.find("holds no maps"), std::string::npos) << e;
  EXPECT_NE(e.find(empty + "/index.json"), std::string::npos) << e;

  const std::string one = library_with_index(
      *lib_, "mapgen_mismatch",
      std::string(R"({"format": "interacttraj-map-library", "version": 1, "maps_file": "maps.h5", "num_maps": 1, )") +
          opts +
          R"(, "maps": [{"code": [1, 0, 0, 0, -1, 1], "source": "x", "scenario_id": "y", "file": "z", "scene": 0,
             "window_start": 0, "ego_lane_id": 1}]})");
  const std::string e2 = error_of(one);
  EXPECT_NE(e2.find("lists 1 maps"), std::string::npos) << e2;
  EXPECT_NE(e2.find(one + "/maps.h5"), std::string::npos) << e2;

  // Nothing storable: building fails and names the input.
  const std::string d = test::make_temp_dir("mapgen_nothing");
  {
    io::ShardWriter w(d + "/bad.h5", io::ShardInfo{});
    scene::Scene s = map_scene(build_map(code(1, 0, 0, 0, -1, 1), CodeOptions{}));
    s.agents[0].states[0] = scene::AgentState{};
    w.write(s);
  }
  LibraryBuildOptions o;
  o.progress = false;
  try {
    (void)build_map_library({d + "/bad.h5"}, d + "/lib", o);
    FAIL() << "expected an error";
  } catch (const Error& ex) {
    EXPECT_NE(std::string(ex.what()).find(d + "/bad.h5"), std::string::npos) << ex.what();
  }
  EXPECT_FALSE(fs::exists(d + "/lib/index.json"));
}

}  // namespace
}  // namespace itraj::mapgen
