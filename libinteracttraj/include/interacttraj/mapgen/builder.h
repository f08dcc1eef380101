// Maps from a map code: a procedural road whose map code (Psi, codes::extract_map_code) is the
// code it was built from (docs/maps.md has the geometry, a sketch and the valid code set).
//
// Frame: the one the codes assume (FrameKind::kEgoAtWindowStart): the ego at the origin heading
// +x, on the centreline of lane `code.ego_lane` (counted from the right, from 1). Units: metres,
// m/s, radians. Right-hand traffic: the opposite lanes lie to the ego's left (+y); on the crossing
// road the "up" lanes (flowing +y) lie east of its centre line and the "down" lanes west of it.
//
//   * no intersection (code.intersection_distance == -1): a straight road along x with
//     `same_direction_lanes` eastbound and `opposite_lanes` westbound lanes;
//   * an intersection: the same road meets a crossing road (`perpendicular_up_lanes` northbound,
//     `perpendicular_down_lanes` southbound) at a junction whose centre (the bounding-box centre
//     of its junction-internal lanes, as Psi measures it) lies on the x axis ahead at the centre of
//     the requested distance bin. BuildOptions::junction picks a four-way crossing or one of three
//     three-way (T) junctions.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"
#include "interacttraj/scene/scene.h"

namespace itraj::mapgen {

/// The shape of the junction when the code asks for an intersection.
enum class JunctionShape : int8_t {
  kFourWay = 0,   ///< the crossing road on both sides of the ego road; the ego road continues
  kTeeLeft = 1,   ///< three-way: the crossing road only on the ego's left (+y); the ego road continues
  kTeeRight = 2,  ///< three-way: the crossing road only on the ego's right (-y); the ego road continues
  kTeeEnd = 3,    ///< three-way: the ego road ends at the crossing road (the ego must turn)
};
/// "four-way", "tee-left", "tee-right", "tee-end".
[[nodiscard]] const char* to_string(JunctionShape s);
/// Inverse of to_string; throws itraj::Error listing the valid names.
[[nodiscard]] JunctionShape junction_shape_from_string(const std::string& s);

/// Knobs of the builder. The lane width is CodeOptions::lane_width_m (the one Psi assumes).
struct BuildOptions {
  JunctionShape junction = JunctionShape::kFourWay;
  double back_length_m = 80.0;        ///< ego road behind the ego (x from -back_length_m)
  double ahead_length_m = 120.0;      ///< straight road: ahead of the ego; junction: beyond its box
  double arm_length_m = 80.0;         ///< crossing-road arms, from the junction box outwards
  double junction_margin_m = 4.0;     ///< box edge to the outermost lane edge (the kerb radius)
  double point_spacing_m = 2.0;       ///< spacing of the points of every polyline
  double speed_limit_mps = 13.4;      ///< road lanes and straight connectors (30 mph)
  double turn_speed_limit_mps = 6.7;  ///< turning connectors (15 mph)
  scene::LaneType lane_type = scene::LaneType::kSurfaceStreet;
  bool crosswalks = true;  ///< a crosswalk across every arm, just outside the box
  double crosswalk_width_m = 3.0;
  /// Distance (m, along +x) from the ego to the junction centre; NaN = the centre of the
  /// requested bin. It must fall in the requested bin.
  double intersection_distance_m = std::numeric_limits<double>::quiet_NaN();
  /// Throws itraj::Error naming the first bad field.
  void validate() const;
};

/// A built map and where things are in it (all in the frame above).
struct BuiltMap {
  scene::Map map;
  codes::MapCode code;                           ///< the request
  int64_t ego_lane_id = -1;                      ///< lane under the ego at the origin (an approach lane, or
                                                 ///< a junction connector when the junction reaches it)
  std::vector<int64_t> same_direction_lane_ids;  ///< ego road at the ego, right to left
  bool has_intersection = false;
  geometry::Vec2 intersection_center;  ///< bounding-box centre of the junction-internal lanes
  double junction_entry_x_m = 0.0;     ///< x where the ego's approach lanes end (box west edge)
};

/// Why `code` cannot be built (with these options) so that Psi returns it; empty when it can.
/// The rules (docs/maps.md, "Valid codes"): 1 <= same <= max_lane_count; 0 <= opposite, up, down
/// <= max_lane_count; 1 <= ego_lane <= same; intersection_distance in {-1, 0..max bin}; -1 needs
/// up = down = 0 and a bin needs up + down >= 1; every lane of the ego road within
/// section_half_width_m of the ego; lane_dedupe_m < lane_width_m <= max_lane_gap_m; kTeeEnd needs
/// its approach to reach 2 m past the ego (a wide crossing road does not fit bin 0). Invalid
/// options (CodeOptions / BuildOptions::validate) throw itraj::Error instead.
[[nodiscard]] std::string why_not_buildable(const codes::MapCode& code, const codes::CodeOptions& options,
                                            const BuildOptions& b = {});

/// The map of `code`. Throws itraj::Error (with why_not_buildable's reason) when it cannot be
/// built. Deterministic: the same inputs give the same map.
///
/// Lane ids (docs/maps.md): road lanes G + i with i the lane's index from the right in its travel
/// direction (1-based) and G = 100 ego direction before the junction (the whole road when there
/// is none), 200 ego direction after it, 300 opposite direction before it (east arm), 400
/// opposite direction after it (west arm; the whole road when there is no junction), 500 / 600
/// up lanes before / after, 700 / 800 down lanes before / after; junction connectors 1000, 1001,
/// ...; road lines 5000.., road edges 6000.., crosswalks 7000...
[[nodiscard]] BuiltMap build_map_detailed(const codes::MapCode& code, const codes::CodeOptions& options,
                                          const BuildOptions& b = {});
[[nodiscard]] scene::Map build_map(const codes::MapCode& code, const codes::CodeOptions& options,
                                   const BuildOptions& b = {});

/// A window Scene holding `map` and one ego vehicle (4.5 m x 2.0 m) standing at the origin
/// heading +x, valid at every step: what Psi and the renderer take. FrameKind::kEgoAtWindowStart,
/// provenance.source "generated".
[[nodiscard]] scene::Scene map_scene(scene::Map map, int32_t num_steps = 50, double dt_s = 0.1);

}  // namespace itraj::mapgen
