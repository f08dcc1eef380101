// The WOMD reader on the real one-scenario fixture (facts from ../shared/fixtures/README.md and,
// for individual values, from `protoc --decode` of the same record with our .proto: an
// independent parser), on corrupted copies of it, and on small hand-encoded Scenario protobufs
// (a 199-step training_20s-shaped scenario and every inconsistency the reader must reject).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "interacttraj/core/error.h"
#include "interacttraj/sources/womd_reader.h"
#include "test_util/paths.h"
#include "test_util/tfrecord_writer.h"

namespace itraj::sources {
namespace {

constexpr const char* kFixture = "womd/motion_data_one_scenario.tfrecord";
constexpr int64_t kFixtureBytes = 952963;  // one record: 12 + 952947 + 4

std::vector<WomdRecord> read_all(const std::string& path, WomdFileSummary* summary = nullptr) {
  std::vector<WomdRecord> out;
  const WomdFileSummary s = read_womd_file(path, [&](WomdRecord& r) { out.push_back(std::move(r)); });
  if (summary != nullptr) *summary = s;
  return out;
}

bool contains(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

// ---- the real fixture ---------------------------------------------------------------------------

class WomdFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto p = test::fixture(kFixture);
    if (!p) return;
    path_ = new std::string(*p);
    WomdFileSummary s;
    auto recs = read_all(*p, &s);
    if (recs.size() == 1 && recs[0].ok()) scene_ = new scene::Scene(std::move(*recs[0].scene));
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete path_;
    scene_ = nullptr;
    path_ = nullptr;
  }
  void SetUp() override {
    if (path_ == nullptr) GTEST_SKIP() << "fixture ../shared/fixtures/" << kFixture << " is absent: skipped";
    ASSERT_NE(scene_, nullptr) << "the fixture did not convert";
  }
  static const scene::Scene& s() { return *scene_; }
  static std::string* path_;
  static scene::Scene* scene_;
};
std::string* WomdFixture::path_ = nullptr;
scene::Scene* WomdFixture::scene_ = nullptr;

TEST(WomdFile, FixtureIsOneRecordThatConverts) {
  ITRAJ_REQUIRE_FIXTURE(path, kFixture);
  WomdFileSummary summary;
  const auto recs = read_all(path, &summary);
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_TRUE(recs[0].ok()) << recs[0].skip_reason;
  EXPECT_EQ(recs[0].offset, 0);
  EXPECT_EQ(summary.records, 1);
  EXPECT_EQ(summary.scenes, 1);
  EXPECT_EQ(summary.skipped, 0);
}

TEST_F(WomdFixture, HeaderFactsMatchTheReadme) {
  EXPECT_EQ(s().provenance.scenario_id, "637f20cafde22ff8");
  EXPECT_EQ(s().provenance.source, "womd");
  EXPECT_EQ(s().provenance.file, *path_);
  EXPECT_EQ(s().provenance.record_offset, 0);
  EXPECT_EQ(s().frame, scene::FrameKind::kSource);
  EXPECT_EQ(s().num_steps, 91);
  EXPECT_EQ(s().timestamps_s.size(), 91u);
  EXPECT_EQ(s().current_time_index, 10);
  EXPECT_EQ(s().ego_index, 82);
  EXPECT_EQ(s().tracks_to_predict, (std::vector<int32_t>{72, 43, 42}));  // decode order
  EXPECT_TRUE(s().objects_of_interest.empty());  // this record has none (decode shows no field 4)
}

TEST_F(WomdFixture, KeepsEveryTrackWithItsType) {
  ASSERT_EQ(s().agents.size(), 83u);
  int veh = 0, ped = 0, cyc = 0;
  for (const auto& a : s().agents) {
    veh += a.type == scene::AgentType::kVehicle;
    ped += a.type == scene::AgentType::kPedestrian;
    cyc += a.type == scene::AgentType::kCyclist;
    ASSERT_EQ(a.states.size(), 91u);
  }
  EXPECT_EQ(veh, 70);
  EXPECT_EQ(ped, 10);
  EXPECT_EQ(cyc, 3);
  EXPECT_EQ(s().num_vehicles(), 70);
  // Decode: tracks 69..78 are the pedestrians, 79..81 the cyclists.
  EXPECT_EQ(s().agents[69].type, scene::AgentType::kPedestrian);
  EXPECT_EQ(s().agents[81].type, scene::AgentType::kCyclist);
}

TEST_F(WomdFixture, TimeGridIsTenHertz) {
  // Decode: t[0] = 0, t[90] = 9.00004; the mean step 0.1000004 s rounds to 0.1 s.
  EXPECT_EQ(s().dt_s, 0.1);
  EXPECT_EQ(s().timestamps_s.front(), 0.0);
  EXPECT_DOUBLE_EQ(s().timestamps_s.back(), 9.00004);
}

TEST_F(WomdFixture, EgoStateAtNowIsTheDecodedOne) {
  const scene::Agent& ego = s().ego();
  EXPECT_EQ(ego.id, 2406);
  EXPECT_EQ(ego.type, scene::AgentType::kVehicle);
  const scene::AgentState& st = ego.states[10];
  ASSERT_TRUE(st.valid);
  EXPECT_DOUBLE_EQ(st.x_m, -7785.9164875775678);  // doubles in the proto
  EXPECT_DOUBLE_EQ(st.y_m, -6683.40586769982);
  EXPECT_FLOAT_EQ(static_cast<float>(st.heading_rad), -1.54576147f);  // floats in the proto
  EXPECT_FLOAT_EQ(static_cast<float>(st.vx_mps), 0.000532306032f);
  EXPECT_FLOAT_EQ(static_cast<float>(st.vy_mps), -7.67421152e-05f);
  EXPECT_FLOAT_EQ(static_cast<float>(ego.length_m), 5.286f);
  EXPECT_FLOAT_EQ(static_cast<float>(ego.width_m), 2.332f);
  EXPECT_FLOAT_EQ(static_cast<float>(ego.height_m), 2.33f);
}

TEST_F(WomdFixture, InvalidStatesAreZeroAndSizesComeFromAValidState) {
  // Track 47 (id 1682) is valid only at steps 5..9: invalid at now (10), so its box comes from
  // the first valid state, step 5 (decode: 4.65650558 x 2.09316325 x 1.65206528).
  const scene::Agent& a = s().agents[47];
  EXPECT_EQ(a.id, 1682);
  EXPECT_FALSE(a.states[4].valid);
  EXPECT_EQ(a.states[4], scene::AgentState{});
  EXPECT_FALSE(a.states[10].valid);
  ASSERT_TRUE(a.states[5].valid);
  EXPECT_DOUBLE_EQ(a.states[5].x_m, -7839.08154296875);
  EXPECT_FLOAT_EQ(static_cast<float>(a.length_m), 4.65650558f);
  EXPECT_FLOAT_EQ(static_cast<float>(a.width_m), 2.09316325f);
  EXPECT_FLOAT_EQ(static_cast<float>(a.height_m), 1.65206528f);
}

TEST_F(WomdFixture, HeadingsOutsideMinusPiPiAreWrapped) {
  // Decode: track 5 step 0 heading -3.14696264 (just below -pi); wrapped: +2 pi = 3.1362227.
  const double h = s().agents[5].states[0].heading_rad;
  EXPECT_NEAR(h, static_cast<double>(-3.14696264f) + 2 * M_PI, 1e-9);
  for (const auto& a : s().agents) {
    for (const auto& st : a.states) {
      if (!st.valid) continue;
      ASSERT_GE(st.heading_rad, -M_PI);
      ASSERT_LT(st.heading_rad, M_PI);
    }
  }
}

TEST_F(WomdFixture, KeepsAll301MapFeatures) {
  // Decode: 199 lanes, 59 road lines, 28 road edges, 8 stop signs, 4 crosswalks, 3 speed bumps,
  // 0 driveways: 301 in all.
  const scene::Map& m = s().map;
  EXPECT_EQ(m.lanes.size(), 199u);
  EXPECT_EQ(m.road_lines.size(), 59u);
  EXPECT_EQ(m.road_edges.size(), 28u);
  EXPECT_EQ(m.stop_signs.size(), 8u);
  int crosswalks = 0, bumps = 0, driveways = 0;
  for (const auto& a : m.areas) {
    crosswalks += a.type == scene::AreaType::kCrosswalk;
    bumps += a.type == scene::AreaType::kSpeedBump;
    driveways += a.type == scene::AreaType::kDriveway;
  }
  EXPECT_EQ(crosswalks, 4);
  EXPECT_EQ(bumps, 3);
  EXPECT_EQ(driveways, 0);
  EXPECT_EQ(m.num_features(), 301u);
}

const scene::Lane* find_lane(const scene::Map& m, int64_t id) {
  for (const auto& l : m.lanes) {
    if (l.id == id) return &l;
  }
  return nullptr;
}

TEST_F(WomdFixture, LanesCarryTheirGraphAndSpeedLimit) {
  const scene::Lane* l154 = find_lane(s().map, 154);
  ASSERT_NE(l154, nullptr);
  // 15 mph * 0.44704 (m/s per mph) = 6.7056 m/s.
  EXPECT_DOUBLE_EQ(l154->speed_limit_mps, 15 * 0.44704);
  EXPECT_EQ(l154->type, scene::LaneType::kSurfaceStreet);
  EXPECT_FALSE(l154->interpolating);
  ASSERT_EQ(l154->centerline.size(), 6u);
  EXPECT_DOUBLE_EQ(l154->centerline.front().x, -7885.9288721580879);
  EXPECT_DOUBLE_EQ(l154->centerline.back().y, -6620.155979732478);
  EXPECT_TRUE(l154->entry_lanes.empty());
  EXPECT_EQ(l154->exit_lanes, (std::vector<int64_t>{158}));
  EXPECT_TRUE(l154->left_neighbors.empty());
  EXPECT_EQ(l154->right_neighbors, (std::vector<int64_t>{169, 159}));

  const scene::Lane* l159 = find_lane(s().map, 159);
  ASSERT_NE(l159, nullptr);
  EXPECT_EQ(l159->entry_lanes, (std::vector<int64_t>{174}));
  EXPECT_EQ(l159->left_neighbors, (std::vector<int64_t>{160, 169, 154}));

  const scene::Lane* l158 = find_lane(s().map, 158);  // three lanes merge into 158
  ASSERT_NE(l158, nullptr);
  EXPECT_EQ(l158->entry_lanes, (std::vector<int64_t>{154, 169, 159}));
  EXPECT_EQ(l158->exit_lanes, (std::vector<int64_t>{559, 558}));
}

TEST_F(WomdFixture, StopSignsAndAreasKeepTheirGeometry) {
  const scene::StopSign* ss = nullptr;
  for (const auto& x : s().map.stop_signs) {
    if (x.id == 594) ss = &x;
  }
  ASSERT_NE(ss, nullptr);
  EXPECT_EQ(ss->lanes, (std::vector<int64_t>{213, 212, 211, 210}));
  EXPECT_DOUBLE_EQ(ss->position.x, -7884.1124340439);
  EXPECT_DOUBLE_EQ(ss->position.y, -6739.4958825923331);
  const scene::Area* bump = nullptr;
  for (const auto& a : s().map.areas) {
    if (a.id == 591) bump = &a;
  }
  ASSERT_NE(bump, nullptr);
  EXPECT_EQ(bump->type, scene::AreaType::kSpeedBump);
  ASSERT_EQ(bump->polygon.size(), 4u);
  EXPECT_DOUBLE_EQ(bump->polygon[2].x, -7766.7718272421989);
}

TEST_F(WomdFixture, SignalsHaveOneListPerStep) {
  // Decode: 91 dynamic_map_states with 12 lane states each; step 0's first is lane 431,
  // LANE_STATE_UNKNOWN, the third lane 443 LANE_STATE_STOP.
  ASSERT_EQ(s().signals.size(), 91u);
  for (const auto& step : s().signals) EXPECT_EQ(step.size(), 12u);
  const auto& first = s().signals[0][0];
  EXPECT_EQ(first.lane_id, 431);
  EXPECT_EQ(first.state, scene::SignalState::kUnknown);
  EXPECT_DOUBLE_EQ(first.stop_point.x, -7811.1817935320987);
  EXPECT_DOUBLE_EQ(first.stop_point.y, -6717.7573872755256);
  EXPECT_EQ(s().signals[0][2].lane_id, 443);
  EXPECT_EQ(s().signals[0][2].state, scene::SignalState::kStop);
}

// ---- corrupted copies of the fixture ------------------------------------------------------------

class WomdCorrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto p = test::fixture(kFixture);
    if (!p) GTEST_SKIP() << "fixture ../shared/fixtures/" << kFixture << " is absent: skipped";
    bytes_ = test::read_file_bytes(*p);
    ASSERT_EQ(static_cast<int64_t>(bytes_.size()), kFixtureBytes);
    dir_ = test::make_temp_dir("womd_corrupt");
  }
  /// Writes `bytes` to a file in the temp dir and reads every record of it.
  std::vector<WomdRecord> read_copy(const std::string& bytes, WomdFileSummary* summary = nullptr) {
    const std::string path = dir_ + "/copy" + std::to_string(n_++) + ".tfrecord";
    test::write_file_bytes(path, bytes);
    last_path_ = path;
    return read_all(path, summary);
  }
  std::string bytes_, dir_, last_path_;
  int n_ = 0;
};

