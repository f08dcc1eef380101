// The code book: every constant, bin and region of the InteractTraj codes, written once.
//
// The extractor (codes/extractor.h), the text and JSON formats (codes/text_format.h), the
// validator (codes/validate.h), the prompt and the docs (docs/codes.md) all read the numbers
// from here. Defaults are the paper's experimental setup (Sec. 5, "Experimental setup"):
// 15 m distance bins, 6 equal regions of 60 degrees, 2.5 m/s speed bins, 1 s sampling.
//
// Units: metres, seconds, m/s, radians (degrees only in names and docs). Bearings and headings
// are counter-clockwise from the ego's heading (+x of the ego frame).
#pragma once

#include <cstdint>
#include <string>

#include "interacttraj/geometry/vec2.h"

namespace itraj::codes {

// ---- Code shapes (fixed by the prompt's answer format) ---------------------------------------

inline constexpr int kMapCodeLength = 6;                        ///< 'Map': [same, opp, up, down, dist, lane]
inline constexpr int kVehicleCodeLength = 10;                   ///< 'Vn': [region, dist, dir, v0..v5, type]
inline constexpr int kNumSamples = 5;                           ///< interaction samples at 0,1,2,3,4 intervals
inline constexpr int kNumSpeedSamples = 6;                      ///< speeds at 0,1,2,3,4 intervals + last step
inline constexpr int kInteractionCodeLength = 2 * kNumSamples;  ///< [d0..d4, p0..p4]
inline constexpr int kNumDirections = 4;
inline constexpr int kNumTrajectoryTypes = 6;

// ---- Sentinels --------------------------------------------------------------------------------

/// Vehicle code dim 0 of the ego row (the prompt: "-1 if the vehicle is the ego vehicle").
inline constexpr int kEgoRegion = -1;
/// A sample (speed, interaction distance or region) at a step where the vehicle or the ego has
/// no valid state, or that lies past the window's end. Never produced for step 0.
inline constexpr int kMissing = -1;
/// Map code dim 4 when there is no intersection ahead.
inline constexpr int kNoIntersection = -1;
/// Value of every field of a padding row (tensor batches pad to max_vehicles rows).
inline constexpr int kPadding = -1;

// ---- Enumerations (values = the prompt's numbering) -------------------------------------------

/// Vehicle code dim 2, heading relative to the ego's heading at step 0.
enum class Direction : int8_t {
  kParallelSame = 0,       ///< |dh| < 45 deg
  kParallelOpposite = 1,   ///< |dh| > 135 deg
  kPerpendicularUp = 2,    ///< 45 <= dh <= 135 deg: moving towards the ego's left (+y)
  kPerpendicularDown = 3,  ///< -135 <= dh <= -45 deg: moving towards the ego's right (-y)
};

/// Vehicle code dim 9 (the prompt's "action").
enum class TrajectoryType : int8_t {
  kStop = 0,
  kStraight = 1,
  kLeftTurn = 2,
  kRightTurn = 3,
  kLeftLaneChange = 4,
  kRightLaneChange = 5,
};

/// The prompt's spellings: "parallel same", "parallel opposite", "perpendicular up",
/// "perpendicular down".
[[nodiscard]] const char* to_string(Direction d);
/// The prompt's spellings: "stop", "straight", "left-turn", "right-turn", "left-change-lane",
/// "right-change-lane".
[[nodiscard]] const char* to_string(TrajectoryType t);

// ---- Options ------------------------------------------------------------------------------------

/// Every knob of the codes. Plain struct, passed by value; validate() before use (the extractor,
/// parsers and validator call it themselves).
struct CodeOptions {
  // -- Discretisation (the code book proper) --
  double vehicle_distance_gap_m = 15.0;       ///< vehicle code dim 1 bin width
  double interaction_distance_gap_m = 15.0;   ///< interaction d0..d4 bin width (ablation: 10/20)
  double intersection_distance_gap_m = 15.0;  ///< map code dim 4 bin width
  /// Distance bins cover [0, distance_range_m); anything farther falls in the last bin.
  /// Number of bins = ceil(range / gap): 15 m -> 0..3, 10 m -> 0..5, 20 m -> 0..2.
  double distance_range_m = 60.0;
  /// Equal sectors around the ego, numbered clockwise from "front" (ablation: 4/8).
  int num_regions = 6;
  double speed_gap_mps = 2.5;  ///< speed bin width
  /// Speed bins: floor(v / gap) clipped to floor(range / gap) = 8 ("20 m/s is in the range of 8").
  double speed_range_mps = 20.0;
  double sample_interval_s = 1.0;  ///< sample k (k = 0..4) is at step round(k * interval / dt)
  int max_vehicles = 32;           ///< rows of a scene's codes, the ego included
  int max_lane_count = 10;         ///< upper bound of map dims 0-3 and 5 (Psi clips to it)

