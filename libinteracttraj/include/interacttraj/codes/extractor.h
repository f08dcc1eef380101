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

/// How Psi finds the lanes near a point (lane matching, projections, the map code's
/// cross-section and junction arms). kIndexed, the default: a uniform grid of lanes and per-lane
/// boxes of 16-segment chunks, so a lookup examines the few lanes and segments near the point.
/// kScan: every lane and every segment, as Psi did before the index; kept for the benchmark
/// (bench_codes_metrics) and for the tests that check that both give the same codes, bit for bit.
enum class LaneSearch : int8_t { kIndexed = 0, kScan = 1 };

/// What the trajectory-type rule looked at, for one agent (valid steps only).
struct TrajectoryFeatures {
  int valid_steps = 0;
  int32_t first_step = -1;     ///< first valid step, -1 when none
  int32_t last_step = -1;      ///< last valid step
  double diameter_m = 0.0;     ///< max distance between any two valid positions
  double min_speed_mps = 0.0;  ///< over the valid steps (the speeds the speed bins use)
  double max_speed_mps = 0.0;
  /// max - min of the displacement speeds |s(t + I) - s(t)| / I over every pair of valid steps
  /// one sample interval I apart (the stop rule's speed test; logged per-step velocities of
  /// parked cars jitter by tenths of a m/s). max_speed - min_speed when no such pair exists.
  double stop_speed_range_mps = 0.0;
  double longitudinal_m = 0.0;  ///< (s_last - s_first) . h_first
  double lateral_m = 0.0;       ///< cross(h_first, s_last - s_first): > 0 to the left
  /// Lateral offset of s_last measured across the mean heading h_first + heading_change / 2: the
  /// net displacement of a constant-curvature path that follows a curved road has none.
  double lateral_bisector_m = 0.0;
  double heading_change_rad = 0.0;  ///< sum of wrapped step-to-step yaw differences (unwrapped)
  // ---- Lane evidence (docs/codes.md, "Trajectory types"); with a map only ----
  /// Sideways motion relative to the lanes: the signed offset (> 0 left) of the last valid
  /// position from the agent's route lane (the lane matched to its first valid state, followed
  /// through exit links; at a fork of exits that leave together, the one it follows), minus the
  /// starting offset. Removes road curvature and ramp geometry. NaN without a map or when no lane
  /// matches the first valid state (lane_match_max_distance_m, lane_match_max_heading_rad).
  double lane_lateral_m = std::numeric_limits<double>::quiet_NaN();
  /// The same offset change at the start, middle and end of the last sample interval (valid steps
  /// only): their smallest magnitude with their common sign (0 when the sign changes). NaN with
  /// lane_lateral_m.
  double lane_lateral_held_m = std::numeric_limits<double>::quiet_NaN();
  /// How much the route lanes' direction varies where that offset is held (max - min at the
  /// start, middle and end of the last sample interval, on 5 m chords). NaN with lane_lateral_m.
  double route_bend_rad = std::numeric_limits<double>::quiet_NaN();
  int64_t start_lane_id = -1;  ///< the lane matched to the first valid state, -1 none
  int64_t route_lane_id = -1;  ///< the route's lane at the last valid state
  int64_t end_lane_id = -1;    ///< the lane matched to the last valid state on its own, -1 none
  /// The map has lanes but the agent is off them: no lane matches its first valid state, or none
  /// matches its last and that is more than 1.5 lane widths from its route lane (a lot, a
  /// driveway). Nearer, the agent is on a lane the map lacks (or cropped away), or on the
  /// extension of a lane that leaves the map: not "off".
  bool off_lanes = false;
  /// A change of lane in the lane graph: the end lane is another lane beside the route lane (not
  /// on the route, not linked to its lane by exits; within lane_change_max_heading_change_rad of
  /// its direction there), nearer to the last position than the route lane and at least
  /// lane_change_min_lateral_lane_widths lane widths from it there.
  bool lane_graph_change = false;
  /// When the track ends on a junction lane (flagged, or crossing another lane) and |heading
  /// change| >= lane_change_max_heading_change_rad: the turn (> 0 left) from the first valid
  /// heading to the direction in which the junction movement it is on leaves the junction. NaN
  /// otherwise.
  double junction_turn_rad = std::numeric_limits<double>::quiet_NaN();
};

