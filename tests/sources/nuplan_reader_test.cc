// The nuPlan reader on the synthetic log and map of tests/test_util/nuplan_fixture.h (real
// schemas, hand-known contents: see that header for every value used below).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "interacttraj/core/error.h"
#include "interacttraj/sources/nuplan_reader.h"
#include "test_util/nuplan_fixture.h"
#include "test_util/paths.h"

namespace itraj::sources {
namespace {

namespace fx = itraj::test::nuplan;
using scene::AgentType;
using scene::Scene;

constexpr double kPi = 3.14159265358979323846;
constexpr double kCm = 0.01;
constexpr int64_t kC = kNuplanConnectorIdOffset;

class NuplanReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = itraj::test::make_temp_dir("nuplan");
    db_ = dir_ + "/2021.08.30.15.00.00_veh-35_00001_00002.db";
    gpkg_ = dir_ + "/map.gpkg";
    fx::write_log_db(db_);
    fx::write_map_gpkg(gpkg_);
  }
  NuplanOptions options() const {
    NuplanOptions o;
    o.db_path = db_;
    o.map_path = gpkg_;
    o.map_margin_m = 400.0;  // every fixture lane but the far lane 4
    return o;
  }
  std::string copy(const std::string& from, const std::string& name) const {
    const std::string to = dir_ + "/" + name;
    std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing);
    return to;
  }
  static std::string error_of(const NuplanOptions& o) {
    try {
      (void)read_nuplan(o);
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  }
  static const scene::Lane* lane(const Scene& s, int64_t id) {
    for (const auto& l : s.map.lanes)
      if (l.id == id) return &l;
    return nullptr;
  }
  std::string dir_, db_, gpkg_;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST_F(NuplanReaderTest, ReadsEveryScene_ResampledTo10Hz) {
  const auto scenes = read_nuplan(options());
  // Scene C has no lidar_pc rows and is skipped; A and B come in time order.
  ASSERT_EQ(scenes.size(), 2u);
  const Scene& a = scenes[0];
  const Scene& b = scenes[1];
  EXPECT_EQ(a.provenance.scenario_id, fx::kSceneA);
  EXPECT_EQ(b.provenance.scenario_id, fx::kSceneB);
  EXPECT_EQ(a.provenance.source, "nuplan");
  EXPECT_EQ(a.provenance.file, db_);
  EXPECT_EQ(a.frame, scene::FrameKind::kSource);
  // Scene A: 40 frames at 20 Hz, first at t0 - 2 ms, last at 1.95 s - 2 ms: span 1.950 s, so
  // floor(1.95 / 0.1) + 1 = 20 steps. Scene B: 20 frames, span (2.95 + 0.002) - 2.0 = 0.952 s,
  // so 10 steps.
  EXPECT_EQ(a.num_steps, 20);
  EXPECT_EQ(b.num_steps, 10);
  EXPECT_DOUBLE_EQ(a.dt_s, 0.1);
  ASSERT_EQ(a.timestamps_s.size(), 20u);
  EXPECT_NEAR(a.timestamps_s[0], (fx::kT0Us - 2000) * 1e-6, 1e-6);
  EXPECT_NEAR(a.timestamps_s[19] - a.timestamps_s[0], 1.9, 1e-6);
  for (const Scene& s : scenes) EXPECT_NO_THROW(scene::validate(s, "test"));
}

TEST_F(NuplanReaderTest, EgoFromEgoPose_QuaternionYaw_RearAxleToCentre) {
  const auto scenes = read_nuplan(options());
  const Scene& a = scenes[0];
  ASSERT_EQ(a.ego_index, 0);
  const auto& ego = a.ego();
  EXPECT_EQ(ego.name, "ego");
  EXPECT_EQ(ego.type, AgentType::kVehicle);
  EXPECT_DOUBLE_EQ(ego.length_m, 5.176);
  EXPECT_DOUBLE_EQ(ego.width_m, 2.297);
  for (const auto& st : ego.states) EXPECT_TRUE(st.valid);
  // Step 3 takes frame 6 (jitter (6 % 3 - 1) * 2 ms = -2 ms): t = 0.298 s. Rear axle at
  // kE0 + 5 * 0.298 = kE0 + 1.49; the centre is 1.461 m further along yaw 0: kE0 + 2.951.
  const auto& s3 = ego.states[3];
  EXPECT_NEAR(s3.x_m, fx::kE0 + 2.951, 1e-6);
  EXPECT_NEAR(s3.y_m, fx::kN0, 1e-6);
  EXPECT_NEAR(s3.heading_rad, 0.0, 1e-12);
  EXPECT_NEAR(s3.vx_mps, 5.0, 1e-9);
  EXPECT_NEAR(s3.vy_mps, 0.0, 1e-9);

  // Scene B, step 4 = frame 48 (jitter -2 ms): t - 2 = 0.398 s. yaw = pi/2 + 0.2 * 0.398
  // = pi/2 + 0.0796 from the quaternion (cos(yaw/2), 0, 0, sin(yaw/2)). Rear axle
  // (kE0 + 10, kN0 + 1.99); centre = rear + 1.461 (cos yaw, sin yaw) = rear + 1.461 (-sin d,
  // cos d) with d = 0.0796. Velocity = 5 (cos yaw, sin yaw) + 0.2 * 1.461 (-sin yaw, cos yaw).
  const auto& e4 = scenes[1].ego().states[4];
  const double d = 0.0796;
  EXPECT_NEAR(e4.heading_rad, kPi / 2 + d, 1e-9);
  EXPECT_NEAR(e4.x_m, fx::kE0 + 10.0 - 1.461 * std::sin(d), 1e-6);
  EXPECT_NEAR(e4.y_m, fx::kN0 + 1.99 + 1.461 * std::cos(d), 1e-6);
  EXPECT_NEAR(e4.vx_mps, -5.0 * std::sin(d) - 0.2922 * std::cos(d), 1e-6);
  EXPECT_NEAR(e4.vy_mps, 5.0 * std::cos(d) - 0.2922 * std::sin(d), 1e-6);
}

TEST_F(NuplanReaderTest, EgoPoseAsBoxCentreWhenAsked) {
  NuplanOptions o = options();
  o.ego_pose_is_rear_axle = false;
  const auto scenes = read_nuplan(o);
  EXPECT_NEAR(scenes[0].ego().states[3].x_m, fx::kE0 + 1.49, 1e-6);  // no 1.461 m shift
}

TEST_F(NuplanReaderTest, AgentsFromLidarBox_TrackTokensAndCategories) {
  const auto scenes = read_nuplan(options());
  const Scene& a = scenes[0];
  // Ego, then tracks by first step (all step 0), then token: ...01 vehicle, ...02 pedestrian,
  // ...04 traffic cone. The bicycle (...03) is only in scene B.
  ASSERT_EQ(a.agents.size(), 4u);
  EXPECT_EQ(a.agents[1].name, fx::kTrackVehicle);
  EXPECT_EQ(a.agents[2].name, fx::kTrackPedestrian);
  EXPECT_EQ(a.agents[3].name, fx::kTrackCone);
  for (size_t i = 0; i < a.agents.size(); ++i) EXPECT_EQ(a.agents[i].id, static_cast<int64_t>(i));
  EXPECT_EQ(a.agents[1].type, AgentType::kVehicle);
  EXPECT_EQ(a.agents[2].type, AgentType::kPedestrian);
  EXPECT_EQ(a.agents[3].type, AgentType::kOther);  // traffic_cone
  EXPECT_EQ(a.num_vehicles(), 2);                  // ego + the vehicle
  // Dimensions from `track` (width 2.0, length 4.8, height 1.6)...
  EXPECT_DOUBLE_EQ(a.agents[1].length_m, 4.8);
  EXPECT_DOUBLE_EQ(a.agents[1].width_m, 2.0);
  EXPECT_DOUBLE_EQ(a.agents[1].height_m, 1.6);
  // ...or from the box when the track's are NULL (the cone: 0.4 x 0.4 x 0.8).
  EXPECT_DOUBLE_EQ(a.agents[3].length_m, 0.4);
  EXPECT_DOUBLE_EQ(a.agents[3].height_m, 0.8);

  // Vehicle at step 3 (frame 6, t = 0.298 s): (kE0 + 20 + 2.98, kN0 + 3.5), yaw 0.1, v (10, 0).
  const auto& v3 = a.agents[1].states[3];
  ASSERT_TRUE(v3.valid);
  EXPECT_NEAR(v3.x_m, fx::kE0 + 22.98, 1e-6);
  EXPECT_NEAR(v3.y_m, fx::kN0 + 3.5, 1e-6);
  EXPECT_NEAR(v3.heading_rad, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(v3.vx_mps, 10.0);
  // The pedestrian has boxes at frames 0-19 only: steps 0-9 (frames 0, 2, ..., 18) are valid,
  // 10-19 are not. Step 9 = frame 18 (jitter -2 ms): t = 0.898, y = kN0 + 8 - 0.898.
  const auto& ped = a.agents[2].states;
  for (int k = 0; k < 20; ++k) EXPECT_EQ(ped[static_cast<size_t>(k)].valid, k < 10) << k;
  EXPECT_NEAR(ped[9].y_m, fx::kN0 + 7.102, 1e-6);
  EXPECT_NEAR(ped[9].heading_rad, -kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(ped[9].vy_mps, -1.0);

  // Scene B: ego, the vehicle (its track spans both scenes: same name) and the bicycle.
  const Scene& b = scenes[1];
  ASSERT_EQ(b.agents.size(), 3u);
  EXPECT_EQ(b.agents[1].name, fx::kTrackVehicle);
  EXPECT_EQ(b.agents[2].name, fx::kTrackBicycle);
  EXPECT_EQ(b.agents[2].type, AgentType::kCyclist);
  // Vehicle, scene B step 0 = frame 40 (jitter 0): t = 2.0, x = kE0 + 20 + 20.
  EXPECT_NEAR(b.agents[1].states[0].x_m, fx::kE0 + 40.0, 1e-6);
}

TEST_F(NuplanReaderTest, StaticObjectsCanBeDropped) {
  NuplanOptions o = options();
  o.include_static_objects = false;
  const auto scenes = read_nuplan(o);
  ASSERT_EQ(scenes[0].agents.size(), 3u);  // the traffic cone is gone
  for (const auto& ag : scenes[0].agents) EXPECT_NE(ag.type, AgentType::kOther);
}

TEST_F(NuplanReaderTest, OtherStepsResampleTheSameFrames) {
  // dt 0.05 s: floor(1.95 / 0.05) + 1 = 40 steps, every frame used once (all within 4 ms).
  // dt 0.2 s: floor(1.95 / 0.2) + 1 = 10 steps.
  NuplanOptions o = options();
  o.scene_tokens = {fx::kSceneA};
  o.dt_s = 0.05;
  auto s = read_nuplan(o);
  ASSERT_EQ(s[0].num_steps, 40);
  for (const auto& st : s[0].ego().states) EXPECT_TRUE(st.valid);
  // Step 39 = frame 39, t = 1.95 - 0.002: rear axle kE0 + 9.74, centre + 1.461.
  EXPECT_NEAR(s[0].ego().states[39].x_m, fx::kE0 + 9.74 + 1.461, 1e-6);
  o.dt_s = 0.2;
  s = read_nuplan(o);
  EXPECT_EQ(s[0].num_steps, 10);
}

TEST_F(NuplanReaderTest, MapReprojectedFromLonLatToUtm) {
  const auto scenes = read_nuplan(options());
  const Scene& a = scenes[0];
  // Lane fids keep their id; connector fids (which overlap them) get the offset. Lane 4 (12 km
  // away) is outside the 400 m crop.
  std::vector<int64_t> ids;
  for (const auto& l : a.map.lanes) ids.push_back(l.id);
  EXPECT_EQ(ids, (std::vector<int64_t>{1, 2, 3, kC + 1, kC + 2, kC + 3, kC + 4}));

  // Expected UTM 19N coordinates, derived independently when this test was written with PROJ's
  // command line tool (Debian proj-bin 9.1.1), e.g.
  //   echo "42.35 -71.0530" | cs2cs -d 4 EPSG:4326 EPSG:32619   ->  330906.9092 4690678.7781
  // and cross-checked with a separate Python implementation of the Krueger n-series transverse
  // Mercator (WGS84, k0 0.9996, lon0 -69 deg, false easting 500 km), which agreed to 0.1 mm.
  const scene::Lane* l1 = lane(a, 1);
  ASSERT_NE(l1, nullptr);
  ASSERT_EQ(l1->centerline.size(), 3u);
  const double lane1[3][2] = {{330906.9092, 4690678.7781},   // -71.0530, 42.3500
                              {331030.4600, 4690675.7956},   // -71.0515, 42.3500
                              {331112.8272, 4690673.8085}};  // -71.0505, 42.3500
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(l1->centerline[i].x, lane1[i][0], kCm) << i;
    EXPECT_NEAR(l1->centerline[i].y, lane1[i][1], kCm) << i;
  }
  // Lane 3 is stored big-endian with z: same answer path.
  const scene::Lane* l3 = lane(a, 3);
  ASSERT_NE(l3, nullptr);
  ASSERT_EQ(l3->centerline.size(), 2u);
  EXPECT_NEAR(l3->centerline[0].x, 331152.9398, kCm);  // -71.0500, 42.3496
  EXPECT_NEAR(l3->centerline[0].y, 4690628.3983, kCm);
  EXPECT_NEAR(l3->centerline[1].x, 331148.6557, kCm);  // -71.0500, 42.3480
  EXPECT_NEAR(l3->centerline[1].y, 4690450.7306, kCm);
  // Connector 2 is a MultiLineString of two members sharing a joint: 3 points.
  const scene::Lane* c2 = lane(a, kC + 2);
  ASSERT_NE(c2, nullptr);
  ASSERT_EQ(c2->centerline.size(), 3u);
  EXPECT_NEAR(c2->centerline[1].x, 331145.5063, kCm);  // -71.0501, 42.3499
  EXPECT_NEAR(c2->centerline[1].y, 4690661.9097, kCm);
}

TEST_F(NuplanReaderTest, LaneGraph_Connectors_Intersections_SpeedLimits) {
  const auto scenes = read_nuplan(options());
  const Scene& a = scenes[0];
  using V = std::vector<int64_t>;
  // A connector goes from exit_lane_fid (its entry link) to entry_lane_fid (its exit link).
  EXPECT_EQ(lane(a, 1)->entry_lanes, V{});
  EXPECT_EQ(lane(a, 1)->exit_lanes, (V{kC + 1, kC + 2}));
  EXPECT_EQ(lane(a, 2)->entry_lanes, (V{kC + 1, kC + 4}));
  EXPECT_EQ(lane(a, 2)->exit_lanes, (V{kC + 3}));
  EXPECT_EQ(lane(a, 3)->entry_lanes, (V{kC + 2}));
  EXPECT_EQ(lane(a, 3)->exit_lanes, (V{kC + 4}));
  EXPECT_EQ(lane(a, kC + 1)->entry_lanes, V{1});
  EXPECT_EQ(lane(a, kC + 1)->exit_lanes, V{2});
  EXPECT_EQ(lane(a, kC + 2)->exit_lanes, V{3});
  EXPECT_EQ(lane(a, kC + 3)->entry_lanes, V{2});
  EXPECT_EQ(lane(a, kC + 3)->exit_lanes, V{});  // lane 4 is not in this scene's map
  for (int64_t id : {1, 2, 3}) {
    EXPECT_FALSE(lane(a, id)->is_junction_internal) << id;
    EXPECT_FALSE(lane(a, id)->interpolating) << id;
  }
  for (int64_t id : {kC + 1, kC + 2, kC + 3, kC + 4}) EXPECT_TRUE(lane(a, id)->is_junction_internal);
  // In an intersection: connector 1 by its intersection_fid, connector 2 by geometry (NULL
  // intersection_fid, middle inside the polygon). Connector 3 is outside; connector 4's middle
  // lies in the notch of the concave polygon, i.e. outside it.
  EXPECT_TRUE(lane(a, kC + 1)->interpolating);
  EXPECT_TRUE(lane(a, kC + 2)->interpolating);
  EXPECT_FALSE(lane(a, kC + 3)->interpolating);
  EXPECT_FALSE(lane(a, kC + 4)->interpolating);
  EXPECT_DOUBLE_EQ(lane(a, 1)->speed_limit_mps, 13.4);
  EXPECT_DOUBLE_EQ(lane(a, 3)->speed_limit_mps, 8.9);
  EXPECT_DOUBLE_EQ(lane(a, kC + 1)->speed_limit_mps, 11.0);
  EXPECT_DOUBLE_EQ(lane(a, kC + 2)->speed_limit_mps, 0.0);  // NULL
  EXPECT_EQ(lane(a, 1)->type, scene::LaneType::kSurfaceStreet);
}

TEST_F(NuplanReaderTest, MapCropFollowsTheMargin) {
  NuplanOptions o = options();
  o.map_margin_m = 10.0;
  // Scene A's ego centre spans x in [kE0 + 1.451, kE0 + 10.971] at y = kN0 (steps 0 and 19 =
  // frames 0 and 38, t = -0.002 and 1.902 s): grown by 10 m, only
  // lane 1 (which passes through, with no vertex inside) meets the box; its links are pruned.
  Scene a = read_nuplan(o)[0];
  ASSERT_EQ(a.map.lanes.size(), 1u);
  EXPECT_EQ(a.map.lanes[0].id, 1);
  EXPECT_TRUE(a.map.lanes[0].exit_lanes.empty());
  // A negative margin keeps the whole map: lane 4 and the link connector 3 -> lane 4 return.
  o.map_margin_m = -1.0;
  a = read_nuplan(o)[0];
  EXPECT_EQ(a.map.lanes.size(), 8u);
  EXPECT_EQ(lane(a, kC + 3)->exit_lanes, std::vector<int64_t>{4});
  EXPECT_EQ(a.map, read_nuplan_map(gpkg_));
  // No map at all.
  o.map_path.clear();
  EXPECT_TRUE(read_nuplan(o)[0].map.lanes.empty());
}

TEST_F(NuplanReaderTest, CrosswalksAreAreasOfTheirExteriorRing_CroppedLikeTheLanes) {
  NuplanOptions o = options();
  Scene a = read_nuplan(o)[0];
  // Margin 400 m: crosswalk 1 (across the ego's path) and the near member of crosswalk 2's
  // MultiPolygon (about 130 m away); the far member of 2, crosswalk 3 (12 km east) and the
  // NULL crosswalk 4 are not there.
  ASSERT_EQ(a.map.areas.size(), 2u);
  EXPECT_EQ(a.map.areas[0].id, 1);
  EXPECT_EQ(a.map.areas[1].id, 2);
  for (const auto& ar : a.map.areas) EXPECT_EQ(ar.type, scene::AreaType::kCrosswalk);
  // Crosswalk 1: the exterior ring, stored closed (5 points), becomes 4 points (first point not
  // repeated); the hole is dropped. Expected UTM 19N coordinates from PROJ's command line tool
  // (Debian proj-bin 9.1.1), the transformation the fixture's layers need (EPSG:4326 ->
  // meta projectedCoordSystem epsg:32619):
  //   printf '42.34995 -71.0517\n...' | cs2cs -d 4 EPSG:4326 EPSG:32619
  // and cross-checked with a separate Python Krueger n-series transverse Mercator (WGS84,
  // k0 0.9996, lon0 -69 deg, false easting 500 km), which agreed to 0.1 mm.
  const double cw1[4][2] = {{331013.8526, 4690670.6410},   // -71.0517, 42.34995
                            {331030.3261, 4690670.2435},   // -71.0515, 42.34995
                            {331030.5940, 4690681.3477},   // -71.0515, 42.35005
                            {331014.1206, 4690681.7452}};  // -71.0517, 42.35005
  const auto& p1 = a.map.areas[0].polygon;
  ASSERT_EQ(p1.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(p1[i].x, cw1[i][0], kCm) << i;
    EXPECT_NEAR(p1[i].y, cw1[i][1], kCm) << i;
  }
  // Crosswalk 2's near member: (-71.0502, 42.3490) -> (331134.8596, 4690562.1702) first.
  const auto& p2 = a.map.areas[1].polygon;
  ASSERT_EQ(p2.size(), 4u);
  EXPECT_NEAR(p2[0].x, 331134.8596, kCm);
  EXPECT_NEAR(p2[0].y, 4690562.1702, kCm);

  // Margin 10 m: the box is x in [kE0 - 8.549, kE0 + 20.971], y in [kN0 - 10, kN0 + 10]
  // (see MapCropFollowsTheMargin). Crosswalk 1 has (331013.85, 4690670.64) = (kE0 + 13.85,
  // kN0 - 5.36) inside it; crosswalk 2's nearest point (x = kE0 + 134.3) is not.
  o.map_margin_m = 10.0;
  a = read_nuplan(o)[0];
  ASSERT_EQ(a.map.areas.size(), 1u);
  EXPECT_EQ(a.map.areas[0].id, 1);

  // A negative margin keeps every crosswalk: 1, both members of 2 (each its own Area, both with
  // id 2), 3 (big-endian with z: same 4 points). NULL geometry (4) gives none.
  o.map_margin_m = -1.0;
  a = read_nuplan(o)[0];
  std::vector<int64_t> ids;
  for (const auto& ar : a.map.areas) ids.push_back(ar.id);
  EXPECT_EQ(ids, (std::vector<int64_t>{1, 2, 2, 3}));
  ASSERT_EQ(a.map.areas.size(), 4u);
  EXPECT_EQ(a.map.areas[3].polygon.size(), 4u);
  // (-70.8995, 42.3498) -> (343549.7252, 4690362.6743) by the same cs2cs call.
  EXPECT_NEAR(a.map.areas[3].polygon[0].x, 343549.7252, kCm);
  EXPECT_NEAR(a.map.areas[3].polygon[0].y, 4690362.6743, kCm);
  EXPECT_EQ(read_nuplan_map(gpkg_).areas, a.map.areas);
}

TEST_F(NuplanReaderTest, MapWithoutACrosswalksTableStillReads) {
  NuplanOptions o = options();
  const Scene with = read_nuplan(o)[0];
  o.map_path = copy(gpkg_, "no_crosswalks.gpkg");
  fx::exec_sql(o.map_path,
               "DROP TABLE crosswalks;"
               "DELETE FROM gpkg_geometry_columns WHERE table_name = 'crosswalks';"
               "DELETE FROM gpkg_contents WHERE table_name = 'crosswalks';");
  const Scene without = read_nuplan(o)[0];
  EXPECT_TRUE(without.map.areas.empty());
  ASSERT_EQ(with.map.areas.size(), 2u);  // so the table did make a difference
  EXPECT_EQ(without.map.lanes, with.map.lanes);
}

TEST_F(NuplanReaderTest, CorruptCrosswalkGeometryNamesFileLayerAndFid) {
  NuplanOptions o = options();
  o.map_path = copy(gpkg_, "bad_crosswalk.gpkg");
  // "GP", version 0, flags 1, srs 4326, then a Polygon WKB (LE, type 3) of 1 ring announcing 5
  // points, then only 2 bytes of the first point.
  fx::exec_sql(o.map_path,
               "UPDATE crosswalks SET geom = X'47500001E6100000010300000001000000050000000000' "
               "WHERE fid = 2");
  std::string m = error_of(o);
  EXPECT_NE(m.find(o.map_path), std::string::npos) << m;
  EXPECT_NE(m.find("crosswalks fid 2"), std::string::npos) << m;
  EXPECT_NE(m.find("truncated"), std::string::npos) << m;

  // A LineString (lane 1's centreline) where a polygon belongs.
  o.map_path = copy(gpkg_, "line_crosswalk.gpkg");
  fx::exec_sql(o.map_path,
               "UPDATE crosswalks SET geom = (SELECT geom FROM baseline_paths WHERE fid = 1) "
               "WHERE fid = 3");
  m = error_of(o);
  EXPECT_NE(m.find(o.map_path), std::string::npos) << m;
  EXPECT_NE(m.find("crosswalks fid 3"), std::string::npos) << m;
  EXPECT_NE(m.find("expected a Polygon or MultiPolygon, found WKB type 2"), std::string::npos) << m;

  // Text instead of a geometry BLOB.
  o.map_path = copy(gpkg_, "text_crosswalk.gpkg");
  fx::exec_sql(o.map_path, "UPDATE crosswalks SET geom = 'POLYGON((0 0, 1 0, 1 1))' WHERE fid = 1");
  m = error_of(o);
  EXPECT_NE(m.find("crosswalks fid 1"), std::string::npos) << m;
  EXPECT_NE(m.find("not a BLOB"), std::string::npos) << m;
}

TEST_F(NuplanReaderTest, TrafficLightsPerStep) {
  const auto scenes = read_nuplan(options());
  const Scene& a = scenes[0];
  ASSERT_EQ(a.signals.size(), 20u);
  // Connector 1 is green for frames < 20 (steps 0-9), red after; connector 2 unknown;
  // connector 99 is not in the map and is left out.
  for (size_t k = 0; k < 20; ++k) {
    ASSERT_EQ(a.signals[k].size(), 2u) << k;
    EXPECT_EQ(a.signals[k][0].lane_id, kC + 1);
    EXPECT_EQ(a.signals[k][0].state, k < 10 ? scene::SignalState::kGo : scene::SignalState::kStop);
    EXPECT_EQ(a.signals[k][1].lane_id, kC + 2);
    EXPECT_EQ(a.signals[k][1].state, scene::SignalState::kUnknown);
  }
  // Stop point = the connector's first point (-71.0505, 42.35) -> (331112.8272, 4690673.8085).
  EXPECT_NEAR(a.signals[0][0].stop_point.x, 331112.8272, kCm);
  EXPECT_NEAR(a.signals[0][0].stop_point.y, 4690673.8085, kCm);
  ASSERT_EQ(scenes[1].signals.size(), 10u);
  for (const auto& step : scenes[1].signals) EXPECT_TRUE(step.empty());
}

TEST_F(NuplanReaderTest, SelectsScenesByToken_EitherCase) {
  NuplanOptions o = options();
  o.scene_tokens = {"ABCDEF012345678A", fx::kSceneA};
  const auto scenes = read_nuplan(o);
  ASSERT_EQ(scenes.size(), 2u);
  EXPECT_EQ(scenes[0].provenance.scenario_id, fx::kSceneB);  // in the order asked
  EXPECT_EQ(scenes[1].provenance.scenario_id, fx::kSceneA);
}

TEST_F(NuplanReaderTest, ListsScenes) {
  const auto list = list_nuplan_scenes(db_);
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0].token, fx::kSceneA);
  EXPECT_EQ(list[0].name, "scene-000");
  EXPECT_EQ(list[0].num_lidar_pc, 40);
  EXPECT_EQ(list[0].start_us, fx::frame_timestamp_us(0));
  EXPECT_EQ(list[0].end_us, fx::frame_timestamp_us(39));
  EXPECT_EQ(list[1].token, fx::kSceneB);
  EXPECT_EQ(list[2].token, fx::kSceneC);  // no lidar_pc: last
  EXPECT_EQ(list[2].num_lidar_pc, 0);
}