TEST_F(WomdCorrupt, FlippedPayloadByteIsABadPayloadCrc) {
  std::string b = bytes_;
  b[12 + 400000] ^= 0x10;
  WomdFileSummary summary;
  const auto recs = read_copy(b, &summary);
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_FALSE(recs[0].ok());
  EXPECT_EQ(recs[0].offset, 0);
  EXPECT_TRUE(contains(recs[0].skip_reason, last_path_ + ": record at byte 0: bad payload CRC")) << recs[0].skip_reason;
  EXPECT_EQ(summary.skipped, 1);
  EXPECT_EQ(summary.scenes, 0);
}

TEST_F(WomdCorrupt, FlippedLengthByteIsABadLengthCrc) {
  std::string b = bytes_;
  b[1] ^= 0x01;
  const auto recs = read_copy(b);
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_FALSE(recs[0].ok());
  EXPECT_TRUE(contains(recs[0].skip_reason, "bad length CRC")) << recs[0].skip_reason;
  EXPECT_TRUE(contains(recs[0].skip_reason, "the rest of the file is not read"));
}

TEST_F(WomdCorrupt, FlippedCrcBytesAreReported) {
  std::string len_crc = bytes_, data_crc = bytes_;
  len_crc[10] ^= 0x80;                  // stored CRC of the length
  data_crc[kFixtureBytes - 2] ^= 0x80;  // stored CRC of the payload
  const auto a = read_copy(len_crc);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_TRUE(contains(a[0].skip_reason, "bad length CRC")) << a[0].skip_reason;
  const auto b = read_copy(data_crc);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_TRUE(contains(b[0].skip_reason, "bad payload CRC")) << b[0].skip_reason;
}