/// Features of one agent's valid states (uses options.sample_interval_s and
/// options.speed_from_positions); the lane evidence only when a map (same frame) is given.
[[nodiscard]] TrajectoryFeatures trajectory_features(const scene::Agent& agent, double dt_s, const CodeOptions& options,
                                                     const scene::Map* map = nullptr);

/// The trajectory type of the features (rules, order and reasons in docs/codes.md):
///   1. stop:   diameter <= stop_max_displacement_m, stop_speed_range <= stop_max_speed_change_mps
///              and max speed < speed_gap_mps (i.e. every speed bin is 0);
///   2. fewer than 2 valid steps and not a stop: straight;
///   3. turn:   |heading change| >= turn_min_heading_change_rad (2 delta_a) and lateral_m of the
///              same sign with |lateral_m| >= turn_min_lateral_lane_widths * lane_width_m (left
///              when the heading change is > 0);
///   4. turn inside a junction: junction_turn_rad not NaN, |junction_turn_rad| >= 2 delta_a and
///              the heading change (>= delta_a, by the feature's definition) of its sign;
///   5. |heading change| >= 2 delta_a otherwise: straight;
///   6. lane change (bound b = lane_change_min_lateral_lane_widths * lane_width_m, left > 0):
///      on lanes (lane_lateral_m not NaN, not off_lanes): lane_graph_change and |lane_lateral_m|
///              >= b, or |lane_lateral_held_m| >= b along lanes that do not bend (route_bend_rad
///              < 5 deg);
///      off lanes (off_lanes): |heading change| < delta_a, lateral_m and lateral_bisector_m of
///              the same sign and the smaller magnitude in [b, 1.5 lane widths];
///      without a map: the same without the upper bound;
///   7. straight otherwise.
[[nodiscard]] TrajectoryType classify_trajectory(const TrajectoryFeatures& f, const CodeOptions& options);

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
  geometry::Vec2 intersection_center;       ///< bounding-box centre of its junction lanes
  std::vector<int64_t> intersection_lanes;  ///< its junction lanes
  int perpendicular_up = 0;
  int perpendicular_down = 0;
};

/// The map code of a scene whose ego sits at the origin heading +x at step 0 (a window).
/// Throws itraj::Error when it does not. `analysis` (optional) receives the evidence.
[[nodiscard]] MapCode extract_map_code(const scene::Scene& window, const CodeOptions& options,
                                       MapAnalysis* analysis = nullptr);
/// The same with an explicit lane search (the same map code either way).
[[nodiscard]] MapCode extract_map_code(const scene::Scene& window, const CodeOptions& options, MapAnalysis* analysis,
                                       LaneSearch search);

/// Psi with its evidence: the codes, which agent each row is, and the trajectory features.
struct ExtractedCodes {
  SceneCodes codes;
  std::vector<int32_t> agent_indices;        ///< [N] row -> index into Scene::agents
  std::vector<TrajectoryFeatures> features;  ///< [N] in row order
  MapAnalysis map;
};

/// Psi. Throws itraj::Error (naming the scenario) on invalid options, an out-of-range ego index,
/// an ego that is not valid at step 0, or a non-finite value that Psi would read: a NaN/inf
/// x, y, heading, vx or vy in a valid state of the ego or of a row vehicle (any step), or of
/// another vehicle valid at step 0 (step 0, which ranks the rows), naming the agent index, step
/// and field; or a non-finite lane centreline point, naming the lane. Invalid states
/// (valid == false) are never read and may hold anything.
[[nodiscard]] ExtractedCodes extract_codes_detailed(const scene::Scene& scene, const CodeOptions& options = {});
/// The same with an explicit lane search (the same codes and evidence either way).
[[nodiscard]] ExtractedCodes extract_codes_detailed(const scene::Scene& scene, const CodeOptions& options,
                                                    LaneSearch search);
[[nodiscard]] SceneCodes extract_codes(const scene::Scene& scene, const CodeOptions& options = {});

}  // namespace itraj::codes
