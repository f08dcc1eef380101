// A synthetic nuPlan log (.db) and map (.gpkg) with the REAL schemas and hand-known contents,
// for the nuPlan reader's tests. The CREATE TABLE statements of the log follow the devkit's
// synthetic-DB generator (nuplan/database/nuplan_db/test/minimal_db_test_utils.py); the map is
// a GeoPackage 1.x file (gpkg_spatial_ref_sys, gpkg_contents, gpkg_geometry_columns) with the
// nuPlan layers the reader uses, geometry stored in EPSG:4326 (x = lon, y = lat) and meta
// projectedCoordSystem = 'epsg:32619' (UTM 19N, Boston), so reading it exercises PROJ.
//
// The log (all tokens 8-byte BLOBs, timestamps Unix microseconds):
//   * 60 lidar_pc rows, frame i at frame_timestamp_us(i) = kT0Us + 50'000 i + jitter, jitter =
//     (i % 3 - 1) * 2'000 us (20 Hz with +-2 ms jitter); inserted in reverse order.
//     Frames 0-39 belong to scene A (2 s), 40-59 to scene B (1 s); scene C has no lidar_pc.
//   * ego_pose per frame (rear axle), with t = frame_time_s(i) (seconds since kT0Us):
//       scene A: (kE0 + 5 t, kN0), quaternion (1, 0, 0, 0) = yaw 0, local v (5, 0), yaw rate 0
//       scene B: (kE0 + 10, kN0 + 5 (t - 2)), yaw = pi/2 + 0.2 (t - 2) as (cos(yaw/2), 0, 0,
//                sin(yaw/2)), local v (5, 0), angular_rate_z 0.2
//   * tracks (category in brackets), boxes at each frame where the track is present:
//       kTrackVehicle [vehicle]:      all 60 frames, (kE0 + 20 + 10 t, kN0 + 3.5), yaw 0.1,
//                                     v (10, 0); track 4.8 x 2.0 x 1.6 (l x w x h)
//       kTrackPedestrian [pedestrian]: frames 0-19, (kE0 + 30, kN0 + 8 - t), yaw -pi/2,
//                                     v (0, -1); track 0.6 x 0.7 x 1.8
//       kTrackBicycle [bicycle]:      frames 40-59, (kE0 + 12, kN0 + 10 + 4 (t - 2)), yaw pi/2,
//                                     v (0, 4); track 1.8 x 0.6 x 1.5
//       kTrackCone [traffic_cone]:    frames 0-39, (kE0 + 15, kN0 - 4), yaw 0, v (0, 0); the
//                                     track's dimensions are NULL, the boxes say 0.4 x 0.4 x 0.8
//   * traffic_light_status at frames 0-39: connector 1 'green' for i < 20, 'red' after;
//     connector 2 'unknown'; connector 99 (not in the map) 'green'.
//
// The map (lon, lat degrees; fids of lanes and connectors deliberately overlap):
//   lane 1: (-71.0530, 42.3500) (-71.0515, 42.3500) (-71.0505, 42.3500)   LE WKB, no envelope
//   lane 2: (-71.0495, 42.3500) (-71.0480, 42.3500) (-71.0470, 42.3500)   LE WKB, envelope
//   lane 3: (-71.0500, 42.3496) (-71.0500, 42.3480)                        BE header+WKB, ISO Z
//   lane 4: (-70.9000, 42.3500) (-70.8990, 42.3500)   about 12 km east: outside every crop
//   connector 1: lane 1 -> 2, (-71.0505, 42.35) (-71.0500, 42.35) (-71.0495, 42.35),
//                intersection_fid 1, speed 11.0
//   connector 2: lane 1 -> 3, MultiLineString [(-71.0505, 42.3500) (-71.0501, 42.3499)],
//                [(-71.0501, 42.3499) (-71.0500, 42.3496)], intersection_fid NULL (but inside
//                the intersection polygon), speed NULL
//   connector 3: lane 2 -> 4, (-71.0470, 42.35) (-71.0460, 42.35), outside, speed 13.4
//   connector 4: lane 3 -> 2, (-71.0497, 42.3504) (-71.0495, 42.3504): its middle is in the
//                notch of the concave intersection polygon (outside it), speed 8.0
//   intersection 1 (MultiPolygon of one concave hexagon): (-71.0506, 42.3494) (-71.0494, 42.3494)
//                (-71.0494, 42.3502) (-71.0498, 42.3502) (-71.0498, 42.3506) (-71.0506, 42.3506)
//   lanes_polygons speed_limit_mps: lane 1 13.4, lane 2 13.4, lane 3 8.9, lane 4 NULL
//   crosswalks (geometry column type GEOMETRY; rings written closed, listed here open):
//     1: Polygon, LE, envelope: exterior (-71.0517, 42.34995) (-71.0515, 42.34995)
//        (-71.0515, 42.35005) (-71.0517, 42.35005), across the ego's path of scene A; one
//        hole (-71.05165, 42.34998) (-71.05155, 42.34998) (-71.05155, 42.35002)
//        (-71.05165, 42.35002)
//     2: MultiPolygon of two: (-71.0502, 42.3490) (-71.0498, 42.3490) (-71.0498, 42.3488)
//        (-71.0502, 42.3488), about 130 m south-east of the ego; and (-70.9005, 42.3502)
//        (-70.9003, 42.3502) (-70.9003, 42.3504) (-70.9005, 42.3504), 12 km east
//     3: Polygon, BE, ISO Z: (-70.8995, 42.3498) (-70.8993, 42.3498) (-70.8993, 42.3502)
//        (-70.8995, 42.3502), 12 km east: outside every crop
//     4: NULL geometry
#pragma once

#include <cstdint>
#include <string>

namespace itraj::test::nuplan {

inline constexpr int64_t kT0Us = 1'630'335'600'000'000;  // 2021-08-30 15:00:00 UTC
inline constexpr int kNumFrames = 60;
inline constexpr int kSceneAFrames = 40;  // frames 0..39; scene B: 40..59
inline constexpr double kE0 = 331000.0;   // UTM 19N easting of the ego's start, metres
inline constexpr double kN0 = 4690676.0;  // UTM 19N northing

inline constexpr const char* kSceneA = "abcdef0123456789";
inline constexpr const char* kSceneB = "abcdef012345678a";
inline constexpr const char* kSceneC = "abcdef012345678b";  // no lidar_pc rows
inline constexpr const char* kTrackVehicle = "c0ffee0000000001";
inline constexpr const char* kTrackPedestrian = "c0ffee0000000002";
inline constexpr const char* kTrackBicycle = "c0ffee0000000003";
inline constexpr const char* kTrackCone = "c0ffee0000000004";

/// Unix microseconds of lidar_pc frame i.
[[nodiscard]] int64_t frame_timestamp_us(int i);
/// (frame_timestamp_us(i) - kT0Us) in seconds.
[[nodiscard]] double frame_time_s(int i);

/// Writes the log described above to `path` (replacing it).
void write_log_db(const std::string& path);
/// Writes the map described above to `path` (replacing it).
void write_map_gpkg(const std::string& path);
/// Runs `sql` (one or more statements) on the SQLite file at `path`; throws std::runtime_error.
void exec_sql(const std::string& path, const std::string& sql);

}  // namespace itraj::test::nuplan