TEST_F(WomdCorrupt, TruncatedHeaderIsReported) {
  const auto recs = read_copy(bytes_.substr(0, 5));
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_TRUE(contains(recs[0].skip_reason, "truncated header")) << recs[0].skip_reason;
}

TEST_F(WomdCorrupt, TruncatedRecordIsReported) {
  for (size_t keep : {size_t{500000}, static_cast<size_t>(kFixtureBytes - 2)}) {  // payload, CRC
    const auto recs = read_copy(bytes_.substr(0, keep));
    ASSERT_EQ(recs.size(), 1u);
    EXPECT_TRUE(contains(recs[0].skip_reason, "truncated record")) << recs[0].skip_reason;
  }
}

TEST_F(WomdCorrupt, SecondRecordConvertsAfterACorruptFirst) {
  const std::string payload = test::single_record_payload(bytes_);
  std::string first = test::tfrecord_frame(payload);
  ASSERT_EQ(first, bytes_) << "our writer must reproduce the fixture's framing byte for byte";
  first[12 + 1234] ^= 0x01;
  WomdFileSummary summary;
  const auto recs = read_copy(first + test::tfrecord_frame(payload), &summary);
  ASSERT_EQ(recs.size(), 2u);
  EXPECT_FALSE(recs[0].ok());
  EXPECT_TRUE(contains(recs[0].skip_reason, "bad payload CRC"));
  ASSERT_TRUE(recs[1].ok()) << recs[1].skip_reason;
  EXPECT_EQ(recs[1].offset, kFixtureBytes);
  EXPECT_EQ(recs[1].scene->provenance.record_offset, kFixtureBytes);
  EXPECT_EQ(recs[1].scene->provenance.scenario_id, "637f20cafde22ff8");
  EXPECT_EQ(recs[1].scene->agents.size(), 83u);
  EXPECT_EQ(summary.records, 2);
  EXPECT_EQ(summary.scenes, 1);
  EXPECT_EQ(summary.skipped, 1);
}

