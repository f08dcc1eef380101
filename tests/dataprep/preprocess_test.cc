// preprocess end to end on the real WOMD fixture: windows, manifest, corrupt records, exit codes.
#include "interacttraj/dataprep/preprocess.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "interacttraj/core/error.h"
#include "interacttraj/io/shard.h"
#include "interacttraj/sources/womd_reader.h"
#include "test_util/nuplan_fixture.h"
#include "test_util/paths.h"
#include "test_util/tfrecord_writer.h"

namespace fs = std::filesystem;
using namespace itraj;

namespace {

constexpr const char* kFixture = "womd/motion_data_one_scenario.tfrecord";

nlohmann::json read_manifest(const std::string& dir) {
  std::ifstream f(fs::path(dir) / "manifest.json");
  return nlohmann::json::parse(f);
}

}  // namespace

TEST(Preprocess, FixtureGivesWindowsInTheEgoFrame) {
  ITRAJ_REQUIRE_FIXTURE(path, kFixture);
  const std::string out = test::make_temp_dir("pp-fixture");
  dataprep::PreprocessOptions o;
  o.source = "womd";
  o.inputs = {path};
  o.output_dir = out;
  o.window.stride_s = 1.0;  // 91 steps, windows of 50 every 10 steps: starts 0,10,20,30,40
  const auto r = dataprep::preprocess(o);
  EXPECT_EQ(r.records_read, 1);
  EXPECT_EQ(r.scenes_written, 5);
  EXPECT_TRUE(r.skipped.empty());

  const auto m = read_manifest(out);
  EXPECT_EQ(m["records_read"], 1);
  EXPECT_EQ(m["scenes_written"], 5);
  ASSERT_EQ(m["shards"].size(), 1u);
  EXPECT_TRUE(m["skipped"].empty());

  io::ShardReader reader((fs::path(out) / m["shards"][0]["path"].get<std::string>()).string());
  ASSERT_EQ(reader.num_scenes(), 5);
  // The source scenario, to see which of the window's limits binds.
  scene::Scene source;
  (void)sources::read_womd_file(path, [&](sources::WomdRecord& r) {
    if (r.ok()) source = *r.scene;
  });
  ASSERT_FALSE(source.agents.empty());
  for (int64_t i = 0; i < 5; ++i) {
    const scene::Scene w = reader.read(i);
    SCOPED_TRACE("window " + std::to_string(i));
    EXPECT_EQ(w.provenance.scenario_id, "637f20cafde22ff8");
    EXPECT_EQ(w.provenance.window_start, 10 * i);
    EXPECT_EQ(w.num_steps, 50);
    EXPECT_EQ(w.ego_index, 0);
    EXPECT_EQ(w.agents[0].states[0].x_m, 0.0);
    EXPECT_EQ(w.agents[0].states[0].y_m, 0.0);
    EXPECT_EQ(w.agents[0].states[0].heading_rad, 0.0);
    EXPECT_LE(w.num_vehicles(), 32);
    // Every kept agent is valid at step 0 and inside the 50 m box; vehicles nearest first.
    double last = -1;
    for (const auto& a : w.agents) {
      const auto& s = a.states[0];
      EXPECT_TRUE(s.valid);
      EXPECT_LE(std::fabs(s.x_m), 50.0 + 1e-9);
      EXPECT_LE(std::fabs(s.y_m), 50.0 + 1e-9);
      if (a.is_vehicle()) {
        const double d = std::hypot(s.x_m, s.y_m);
        EXPECT_GE(d, last);
        last = d;
      }
    }
    // Not every vehicle of the scenario valid at the window's first step is kept: the 32-vehicle
    // cap or the 50 m box binds. Count the source's vehicles valid there, and those inside the
    // box around the SDC (its frame at that step); the window keeps min(32, inside).
    const int t0 = 10 * static_cast<int>(i);
    const scene::AgentState& sdc = source.agents[static_cast<size_t>(source.ego_index)].states[static_cast<size_t>(t0)];
    int valid = 0, inside = 0;
    for (const auto& a : source.agents) {
      const auto& s = a.states[static_cast<size_t>(t0)];
      if (!a.is_vehicle() || !s.valid) continue;
      ++valid;
      const double dx = s.x_m - sdc.x_m, dy = s.y_m - sdc.y_m;
      const double c = std::cos(sdc.heading_rad), sn = std::sin(sdc.heading_rad);
      if (std::fabs(c * dx + sn * dy) <= 50.0 && std::fabs(-sn * dx + c * dy) <= 50.0) ++inside;
    }
    EXPECT_LT(w.num_vehicles(), valid) << "nothing was left out";
    EXPECT_EQ(w.num_vehicles(), std::min(32, inside)) << valid << " valid, " << inside << " inside the box";
    EXPECT_FALSE(w.map.lanes.empty());
  }
}