TEST_F(NuplanReaderTest, IndexedAndUnindexedLogsGiveTheSameScenes) {
  // With indexes on lidar_pc_token the reader looks boxes up per frame, one scene at a time;
  // without, it makes one pass. Same answer.
  const std::string indexed = copy(db_, "indexed.db");
  fx::exec_sql(indexed,
               "CREATE INDEX idx_lidar_box_lidar_pc_token ON lidar_box(lidar_pc_token);"
               "CREATE INDEX idx_tls_lidar_pc_token ON traffic_light_status(lidar_pc_token);");
  NuplanOptions o = options();
  auto plain = read_nuplan(o);
  o.db_path = indexed;
  auto fast = read_nuplan(o);
  ASSERT_EQ(plain.size(), fast.size());
  for (size_t i = 0; i < plain.size(); ++i) {
    fast[i].provenance.file = plain[i].provenance.file;
    EXPECT_TRUE(plain[i] == fast[i]) << i;
  }
}

TEST_F(NuplanReaderTest, LeavesTheFilesUntouched) {
  const std::string before_db = slurp(db_), before_map = slurp(gpkg_);
  (void)read_nuplan(options());
  EXPECT_EQ(slurp(db_), before_db);
  EXPECT_EQ(slurp(gpkg_), before_map);
  for (const char* suffix : {"-journal", "-wal", "-shm"}) {
    EXPECT_FALSE(std::filesystem::exists(db_ + suffix)) << suffix;
    EXPECT_FALSE(std::filesystem::exists(gpkg_ + suffix)) << suffix;
  }
}