TEST_F(WomdCorrupt, UnparsablePayloadIsSkippedAndNamed) {
  // A correctly framed record whose payload is not a protobuf (0xFF... is an invalid varint tag).
  WomdFileSummary summary;
  const auto recs = read_copy(
      test::tfrecord_frame(std::string(64, '\xFF')) + test::tfrecord_frame(test::single_record_payload(bytes_)),
      &summary);
  ASSERT_EQ(recs.size(), 2u);
  EXPECT_FALSE(recs[0].ok());
  EXPECT_TRUE(contains(recs[0].skip_reason, last_path_ + ": record at byte 0: the 64-byte payload is not a valid WOMD"))
      << recs[0].skip_reason;
  EXPECT_TRUE(recs[1].ok());
  EXPECT_EQ(recs[1].offset, 12 + 64 + 4);
}

TEST_F(WomdCorrupt, BadLengthCrcLosesTheRestOfTheFile) {
  // Documented choice: no resynchronisation after a bad length; the following record is lost.
  std::string first = test::tfrecord_frame(test::single_record_payload(bytes_));
  first[3] ^= 0x01;
  const auto recs = read_copy(first + test::tfrecord_frame(test::single_record_payload(bytes_)));
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_TRUE(contains(recs[0].skip_reason, "bad length CRC"));
}