TEST(Preprocess, CorruptRecordIsListedAndTheRestConverts) {
  ITRAJ_REQUIRE_FIXTURE(path, kFixture);
  const std::string dir = test::make_temp_dir("pp-corrupt");
  const std::string payload = test::single_record_payload(test::read_file_bytes(path));
  std::string bad = test::tfrecord_frame(payload);
  bad[12 + payload.size() / 2] ^= 0x5a;  // a payload byte flipped: its stored CRC no longer matches
  const std::string input = dir + "/two.tfrecord";
  {
    std::ofstream f(input, std::ios::binary);
    f << bad << test::tfrecord_frame(payload);
  }
  dataprep::PreprocessOptions o;
  o.source = "womd";
  o.inputs = {input};
  o.output_dir = dir + "/out";
  const auto r = dataprep::preprocess(o);
  EXPECT_EQ(r.records_read, 2);
  EXPECT_EQ(r.scenes_written, 1);
  ASSERT_EQ(r.skipped.size(), 1u);
  EXPECT_EQ(r.skipped[0].offset, 0);
  const auto m = read_manifest(o.output_dir);
  ASSERT_EQ(m["skipped"].size(), 1u);
  EXPECT_EQ(m["skipped"][0]["file"], input);
  EXPECT_EQ(m["skipped"][0]["offset"], 0);
  EXPECT_NE(m["skipped"][0]["reason"].get<std::string>().find("CRC"), std::string::npos) << m["skipped"][0]["reason"];
}

TEST(Preprocess, TruncatedFileKeepsTheGoodRecords) {
  ITRAJ_REQUIRE_FIXTURE(path, kFixture);
  const std::string dir = test::make_temp_dir("pp-trunc");
  const std::string good = test::tfrecord_frame(test::single_record_payload(test::read_file_bytes(path)));
  const std::string input = dir + "/trunc.tfrecord";
  {
    std::ofstream f(input, std::ios::binary);
    f << good << good.substr(0, 1000);  // second record cut mid-payload
  }
  dataprep::PreprocessOptions o;
  o.source = "womd";
  o.inputs = {input};
  o.output_dir = dir + "/out";
  const auto r = dataprep::preprocess(o);
  EXPECT_EQ(r.scenes_written, 1);
  ASSERT_EQ(r.skipped.size(), 1u);
  EXPECT_EQ(r.skipped[0].offset, static_cast<int64_t>(good.size()));
}

TEST(Preprocess, ExistingManifestIsNotOverwrittenWithoutTheFlag) {
  ITRAJ_REQUIRE_FIXTURE(path, kFixture);
  const std::string out = test::make_temp_dir("pp-exists");
  {
    std::ofstream f(out + "/manifest.json");
    f << "{\"mine\": true}\n";
  }
  dataprep::PreprocessOptions o;
  o.source = "womd";
  o.inputs = {path};
  o.output_dir = out;
  EXPECT_THROW(dataprep::preprocess(o), Error);
  EXPECT_EQ(test::read_file_bytes(out + "/manifest.json"), "{\"mine\": true}\n");  // untouched
  o.overwrite = true;
  EXPECT_EQ(dataprep::preprocess(o).scenes_written, 1);
}

TEST(Preprocess, BadOptionsAreNamed) {
  dataprep::PreprocessOptions o;
  o.source = "kitti";
  o.output_dir = "x";
  try {
    o.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("kitti"), std::string::npos);
  }
  o.source = "womd";
  o.inputs = {"/nonexistent/*.tfrecord"};
  EXPECT_THROW(dataprep::expand_inputs(o.inputs), Error);
}

