// The codes-only baseline generator: no learning, only the codes and the lane graph. It is the
// floor every learned model must beat, and it exercises the whole evaluation path (docs/baseline.md
// has every rule and the reasons).
//
// Input: SceneCodes (codes/codes.h; the map code is not used because the real map is given) and a
// Map in the ego frame of the window (origin = the ego's box centre at step 0, +x = its heading).
// Output: a window Scene (FrameKind::kEgoAtWindowStart, dt_s, T steps) with one vehicle per code
// row, in row order (agent i = row i; agent 0 is the ego, at the origin heading +x at step 0).
//
// Per row (ego first, then the others in row order):
//   1. Target point: bearing = the centre of the row's region (codes::region_center_rad), range =
//      the centre of its distance bin ((bin + 0.5) * gap). The ego's target is the origin.
//   2. Placements: the lanes whose centreline heading at the projection foot has the row's
//      direction class (codes::direction_of) and that pass within max_snap_distance_m of the
//      target, nearest first. On each, the foot or a slide along the lane by +-k * slide_step_m
//      (k <= slide_steps): the first position whose region, distance bin and direction still equal
//      the codes and whose box (inflated by the clearance margins) does not overlap a box placed
//      before. When no such lane position exists near the target, the lane points inside the row's
//      cell (region x distance bin x direction, scanned every cell_scan_step_m) nearest the target.
//      The ego never moves: it keeps the origin and drives parallel to the lane it is on (within
//      ego_max_lane_distance_m). No lane at all: free placement at the target with the direction
//      class's centre heading (0, pi, +pi/2, -pi/2) and straight motion (recorded in the report).
//   3. Routes: from the placement along Lane::exit_lanes, at least as long as the distance driven;
//      at each fork the preferred successor first (for a turn the one whose heading change from the
//      end of one lane to the end of the next is >= turn_min_heading_change_rad, nearest +-90 deg,
//      until the turn is taken; otherwise the smallest |heading change|); past the graph's end the
//      route goes on straight. Up to 8 routes per placement and 6 placements are tried in order;
//      the first whose trajectory Psi's own rules (codes::trajectory_features +
//      classify_trajectory) classify as the code's type wins (a lane change must also have found
//      its neighbour lane), else the first of that type, else the very first.
//   4. Speed: the bin value (bin + speed_bin_fraction) * speed_gap at the sample times 0..4 s and
//      at the last step, joined by a monotone cubic (PCHIP: no overshoot, never negative); kMissing
//      samples are skipped. A trailing run of kMissing ends the track at its first sample step; an
//      interior kMissing sample is a one-step gap (invalid_missing_tail). Stop: speed 0 at every
//      step, the vehicle stays where it was placed.
//   5. Lane change: a lateral offset from 0 to the signed distance of the left / right neighbour
//      lane (Lane::left_neighbors / right_neighbors, else the nearest parallel lane on that side,
//      else one lane width CodeOptions::lane_width_m) with the quintic profile
//      10u^3 - 15u^4 + 6u^5, u = (t - lane_change_start_s) / lane_change_duration_s.
// State: x, y from the route at the travelled arc length plus the lateral offset; heading from
// central differences of the positions (the route tangent when the vehicle does not move);
// (vx, vy) = speed * (cos heading, sin heading); valid. Box length_m x width_m (4.5 m x 1.9 m,
// a mid-size car). The baseline has no car following: vehicles on one lane at different speeds
// may run into each other (SCR shows it). The interaction codes and the map code are not used.
// Deterministic: the same input gives the same output bit for bit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"
#include "interacttraj/scene/scene.h"