TEST(WomdFile, MissingFileThrows) {
  EXPECT_THROW(read_womd_file("/nonexistent/x.tfrecord", [](WomdRecord&) {}), itraj::Error);
}

// ---- hand-encoded scenarios ---------------------------------------------------------------------

/// A minimal protobuf wire-format writer (varint 0, fixed64 1, length-delimited 2, fixed32 5).
class Pb {
 public:
  Pb& varint(int field, int64_t v) {
    tag(field, 0);
    raw_varint(static_cast<uint64_t>(v));
    return *this;
  }
  Pb& f64(int field, double v) {
    tag(field, 1);
    uint64_t u;
    std::memcpy(&u, &v, 8);
    buf_ += test::little_endian(u, 8);
    return *this;
  }
  Pb& f32(int field, float v) {
    tag(field, 5);
    uint32_t u;
    std::memcpy(&u, &v, 4);
    buf_ += test::little_endian(u, 4);
    return *this;
  }
  Pb& bytes(int field, const std::string& s) {
    tag(field, 2);
    raw_varint(s.size());
    buf_ += s;
    return *this;
  }
  Pb& msg(int field, const Pb& m) { return bytes(field, m.str()); }
  Pb& packed(int field, const std::vector<int64_t>& vs) {
    Pb inner;
    for (int64_t v : vs) inner.raw_varint(static_cast<uint64_t>(v));
    return bytes(field, inner.str());
  }
  [[nodiscard]] const std::string& str() const { return buf_; }

 private:
  void tag(int field, int wire) { raw_varint(static_cast<uint64_t>(field) << 3 | static_cast<uint64_t>(wire)); }
  void raw_varint(uint64_t v) {
    while (v >= 0x80) {
      buf_.push_back(static_cast<char>((v & 0x7F) | 0x80));
      v >>= 7;
    }
    buf_.push_back(static_cast<char>(v));
  }
  std::string buf_;
};

