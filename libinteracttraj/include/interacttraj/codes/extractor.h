// Psi: the codes of a window, computed from its trajectories and its lane graph
// (paper Eq. 8 and appendix "Trajectory Analyzing Module"; docs/codes.md has every rule).
//
// Input: a Scene, normally a window in FrameKind::kEgoAtWindowStart (scene/window.h). Any frame
// works: everything is measured relative to the ego's pose at step 0 (the scene is moved into
// that frame first when the ego is not already at the origin heading +x), so translating or
// rotating a whole scene never changes its codes. The ego is scene.ego_index and must be valid at
// step 0. The number of steps T and dt come from the scene (nothing assumes T = 50).
//
// Rows: the ego first, then every other agent of type kVehicle that is valid at step 0, nearest
// to the ego at step 0 first (ties: lower agent index first), at most options.max_vehicles rows
// in all. Pedestrians, cyclists and vehicles not valid at step 0 get no row.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"
#include "interacttraj/scene/scene.h"

namespace itraj::codes {

/// What the trajectory-type rule looked at, for one agent (valid steps only).
struct TrajectoryFeatures {
  int valid_steps = 0;
  int32_t first_step = -1;          ///< first valid step, -1 when none
  int32_t last_step = -1;           ///< last valid step
  double diameter_m = 0.0;          ///< max distance between any two valid positions
  double min_speed_mps = 0.0;       ///< over the valid steps (the speeds the speed bins use)
  double max_speed_mps = 0.0;
  /// max - min of the displacement speeds |s(t + I) - s(t)| / I over every pair of valid steps
  /// one sample interval I apart (the stop rule's speed test; logged per-step velocities of
  /// parked cars jitter by tenths of a m/s). max_speed - min_speed when no such pair exists.
  double stop_speed_range_mps = 0.0;
  double longitudinal_m = 0.0;      ///< (s_last - s_first) . h_first
  double lateral_m = 0.0;           ///< cross(h_first, s_last - s_first): > 0 to the left
  /// Lateral offset of s_last measured across the mean heading h_first + heading_change / 2: the
  /// net displacement of a constant-curvature path that follows a curved road has none.
  double lateral_bisector_m = 0.0;
  double heading_change_rad = 0.0;  ///< sum of wrapped step-to-step yaw differences (unwrapped)
  /// Sideways motion relative to the lanes: the signed offset (> 0 left) of the last valid
  /// position from the lane the agent started on, followed through exit links, minus the
  /// starting offset. Removes road curvature and ramp geometry. NaN without a map or when no lane
  /// matches the first valid state (lane_match_max_distance_m, lane_match_max_heading_rad).
  double lane_lateral_m = std::numeric_limits<double>::quiet_NaN();
};

/// Features of one agent's valid states (uses options.sample_interval_s and
/// options.speed_from_positions); lane_lateral_m only when a map (same frame) is given.
[[nodiscard]] TrajectoryFeatures trajectory_features(const scene::Agent& agent, double dt_s,
                                                     const CodeOptions& options,
                                                     const scene::Map* map = nullptr);

/// The trajectory type of the features (rules, order and reasons in docs/codes.md):
///   1. stop:   diameter <= stop_max_displacement_m, stop_speed_range <= stop_max_speed_change_mps
///              and max speed < speed_gap_mps (i.e. every speed bin is 0);
///   2. fewer than 2 valid steps and not a stop: straight;
///   3. turn:   |heading change| >= turn_min_heading_change_rad (2 delta_a) and lateral_m of the
///              same sign with |lateral_m| >= turn_min_lateral_lane_widths * lane_width_m (left
///              when the heading change is > 0); otherwise straight;
///   4. lane change, with a lane route (lane_lateral_m not NaN):
///              |lane_lateral_m| >= lane_change_min_lateral_lane_widths * lane_width_m (left > 0);
///      without one: |heading change| < lane_change_max_heading_change_rad (delta_a), lateral_m
///              and lateral_bisector_m of the same sign and the smaller magnitude >= that bound;
///   5. straight otherwise.
[[nodiscard]] TrajectoryType classify_trajectory(const TrajectoryFeatures& f,
                                                 const CodeOptions& options);

/// Evidence behind the map code (ego frame of step 0).
struct MapAnalysis {
  int64_t ego_lane_id = -1;        ///< lane matched to the ego at step 0; -1 when none
  bool ego_in_junction = false;    ///< the matched lane is a junction lane (flagged or crossing)
  int64_t reference_lane_id = -1;  ///< lane the cross-section was taken on; -1: the ego's pose
  geometry::Vec2 section_origin;   ///< where the cross-section crosses the reference lane
  double section_heading_rad = 0.0;
  std::vector<int64_t> same_direction_lanes;  ///< the ego road, right to left (-1: the ego itself)
  std::vector<int64_t> opposite_lanes;        ///< nearest to the ego road first
  bool has_intersection = false;
  geometry::Vec2 intersection_center;         ///< bounding-box centre of its junction lanes
  std::vector<int64_t> intersection_lanes;    ///< its junction lanes
  int perpendicular_up = 0;
  int perpendicular_down = 0;
};

/// The map code of a scene whose ego sits at the origin heading +x at step 0 (a window).
/// Throws itraj::Error when it does not. `analysis` (optional) receives the evidence.
[[nodiscard]] MapCode extract_map_code(const scene::Scene& window, const CodeOptions& options,
                                       MapAnalysis* analysis = nullptr);

/// Psi with its evidence: the codes, which agent each row is, and the trajectory features.
struct ExtractedCodes {
  SceneCodes codes;
  std::vector<int32_t> agent_indices;       ///< [N] row -> index into Scene::agents
  std::vector<TrajectoryFeatures> features; ///< [N] in row order
  MapAnalysis map;
};

/// Psi. Throws itraj::Error (naming the scenario) on invalid options, an out-of-range ego index,
/// an ego that is not valid at step 0, or a non-finite value that Psi would read: a NaN/inf
/// x, y, heading, vx or vy in a valid state of the ego or of a row vehicle (any step), or of
/// another vehicle valid at step 0 (step 0, which ranks the rows), naming the agent index, step
/// and field; or a non-finite lane centreline point, naming the lane. Invalid states
/// (valid == false) are never read and may hold anything.
[[nodiscard]] ExtractedCodes extract_codes_detailed(const scene::Scene& scene,
                                                    const CodeOptions& options = {});
[[nodiscard]] SceneCodes extract_codes(const scene::Scene& scene, const CodeOptions& options = {});

}  // namespace itraj::codes