namespace itraj::generate {

struct BaselineOptions {
  double dt_s = 0.1;          ///< time step of the generated scene
  double window_s = 5.0;      ///< T = round(window_s / dt_s) unless num_steps > 0
  int num_steps = 0;          ///< > 0: T directly (the evaluator passes the real scene's T)
  double length_m = 4.5;      ///< box of every generated vehicle (a mid-size car)
  double width_m = 1.9;
  double height_m = 1.5;
  double max_snap_distance_m = 10.0;     ///< target point to a candidate lane's centreline
  double ego_max_lane_distance_m = 3.0;  ///< the ego follows a lane only this close to the origin
  double slide_step_m = 3.0;             ///< placement slides along the lane in these steps ...
  int slide_steps = 4;                   ///< ... up to this many each way
  /// When no slide near the target keeps the bins, lane points this far apart are scanned for
  /// the ones inside the row's cell (region, distance bin, direction).
  double cell_scan_step_m = 1.0;
  double clearance_longitudinal_m = 1.0; ///< boxes inflated by this (total) along the heading
  double clearance_lateral_m = 0.2;      ///< and this (total) across it for the overlap test
  double speed_bin_fraction = 0.5;       ///< speed = (bin + fraction) * gap; 0.5 = bin centre
  double lane_change_start_s = 1.0;      ///< lateral motion starts here ...
  double lane_change_duration_s = 3.0;   ///< ... and lasts this long (clipped to the window)
  double neighbor_min_offset_m = 1.5;    ///< a neighbour lane lies this far ...
  double neighbor_max_offset_m = 8.0;    ///< ... to this far to the side
  /// A row whose speed samples end in kMissing (the real vehicle left the window) becomes invalid
  /// from the first sample step of that run on; an interior kMissing sample makes that one step
  /// invalid (speeds are interpolated over it). false: valid everywhere.
  bool invalid_missing_tail = true;

  /// Throws itraj::Error naming the first bad field.
  void validate() const;
  /// T for this options (num_steps or round(window_s / dt_s)).
  [[nodiscard]] int32_t steps() const;
};

enum class Placement : int8_t {
  kLane = 0,  ///< snapped onto (or, for the ego, driving parallel to) a lane
  kFree = 1,  ///< no lane fits: target point, class heading, straight motion
};
[[nodiscard]] const char* to_string(Placement p);

/// What the baseline did with one code row.
struct BaselineVehicleReport {
  int row = 0;
  Placement placement = Placement::kFree;
  int64_t lane_id = -1;          ///< the lane it was placed on, -1 for free placement
  double snap_distance_m = 0.0;  ///< target point to the placed position
  bool bins_preserved = true;    ///< the placed position has the code's region and distance bin
  bool overlaps_at_start = false;///< no clear position was found; placed overlapping another box
  /// Psi's trajectory-type rules (codes::classify_trajectory) give the generated track the code's
  /// type.
  bool type_reproduced = false;
  bool turn_requested = false;
  bool turn_found = false;       ///< a turn was requested and reproduced
  bool lane_change_requested = false;
  bool neighbor_lane_found = false;  ///< false: offset by one lane width
  double lane_change_offset_m = 0.0; ///< signed lateral offset (> 0 left)
  std::string note;              ///< why a fallback was taken (empty when none)
};

struct BaselineReport {
  std::vector<BaselineVehicleReport> vehicles;  ///< one per code row
  [[nodiscard]] int num_free() const;
  [[nodiscard]] int num_turns_not_found() const;
  [[nodiscard]] int num_missing_neighbors() const;
  [[nodiscard]] int num_overlapping_starts() const;
  [[nodiscard]] int num_bins_not_preserved() const;
  [[nodiscard]] int num_types_not_reproduced() const;
};

/// The baseline scene of the codes on `map` (ego frame). Throws itraj::Error naming the row and
/// field ("V3[0]") when a vehicle code is out of the options' ranges, when there is no row, and on
/// invalid options. `report` (optional) receives one entry per row.
[[nodiscard]] scene::Scene generate_baseline(const codes::SceneCodes& codes, const scene::Map& map,
                                             const codes::CodeOptions& code_options,
                                             const BaselineOptions& options = {},
                                             BaselineReport* report = nullptr);

}  // namespace itraj::generate