Pb object_state(double x, double y, float heading, bool valid) {
  Pb s;
  s.f64(2, x).f64(3, y).f64(4, 1.0).f32(5, 4.5f).f32(6, 2.0f).f32(7, 1.5f).f32(8, heading);
  s.f32(9, 10.0f).f32(10, 0.0f).varint(11, valid ? 1 : 0);
  return s;
}

/// A scenario of `steps` steps at 10 Hz with a vehicle (id 7) and a pedestrian (id 9), one lane,
/// `num_dynamic` dynamic map states. Fields the tests vary are parameters.
struct Synth {
  int steps = 199;
  int states_of_track1 = -1;  // -1: = steps
  int sdc = 0;
  int current = 10;
  int ttp = 1;
  int num_dynamic = 3;
  bool unknown_fields = true;
  [[nodiscard]] std::string encode() const {
    Pb sc;
    for (int t = 0; t < steps; ++t) sc.f64(1, 0.1 * t);
    Pb veh, ped;
    veh.varint(1, 7).varint(2, 1);
    for (int t = 0; t < steps; ++t) veh.msg(3, object_state(1.0 * t, 0.0, 0.0f, true));
    ped.varint(1, 9).varint(2, 2);
    const int n1 = states_of_track1 < 0 ? steps : states_of_track1;
    for (int t = 0; t < n1; ++t) ped.msg(3, object_state(5.0, 0.1 * t, 1.57f, t % 2 == 0));
    sc.msg(2, veh).msg(2, ped);
    sc.varint(4, 9);
    sc.bytes(5, "synthetic-199");
    sc.varint(6, sdc);
    for (int t = 0; t < num_dynamic; ++t) {
      Pb d, ls, stop;
      stop.f64(1, 3.0).f64(2, 4.0);
      ls.varint(1, 100).varint(2, 6).msg(3, stop);
      d.msg(1, ls);
      sc.msg(7, d);
    }
    Pb feature, lane, p0, p1;
    p0.f64(1, 0.0).f64(2, 0.0);
    p1.f64(1, 50.0).f64(2, 0.0);
    lane.f64(1, 25.0).varint(2, 1).varint(3, 1).msg(8, p0).msg(8, p1).packed(9, {101, 102}).packed(10, {103});
    feature.varint(1, 100).msg(3, lane);
    sc.msg(8, feature);
    Pb unknown_kind;
    unknown_kind.varint(1, 555).bytes(11, "future feature kind");  // no oneof case we know
    sc.msg(8, unknown_kind);
    sc.varint(10, current);
    Pb rp;
    rp.varint(1, ttp).varint(2, 2);
    sc.msg(11, rp);
    if (unknown_fields) {
      sc.bytes(12, std::string(40, 'L'));  // compressed_frame_laser_data
      sc.bytes(13, std::string(8, 'C'));   // frame_camera_tokens
    }
    return sc.str();
  }
};

