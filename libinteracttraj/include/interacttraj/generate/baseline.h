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
//   2. Candidate placements: the lanes whose centreline heading at the projection foot has the
//      row's direction class (codes::direction_of) and that pass within max_snap_distance_m of the
//      target, nearest first, plus the listed left / right neighbours of the two nearest (at most
//      max_candidate_lanes lanes). On each, every slide along the lane by k * slide_step_m
//      (|k| <= slide_steps) whose region, distance bin and direction still equal the codes. When
//      no lane offers one, the lane points inside the row's cell (region x distance bin x
//      direction, scanned every cell_scan_step_m) nearest the target. The ego never moves: it
//      keeps the origin and drives parallel to the lane it is on (within ego_max_lane_distance_m).
//      No lane at all: free placement at the target (or a slide along the class heading 0, pi,
//      +pi/2, -pi/2) with straight motion (recorded in the report).
//   3. Routes: from the placement along Lane::exit_lanes, at least as long as the distance driven;
//      at each fork the preferred successor first (for a turn the one whose heading change from the
//      end of one lane to the end of the next is >= turn_min_heading_change_rad, nearest +-90 deg,
//      until the turn is taken; otherwise the smallest |heading change|); past the graph's end the
//      route goes on straight. Up to max_routes per lane; routes that agree over the distance
//      driven are one.
//   4. Choice: every candidate (placement x route) is simulated and scored; the winner is, first,
//      one whose track Psi's own rules (codes::trajectory_features + classify_trajectory) give
//      the code's type, and among those the lowest cost
//        100 * (steps at which its box overlaps the ego's or an earlier vehicle's, IoU > 0)
//        + interaction cost (per sample k = 0..4: region p_k and distance bin d_k of its offset
//          from the EGO's generated pose at that step, exactly as Psi computes them, against the
//          code: 1 per field that differs + 0.5 per extra region / bin of difference)
//        + 5 (lane change without a neighbour lane) + 0.5 (start box, inflated by the clearance
//          margins, overlapping an earlier start box) + 0.25 (speed fraction off the bin centre)
//        + 0.01 per metre of snap distance (target to start).
//      No candidate of the type: the lowest cost. Candidates are evaluated lazily, cheapest
//      lower bound (the cost without the overlap term) first; per row at most 512 lower bounds
//      per speed pass, 64 simulated tracks and 12 type checks (a turn is checked without the
//      lanes: Psi's turn rule does not read them). The ego is scored on its type and lane
//      distance only.
//   5. Speed: the bin value (bin + speed_bin_fraction) * speed_gap at the sample times 0..4 s and
//      at the last step, joined by a monotone cubic (PCHIP: no overshoot, never negative); kMissing
//      samples are skipped. When the best candidate at the bin centre leaves interaction cost,
//      the fractions speed_bin_fraction -+ speed_fraction_spread are tried too (the speed bins
//      stay the same). A trailing run of kMissing ends the track at its first sample step; an
//      interior kMissing sample is a one-step gap (invalid_missing_tail). Stop: speed 0 at every
//      step, the vehicle stays where it was placed.
//   6. Lane change: a lateral offset from 0 to the signed distance of the left / right neighbour
//      lane (Lane::left_neighbors / right_neighbors, else the nearest parallel lane on that side,
//      else one lane width CodeOptions::lane_width_m) with the quintic profile
//      10u^3 - 15u^4 + 6u^5, u = (t - lane_change_start_s) / lane_change_duration_s.
// State: x, y from the route at the travelled arc length plus the lateral offset; heading from
// central differences of the positions (the route tangent when the vehicle does not move);
// (vx, vy) = speed * (cos heading, sin heading); valid. Box length_m x width_m (4.5 m x 1.9 m,
// a mid-size car). No car following: only the choice among the candidates keeps boxes apart, so
// overlaps remain where every candidate overlaps (SCR shows it). The map code is not used.
// Interaction codes: row i of codes.interactions belongs to vehicle row i; a row without one
// (interactions shorter than vehicles) or kMissing samples add no interaction cost.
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
  double dt_s = 0.1;      ///< time step of the generated scene
  double window_s = 5.0;  ///< T = round(window_s / dt_s) unless num_steps > 0
  int num_steps = 0;      ///< > 0: T directly (the evaluator passes the real scene's T)
  double length_m = 4.5;  ///< box of every generated vehicle (a mid-size car)
  double width_m = 1.9;
  double height_m = 1.5;
  double max_snap_distance_m = 10.0;     ///< target point to a candidate lane's centreline
  double ego_max_lane_distance_m = 3.0;  ///< the ego follows a lane only this close to the origin
  double slide_step_m = 1.5;             ///< placement slides along the lane in these steps ...
  int slide_steps = 8;                   ///< ... up to this many each way
  int max_candidate_lanes = 6;           ///< lanes tried per row (nearest first)
  int max_routes = 8;                    ///< routes tried per lane
  /// Score candidates on the interaction codes (false: type, overlaps, clearance and snap only).
  bool use_interaction_codes = true;
  /// Also try speed_bin_fraction -+ this (clamped to [0.05, 0.95]) when the bin centre leaves
  /// interaction cost; 0: never.
  double speed_fraction_spread = 0.3;
  /// When no slide near the target keeps the bins, lane points this far apart are scanned for
  /// the ones inside the row's cell (region, distance bin, direction).
  double cell_scan_step_m = 1.0;
  double clearance_longitudinal_m = 1.0;  ///< boxes inflated by this (total) along the heading
  double clearance_lateral_m = 0.2;       ///< and this (total) across it for the overlap test
  double speed_bin_fraction = 0.5;        ///< speed = (bin + fraction) * gap; 0.5 = bin centre
  double lane_change_start_s = 1.0;       ///< lateral motion starts here ...
  double lane_change_duration_s = 3.0;    ///< ... and lasts this long (clipped to the window)
  double neighbor_min_offset_m = 1.5;     ///< a neighbour lane lies this far ...
  double neighbor_max_offset_m = 8.0;     ///< ... to this far to the side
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
  /// The start box, inflated by the clearance margins, overlaps an earlier row's start box.
  bool overlaps_at_start = false;
  /// Psi's trajectory-type rules (codes::classify_trajectory) give the generated track the code's
  /// type.
  bool type_reproduced = false;
  bool turn_requested = false;
  bool turn_found = false;  ///< a turn was requested and reproduced
  bool lane_change_requested = false;
  bool neighbor_lane_found = false;   ///< false: offset by one lane width
  double lane_change_offset_m = 0.0;  ///< signed lateral offset (> 0 left)
  double speed_fraction = 0.5;        ///< the speed fraction used (speed_bin_fraction or an alternative)
  /// Interaction samples compared (code and both tracks valid) and, of those, the fields (region
  /// or distance bin) that differ from the code; 0 for the ego and rows without interaction code.
  int interaction_samples = 0;
  int interaction_mismatches = 0;
  /// Steps at which its box overlaps (IoU > 0) the box of the ego or of an earlier row.
  int overlap_steps = 0;
  double cost = 0.0;   ///< the chosen candidate's cost (the score above)
  int candidates = 0;  ///< candidates scored (lower bound) for this row
  std::string note;    ///< why a fallback was taken (empty when none)
};