// ---- errors ---------------------------------------------------------------------------------

TEST_F(NuplanReaderTest, MissingFileNamesIt) {
  NuplanOptions o = options();
  o.db_path = dir_ + "/nope.db";
  std::string m = error_of(o);
  EXPECT_NE(m.find(o.db_path), std::string::npos) << m;
  EXPECT_NE(m.find("no such file"), std::string::npos) << m;
  o = options();
  o.map_path = dir_ + "/nope.gpkg";
  m = error_of(o);
  EXPECT_NE(m.find(o.map_path), std::string::npos) << m;
}

TEST_F(NuplanReaderTest, NotASqliteFile) {
  const std::string txt = dir_ + "/log.db";
  std::ofstream(txt) << "this is a text file, long enough to not be an empty database........";
  NuplanOptions o = options();
  o.db_path = txt;
  const std::string m = error_of(o);
  EXPECT_NE(m.find(txt), std::string::npos) << m;
  EXPECT_NE(m.find("not a SQLite database"), std::string::npos) << m;
}

TEST_F(NuplanReaderTest, WrongSchemaNamesFileTableAndColumn) {
  NuplanOptions o = options();
  o.db_path = copy(db_, "no_yaw.db");
  fx::exec_sql(o.db_path, "ALTER TABLE lidar_box DROP COLUMN yaw");
  std::string m = error_of(o);
  EXPECT_NE(m.find(o.db_path), std::string::npos) << m;
  EXPECT_NE(m.find("'lidar_box'"), std::string::npos) << m;
  EXPECT_NE(m.find("'yaw'"), std::string::npos) << m;

  o.db_path = copy(db_, "no_track.db");
  fx::exec_sql(o.db_path, "DROP TABLE track");
  m = error_of(o);
  EXPECT_NE(m.find("no table 'track'"), std::string::npos) << m;

  o = options();
  o.map_path = copy(gpkg_, "no_connector_fid.gpkg");
  fx::exec_sql(o.map_path, "ALTER TABLE baseline_paths DROP COLUMN lane_connector_fid");
  m = error_of(o);
  EXPECT_NE(m.find(o.map_path), std::string::npos) << m;
  EXPECT_NE(m.find("'baseline_paths'"), std::string::npos) << m;
  EXPECT_NE(m.find("'lane_connector_fid'"), std::string::npos) << m;
}