  // -- Trajectory types (paper appendix "Trajectory Analyzing Module"; docs/codes.md) --
  double stop_max_displacement_m = 1.0;  ///< delta_d: max distance between any two positions
  /// delta_v: max - min of the 1 s displacement speeds. The paper's 0.2 m/s turns cars creeping
  /// in a queue (< 0.5 m in 5 s) into "straight"; at >= stop_max_displacement_m / 1 s the test
  /// adds nothing to the diameter test, which is the default (docs/codes.md).
  double stop_max_speed_change_mps = 1.0;
  double lane_width_m = 3.5;  ///< l_w (the paper gives no number)
  /// 2 * delta_a = 2 * pi/12: |net heading change| at or above this is a turn candidate.
  double turn_min_heading_change_rad = geometry::kPi / 6.0;
  double turn_min_lateral_lane_widths = 0.5;  ///< turn: |lateral| >= 0.5 * l_w
  /// delta_a = pi/12: a lane change keeps |net heading change| below this.
  double lane_change_max_heading_change_rad = geometry::kPi / 12.0;
  double lane_change_min_lateral_lane_widths = 0.5;  ///< lane change: |lateral| >= 0.5 * l_w
  /// Speed from central differences of valid positions instead of the state's velocity (for
  /// generators that do not fill velocities).
  bool speed_from_positions = false;

  // -- Map code geometry (docs/codes.md, "Map code algorithm") --
  double lane_match_max_distance_m = 3.0;  ///< ego-to-centreline distance for its lane
  double lane_match_max_heading_rad = geometry::kPi / 4.0;
  double section_half_width_m = 40.0;   ///< cross-section reach left and right
  double lane_dedupe_m = 1.0;           ///< crossings closer than this are one lane
  double max_lane_gap_m = 6.0;          ///< adjacent lanes of one road are closer
  double max_median_width_m = 25.0;     ///< ego road edge to the first opposite lane
  double junction_link_m = 3.0;         ///< junction lanes this close are one junction
  double arm_touch_m = 5.0;             ///< arm lanes end within this of the junction box
  double corridor_half_width_m = 10.0;  ///< fallback "ahead" corridor |y| bound

  /// Throws itraj::Error naming the first bad field.
  void validate() const;

  [[nodiscard]] int max_vehicle_distance_bin() const;
  [[nodiscard]] int max_interaction_distance_bin() const;
  [[nodiscard]] int max_intersection_distance_bin() const;
  [[nodiscard]] int max_speed_bin() const;
  /// Step of sample k (0 <= k < kNumSamples) on a grid of dt_s.
  [[nodiscard]] int32_t sample_step(int k, double dt_s) const;
};

// ---- Discretisation ---------------------------------------------------------------------------

/// A value within this many bin widths below a bin edge counts as on the edge (so 10 m/s is bin 4
/// even after a rotation turned it into 9.999999999999998 m/s).
inline constexpr double kBinTolerance = 1e-9;

/// Largest bin index for bins of gap_m over [0, range_m): ceil(range/gap) - 1 (at least 0).
[[nodiscard]] int max_distance_bin(double gap_m, double range_m);
/// floor(distance / gap + kBinTolerance) clipped to max_distance_bin(gap, range). Negative or
/// NaN input is bin 0.
[[nodiscard]] int distance_bin(double distance_m, double gap_m, double range_m);
/// floor(speed / gap + kBinTolerance) clipped to options.max_speed_bin(); bin 0 = [0, 2.5) m/s.
[[nodiscard]] int speed_bin(double speed_mps, const CodeOptions& options);

/// Below this distance two positions coincide: the bearing is undefined and the region is 0.
inline constexpr double kCoincidentM = 1e-3;
/// A bearing within this of a region boundary (below it) counts as on the boundary.
inline constexpr double kBoundaryToleranceRad = 1e-9;

/// Region of a bearing (CCW from the ego heading, any range). num_regions equal sectors of width
/// w = 2 pi / n; region 0 ("front") is [-w/2, +w/2); the others follow CLOCKWISE, as the prompt
/// numbers them (6: 0 front, 1 front right, 2 back right, 3 back, 4 back left, 5 front left).
/// Region r covers the bearings [-r*w - w/2, -r*w + w/2) (mod 2 pi): a boundary bearing belongs
/// to the region counter-clockwise of it (30 deg is front-left, -30 deg is front).
[[nodiscard]] int region_of(double bearing_rad, int num_regions);
/// Region of `offset` (ego frame, metres) seen from an ego heading `ego_heading_rad`;
/// 0 when |offset| < kCoincidentM.
[[nodiscard]] int region_of_offset(geometry::Vec2 offset, double ego_heading_rad, int num_regions);
/// Centre bearing of a region: -r * 2 pi / n, wrapped to [-pi, pi).
[[nodiscard]] double region_center_rad(int region, int num_regions);
/// Human name: 6 -> the prompt's names; 4 -> front/right/back/left; 8 -> front, front right,
/// right, back right, back, back left, left, front left; other n -> "sector r".
[[nodiscard]] std::string region_name(int region, int num_regions);

/// Direction class of a heading relative to the ego's (any range; wrapped first).
[[nodiscard]] Direction direction_of(double relative_heading_rad);

}  // namespace itraj::codes