TEST(WomdSynthetic, ReadsA199StepScenario) {
  const std::string dir = test::make_temp_dir("womd_synth");
  const std::string path = dir + "/training_20s.tfrecord";
  test::write_file_bytes(path, test::tfrecord_frame(Synth{}.encode()));
  const auto recs = read_all(path);
  ASSERT_EQ(recs.size(), 1u);
  ASSERT_TRUE(recs[0].ok()) << recs[0].skip_reason;
  const scene::Scene& s = *recs[0].scene;
  EXPECT_EQ(s.num_steps, 199);
  EXPECT_EQ(s.timestamps_s.size(), 199u);
  EXPECT_DOUBLE_EQ(s.timestamps_s.back(), 19.8);
  EXPECT_EQ(s.dt_s, 0.1);
  EXPECT_EQ(s.provenance.scenario_id, "synthetic-199");
  ASSERT_EQ(s.agents.size(), 2u);
  EXPECT_EQ(s.agents[1].type, scene::AgentType::kPedestrian);
  EXPECT_EQ(s.agents[0].states.size(), 199u);
  EXPECT_DOUBLE_EQ(s.agents[0].states[198].x_m, 198.0);
  EXPECT_FALSE(s.agents[1].states[197].valid);  // odd steps invalid
  EXPECT_TRUE(s.agents[1].states[198].valid);
  EXPECT_EQ(s.tracks_to_predict, (std::vector<int32_t>{1}));
  EXPECT_EQ(s.objects_of_interest, (std::vector<int64_t>{9}));
  // 3 dynamic states for 199 steps: lists 3..198 are empty.
  ASSERT_EQ(s.signals.size(), 199u);
  EXPECT_EQ(s.signals[2].size(), 1u);
  EXPECT_EQ(s.signals[2][0].state, scene::SignalState::kGo);
  EXPECT_EQ(s.signals[2][0].stop_point, scene::Vec2(3.0, 4.0));
  EXPECT_TRUE(s.signals[3].empty());
  // The feature of an unknown kind is skipped; the lane decodes its packed ids.
  ASSERT_EQ(s.map.num_features(), 1u);
  const scene::Lane& l = s.map.lanes[0];
  EXPECT_DOUBLE_EQ(l.speed_limit_mps, 25 * 0.44704);
  EXPECT_EQ(l.type, scene::LaneType::kFreeway);
  EXPECT_TRUE(l.interpolating);
  EXPECT_EQ(l.entry_lanes, (std::vector<int64_t>{101, 102}));
  EXPECT_EQ(l.exit_lanes, (std::vector<int64_t>{103}));
}

void expect_rejected(const Synth& sy, const std::string& what) {
  try {
    (void)convert_womd_scenario(sy.encode(), "bad.tfrecord", 4242);
    ADD_FAILURE() << "expected itraj::Error mentioning '" << what << "'";
  } catch (const itraj::Error& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(contains(msg, "bad.tfrecord: record at byte 4242 (scenario synthetic-199)")) << msg;
    EXPECT_TRUE(contains(msg, what)) << msg;
  }
}

TEST(WomdSynthetic, RejectsInconsistentScenarios) {
  Synth short_track;
  short_track.states_of_track1 = 198;
  expect_rejected(short_track, "tracks[1] (id 9) has 198 states, expected one per timestamp (199)");
  Synth bad_sdc;
  bad_sdc.sdc = 2;
  expect_rejected(bad_sdc, "sdc_track_index 2 out of range [0, 2)");
  Synth bad_now;
  bad_now.current = 199;
  expect_rejected(bad_now, "current_time_index 199 out of range [0, 199)");
  Synth bad_ttp;
  bad_ttp.ttp = -1;
  expect_rejected(bad_ttp, "tracks_to_predict[0].track_index -1 out of range");
  Synth too_many_signals;
  too_many_signals.steps = 5;
  too_many_signals.num_dynamic = 6;
  too_many_signals.current = 1;
  expect_rejected(too_many_signals, "6 dynamic_map_states, expected at most one per step (5)");
}

TEST(WomdSynthetic, UnknownFieldsAreIgnored) {
  Synth with, without;
  without.unknown_fields = false;
  EXPECT_EQ(convert_womd_scenario(with.encode(), "f", 0), convert_womd_scenario(without.encode(), "f", 0));
}

TEST(WomdSynthetic, NotAProtobufThrowsNamingFileAndOffset) {
  try {
    (void)convert_womd_scenario(std::string("\x0a\xff\xff\xff\x0f", 5), "x.tfrecord", 77);
    ADD_FAILURE() << "expected itraj::Error";
  } catch (const itraj::Error& e) {
    EXPECT_TRUE(contains(e.what(), "x.tfrecord: record at byte 77: the 5-byte payload is not a valid WOMD Scenario"))
        << e.what();
  }
}

TEST(WomdSynthetic, NoTracksIsRejected) {
  Pb sc;
  sc.f64(1, 0.0).bytes(5, "empty");
  EXPECT_THROW((void)convert_womd_scenario(sc.str(), "f", 0), itraj::Error);
}

}  // namespace
}  // namespace itraj::sources