TEST_F(NuplanReaderTest, UnknownOrBadTokens) {
  NuplanOptions o = options();
  o.scene_tokens = {"0123456789abcdef"};
  std::string m = error_of(o);
  EXPECT_NE(m.find("0123456789abcdef"), std::string::npos) << m;
  EXPECT_NE(m.find("no scene"), std::string::npos) << m;
  o.scene_tokens = {"not-hex"};
  m = error_of(o);
  EXPECT_NE(m.find("not hex"), std::string::npos) << m;
  o.scene_tokens = {fx::kSceneC};
  m = error_of(o);
  EXPECT_NE(m.find("no lidar_pc rows"), std::string::npos) << m;
}

TEST_F(NuplanReaderTest, MapWithoutProjectionOrWithABadBlob) {
  NuplanOptions o = options();
  o.map_path = copy(gpkg_, "no_proj.gpkg");
  fx::exec_sql(o.map_path, "DELETE FROM meta WHERE key = 'projectedCoordSystem'");
  std::string m = error_of(o);
  EXPECT_NE(m.find("projectedCoordSystem"), std::string::npos) << m;
  EXPECT_NE(m.find(o.map_path), std::string::npos) << m;

  o.map_path = copy(gpkg_, "bad_blob.gpkg");
  // "GP", version 0, flags 1, srs 4326, then a LineString WKB cut short after its type word.
  fx::exec_sql(o.map_path, "UPDATE baseline_paths SET geom = X'47500001E6100000010200000003' WHERE fid = 1");
  m = error_of(o);
  EXPECT_NE(m.find("baseline_paths fid 1"), std::string::npos) << m;
  EXPECT_NE(m.find("truncated"), std::string::npos) << m;

  o.map_path = copy(gpkg_, "bad_crs.gpkg");
  fx::exec_sql(o.map_path, "UPDATE meta SET value = 'EPSG:999999' WHERE key = 'projectedCoordSystem'");
  m = error_of(o);
  EXPECT_NE(m.find("EPSG:999999"), std::string::npos) << m;
}

TEST_F(NuplanReaderTest, BadOptions) {
  NuplanOptions o = options();
  o.dt_s = 0.0;
  EXPECT_NE(error_of(o).find("dt_s"), std::string::npos);
  o = options();
  o.db_path.clear();
  EXPECT_NE(error_of(o).find("db_path"), std::string::npos);
}

}  // namespace
}  // namespace itraj::sources