struct BaselineReport {
  std::vector<BaselineVehicleReport> vehicles;  ///< one per code row
  [[nodiscard]] int num_free() const;
  [[nodiscard]] int num_turns_not_found() const;
  [[nodiscard]] int num_missing_neighbors() const;
  [[nodiscard]] int num_overlapping_starts() const;
  [[nodiscard]] int num_bins_not_preserved() const;
  [[nodiscard]] int num_types_not_reproduced() const;
  /// Rows whose track overlaps an earlier row's at some step.
  [[nodiscard]] int num_overlapping_tracks() const;
  /// Sums of interaction_samples and interaction_mismatches over the rows.
  [[nodiscard]] int num_interaction_samples() const;
  [[nodiscard]] int num_interaction_mismatches() const;
};

/// The baseline scene of the codes on `map` (ego frame). Throws itraj::Error naming the row and
/// field ("V3[0]", "I2[7]") when a vehicle or interaction code is out of the options' ranges, when
/// there is no row, and on invalid options. `report` (optional) receives one entry per row.
[[nodiscard]] scene::Scene generate_baseline(const codes::SceneCodes& codes, const scene::Map& map,
                                             const codes::CodeOptions& code_options,
                                             const BaselineOptions& options = {}, BaselineReport* report = nullptr);

}  // namespace itraj::generate