TEST(PreprocessApp, ExitStatusIsThreeWhenSomethingWasSkipped) {
  ITRAJ_REQUIRE_FIXTURE(path, kFixture);
  const std::string bin = test::binary_dir() + "/bin/preprocess";
  if (!fs::exists(bin)) GTEST_SKIP() << bin << " not built";
  const std::string dir = test::make_temp_dir("pp-app");
  const std::string good = test::tfrecord_frame(test::single_record_payload(test::read_file_bytes(path)));
  {
    std::ofstream f(dir + "/t.tfrecord", std::ios::binary);
    f << good << good.substr(0, 5);  // truncated mid-header
  }
  const std::string base = bin + " --source womd --output " + dir + "/o --input ";
  int rc = std::system((base + path + " > /dev/null 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 0);
  rc = std::system((base + dir + "/t.tfrecord --overwrite > /dev/null 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 3);
  rc = std::system(
      (bin + " --source womd --output " + dir + "/p --input " + dir + "/missing.tfrecord > /dev/null 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  rc = std::system((bin + " --help > /dev/null 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 0);
}

// nuPlan through preprocess, on the synthetic log of tests/test_util/nuplan_fixture.h: scene A
// is 2 s (20 steps at 10 Hz), scene B 1 s. Windows of 1.5 s (15 steps) with the default 5 s
// stride fit once into scene A (start 0) and never into scene B.
TEST(Preprocess, NuplanLogBecomesWindowsAroundTheEgo) {
  const std::string dir = test::make_temp_dir("pp-nuplan");
  test::nuplan::write_log_db(dir + "/log.db");
  test::nuplan::write_map_gpkg(dir + "/map.gpkg");
  dataprep::PreprocessOptions o;
  o.source = "nuplan";
  o.nuplan_db = dir + "/log.db";
  o.nuplan_map = dir + "/map.gpkg";
  o.output_dir = dir + "/out";
  o.window.window_s = 1.5;
  const auto r = dataprep::preprocess(o);
  EXPECT_TRUE(r.skipped.empty()) << r.skipped[0].reason;
  ASSERT_EQ(r.scenes_written, 1);
  io::ShardReader reader(dir + "/out/" + r.shards.at(0).path);
  const scene::Scene w = reader.read(0);
  EXPECT_EQ(w.provenance.source, "nuplan");
  EXPECT_EQ(w.num_steps, 15);
  EXPECT_EQ(w.agents[0].states[0].x_m, 0.0);
  // The ego's box centre is 1.461 m ahead of its rear axle (at kE0); the vehicle track is at
  // (kE0 + 20 + 10 t, kN0 + 3.5) and the ego's rear axle at (kE0 + 5 t, kN0), both heading east.
  // Step 0 is lidar frame 0, stamped t = -0.002 s (the fixture's jitter), so the gap is
  // 20 + 5 * (-0.002) = 19.99 m between rear axle and vehicle: (19.99 - 1.461, 3.5).
  bool found = false;
  for (const auto& a : w.agents) {
    if (a.name != test::nuplan::kTrackVehicle) continue;
    found = true;
    EXPECT_NEAR(a.states[0].x_m, 19.99 - 1.461, 1e-6);
    EXPECT_NEAR(a.states[0].y_m, 3.5, 1e-6);
  }
  EXPECT_TRUE(found);
}

// SUMO through preprocess, on the hand-made 0.6 s run of tests/data/sumo (6 steps at 0.1 s):
// windows of 0.5 s (5 steps), ego chosen by dataprep/ego_selection.h, one 120 s segment.
TEST(Preprocess, SumoRunBecomesWindowsWithLabels) {
  const std::string src = test::source_dir() + "/tests/data/sumo/";
  const std::string dir = test::make_temp_dir("pp-sumo");
  dataprep::PreprocessOptions o;
  o.source = "sumo";
  o.sumo_net = src + "tiny.net.xml";
  o.sumo_fcd = src + "tiny.fcd.xml";
  o.sumo_lanechanges = src + "tiny.lc.xml";
  o.sumo_ssm = src + "tiny.ssm.xml";
  o.sumo_routes = src + "tiny.rou.xml";
  o.output_dir = dir + "/out";
  o.window.window_s = 0.5;
  o.window.stride_s = 0.1;
  const auto r = dataprep::preprocess(o);
  EXPECT_TRUE(r.skipped.empty()) << r.skipped[0].reason;
  EXPECT_EQ(r.records_read, 1);  // one segment
  ASSERT_GT(r.scenes_written, 0);
  io::ShardReader reader(dir + "/out/" + r.shards.at(0).path);
  ASSERT_EQ(reader.num_scenes(), r.scenes_written);
  for (int64_t i = 0; i < reader.num_scenes(); ++i) {
    const scene::Scene w = reader.read(i);
    EXPECT_EQ(w.provenance.source, "sumo");
    EXPECT_EQ(w.num_steps, 5);
    EXPECT_EQ(w.agents[0].states[0].x_m, 0.0);
    EXPECT_EQ(w.agents[0].states[0].heading_rad, 0.0);
    EXPECT_FALSE(w.map.lanes.empty());
  }
  // A missing net is named, and nothing already written is touched.
  o.sumo_net = src + "absent.net.xml";
  o.overwrite = true;
  try {
    (void)dataprep::preprocess(o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--net file '" + src + "absent.net.xml' does not exist"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(io::ShardReader(dir + "/out/" + r.shards.at(0).path).num_scenes(), r.scenes_written);
}
