// nuPlan reader: a log database (SQLite .db) plus the location's map (GeoPackage .gpkg) to
// scene::Scene, one Scene per row of the log's `scene` table.
//
// Frame: FrameKind::kSource = the log's UTM zone (metres), the frame of ego_pose and lidar_box,
// which is the map's meta 'projectedCoordSystem'. Map layers are reprojected into it with PROJ
// from the CRS of each layer (gpkg_geometry_columns.srs_id).
//
// What a converted Scene holds (docs/data-format.md, "nuPlan conversion rules"):
//   * time grid: dt_s = options.dt_s (0.1 s). Step k is the instant t0 + k·dt, t0 = the scene's
//     first lidar_pc timestamp; num_steps = floor((t_last - t0) / dt) + 1. Step k takes the
//     lidar_pc (about 20 Hz) NEAREST to its instant, if that one is less than dt/2 away; else
//     every agent is invalid at step k. Values of the chosen lidar_pc are used as they are (no
//     interpolation). timestamps_s[k] = the instant t0 + k·dt in Unix seconds.
//   * agents[0] = the ego (ego_index 0, id 0, name "ego", kVehicle, the Chrysler Pacifica's
//     5.176 x 2.297 x 1.777 m) from the ego_pose of each chosen lidar_pc: heading = yaw of the
//     quaternion, position moved from the rear axle to the box centre (1.461 m forward) unless
//     options.ego_pose_is_rear_axle is false, velocity = the local (vx, vy) rotated into the
//     global frame plus the rear-axle-to-centre term yaw_rate x offset.
//   * agents[1..] = one per lidar_box track seen at a chosen lidar_pc, ordered by first step
//     seen, then track token; id = 1, 2, ...; name = the track token in lower-case hex; type
//     from category.name (vehicle -> kVehicle, pedestrian -> kPedestrian, bicycle -> kCyclist,
//     anything else -> kOther); length/width/height from `track` (from the first box when the
//     track's are missing); states: box centre x/y, yaw, vx/vy as stored in lidar_box.
//   * map: lanes from the GeoPackage 'baseline_paths' layer (options.map_path), cropped to the
//     lanes whose centreline passes through the bounding box of the ego's path grown by
//     options.map_margin_m. A lane (lanes_polygons) keeps its fid as id; a lane connector gets
//     kNuplanConnectorIdOffset + its fid, is_junction_internal = true, and interpolating = true
//     when it lies in an intersection (lane_connectors.intersection_fid set, or the middle of
//     its centreline inside an 'intersections' polygon). entry/exit links from lane_connectors
//     (a connector goes from exit_lane_fid to entry_lane_fid); links to lanes not in the
//     scene's map are dropped. speed_limit_mps from the layers (0 when NULL); type
//     kSurfaceStreet. scene::Map has no intersection polygon type: intersections are carried
//     only by the connectors' interpolating flag. Crosswalks: each Polygon (MultiPolygon
//     member) of the optional 'crosswalks' layer is an Area kCrosswalk, id = its fid, polygon
//     = the exterior ring without the closing point (holes dropped); a scene keeps those with a
//     point in the same crop box.
//   * signals: when the log has traffic_light_status, num_steps lists; list k holds the status
//     of each lane connector at step k's lidar_pc (green -> kGo, yellow -> kCaution, red ->
//     kStop, else kUnknown), stop_point = the connector's first centreline point; connectors
//     not in the scene's map are left out.
//   * current_time_index 0, no tracks_to_predict; provenance: source "nuplan", file =
//     options.db_path, scenario_id = the scene token in lower-case hex.
// The result passes scene::validate().
//
// Tokens are 8-byte BLOBs; they are compared as bytes and printed as lower-case hex. Both files
// are opened read-only (SQLITE_OPEN_READONLY): no index is created. lidar_box and
// traffic_light_status are read by lidar_pc_token lookups when the file has an index on that
// column, otherwise in one sequential pass for all requested scenes.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "interacttraj/scene/scene.h"

namespace itraj::sources {

/// Added to a lane connector's fid to make its scene::Lane id (lanes keep their fid): lane and
/// connector fids are numbered independently in a nuPlan map and may coincide.
inline constexpr int64_t kNuplanConnectorIdOffset = 1'000'000'000;

/// The nuPlan ego vehicle (Chrysler Pacifica) as the devkit's get_pacifica_parameters() gives it.
inline constexpr double kPacificaLengthM = 5.176;  ///< front_length 4.049 + rear_length 1.127
inline constexpr double kPacificaWidthM = 2.297;
inline constexpr double kPacificaHeightM = 1.777;
inline constexpr double kPacificaRearAxleToCenterM = 1.461;  ///< length / 2 - rear_length

struct NuplanOptions {
  std::string db_path;   ///< the log, e.g. 2021.07.16.20.45.29_veh-35_01095_01486.db
  std::string map_path;  ///< maps/<location>/<version>/map.gpkg; empty: scenes without a map
  /// Scene tokens to read, hex (either case), in the order wanted; empty: every scene of the
  /// log that has lidar_pc rows, in order of its first lidar_pc timestamp.
  std::vector<std::string> scene_tokens;
  double dt_s = 0.1;                   ///< step of the output grid, seconds (> 0)
  double map_margin_m = 150.0;         ///< crop margin around the ego's path; < 0 keeps the whole map
  bool ego_pose_is_rear_axle = true;   ///< the devkit's convention (see above)
  bool include_static_objects = true;  ///< false drops every category but vehicle/pedestrian/bicycle
  /// Throws itraj::Error naming the bad option.
  void validate() const;
};

/// One row of the log's `scene` table.
struct NuplanSceneInfo {
  std::string token;         ///< lower-case hex
  std::string name;          ///< scene.name
  int64_t num_lidar_pc = 0;  ///< lidar_pc rows of the scene
  int64_t start_us = 0;      ///< first lidar_pc timestamp, Unix microseconds (0 when none)
  int64_t end_us = 0;        ///< last lidar_pc timestamp
};

/// The scenes of a log, in order of their first lidar_pc timestamp (scenes without lidar_pc
/// last). Throws itraj::Error for a missing file, a file that is not SQLite or lacks the schema.
[[nodiscard]] std::vector<NuplanSceneInfo> list_nuplan_scenes(const std::string& db_path);

/// Converts the requested scenes (see the header comment). Throws itraj::Error, naming the file
/// and what was expected, for a missing file, a file that is not SQLite, a missing table or
/// column, a token that is not hex or names no scene, a requested scene without lidar_pc rows,
/// a map whose meta lacks 'projectedCoordSystem' or whose CRS PROJ cannot use, and malformed
/// geometry blobs.
[[nodiscard]] std::vector<scene::Scene> read_nuplan(const NuplanOptions& options);

/// Like read_nuplan, but hands each scene to `sink` as soon as it is converted (in the same
/// order) instead of keeping them all: with an index on lidar_box(lidar_pc_token) only one
/// scene's boxes are in memory at a time.
void for_each_nuplan_scene(const NuplanOptions& options, const std::function<void(scene::Scene&&)>& sink);

/// The whole lane graph of a nuPlan map in its projected frame (meta 'projectedCoordSystem'),
/// built as described above, without cropping. Lanes are ordered by id (lanes, then connectors).
[[nodiscard]] scene::Map read_nuplan_map(const std::string& gpkg_path);

}  // namespace itraj::sources
