// SUMO road network reader: a .net.xml (plain or .gz, streamed with expat) to scene::Map plus
// what the FCD reader and the labels need (lane names, connection directions, signal programs).
//
// Frame: SUMO's net frame (metres, +x east, +y north), i.e. the coordinates written in the file;
// `net_offset` is SUMO's <location netOffset>, which SUMO ADDED to the original coordinates
// (original = net - net_offset). Nothing is shifted here.
//
// Conversion rules (docs/data-format.md, "SUMO conversion rules" / "Network"):
//   * lanes: every <lane> of every <edge> except pedestrian-only lanes (allow="pedestrian") and
//     the lanes of function="crossing" / "walkingarea" edges. Lane::id = its index in
//     Map::lanes. centerline = the lane's `shape`. speed_limit_mps = `speed`.
//     type: kBikeLane when the lane allows only bicycles; kFreeway when the edge type names a
//     motorway / trunk (OSM "highway.motorway", "highway.motorway_link", "highway.trunk", ...),
//     or, for an edge without a type, when speed >= 80 km/h (22.2 m/s); else kSurfaceStreet.
//     function="internal" lanes (junction-internal connectors ":J_k_i") get
//     is_junction_internal = true and interpolating = true (WOMD's intersection marker).
//   * lane graph: for <connection from to fromLane toLane [via]>: from-lane -> via, and via ->
//     to-lane when no connection leaves the via lane; without via: from-lane -> to-lane. Both
//     exit_lanes of the upstream and entry_lanes of the downstream lane are filled, each list
//     without duplicates, in file order. Internal connections (from an internal edge) chain the
//     split internal lanes of one turn.
//   * neighbours (normal edges only, right-hand traffic): lane index i+1 of the same edge is the
//     left neighbour of lane i, i-1 its right neighbour.
//   * road edges: per normal edge, the right boundary of lane 0 (its centreline offset right by
//     width/2) is a RoadEdge kBoundary; the left boundary of the leftmost lane is a RoadLine
//     kSolidDoubleYellow when the reverse edge (to -> from) exists (the centre line of a two-way
//     road; written once per pair), else a RoadEdge kBoundary. Between neighbouring lanes of
//     an edge: RoadLine kBrokenSingleWhite.
//   * crossings (function="crossing" edges): their lane shape buffered by width/2 becomes an
//     Area kCrosswalk.
//   * traffic lights: every connection with `tl` and `linkIndex` becomes a SignalLink on its via
//     lane (the lane inside the junction that the signal governs; the from-lane when there is no
//     via), with the stop point at the start of that lane. <tlLogic> programs are kept (the first
//     program of each id); signal_states_at() evaluates static ones.
//   * roundabouts: every <roundabout nodes="..." edges="..."> (netconvert writes one per ring it
//     built or guessed) marks its junctions and ring edges; lane_on_roundabout flags the internal
//     lanes of those junctions and the lanes of the ring edges. SUMO's connection `dir` there
//     describes the merge into or out of the ring ('r' at every entry and exit of a
//     counter-clockwise ring), not the manoeuvre a vehicle makes through the roundabout.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "interacttraj/scene/scene.h"

namespace itraj::sources {

/// A connection's SUMO `dir`: 's', 'l', 'r', 't', 'L', 'R' (and 'i' invalid); 0 when unknown.
[[nodiscard]] bool to_turn_direction(char dir, scene::TurnDirection* out);

/// One signalised link: the lane it governs and where its state comes from.
struct SumoSignalLink {
  int64_t lane_id = 0;     ///< scene lane id (the via lane, else the from-lane)
  std::string tls;         ///< tlLogic id
  int link_index = 0;      ///< index into the program's state strings
  scene::Vec2 stop_point;  ///< first point of that lane (the stop line), net frame
};

/// One <tlLogic> program.
struct SumoTlsProgram {
  std::string id, type, program_id;  ///< type: "static", "actuated", "delay_based", ...
  double offset_s = 0.0;
  std::vector<double> durations_s;  ///< per phase
  std::vector<std::string> states;  ///< per phase, one char per link index
  [[nodiscard]] double cycle_s() const;
  /// The state string at simulation time t (static programs): cycle position
  /// p = (t - offset) mod cycle, phase k with start_k <= p < start_k + duration_k. Checked
  /// against SUMO's SaveTLSStates output (docs/data-format.md, "SUMO conversion rules").
  [[nodiscard]] const std::string& state_at(double t_s) const;
};

/// A SUMO link-state character as WOMD's signal state: G/g -> kGo, y/Y/u -> kCaution,
/// r -> kStop, s -> kFlashingStop, o -> kFlashingCaution, O (off) and others -> kUnknown.
[[nodiscard]] scene::SignalState signal_state_of(char sumo_state);

struct SumoNet {
  std::string path;            ///< the file it was read from
  scene::Map map;              ///< lanes, road edges, road lines, crosswalks (net frame)
  scene::Vec2 net_offset;      ///< <location netOffset> (0,0 when absent)
  std::string proj_parameter;  ///< <location projParameter> ("!" = none)
  /// SUMO lane id -> Lane::id; -1 for lanes that exist in the net but are not converted
  /// (pedestrian-only, crossings, walking areas).
  std::unordered_map<std::string, int64_t> lane_ids;
  std::vector<std::string> lane_names;     ///< [lanes] Lane::id -> SUMO lane id
  std::vector<std::string> lane_junction;  ///< [lanes] junction id of internal lanes, "" else
  std::vector<double> lane_widths_m;       ///< [lanes] SUMO `width` (default 3.2)
  /// [lanes] the `dir` of the connection whose via is this internal lane (0 when none).
  std::vector<char> lane_dir;
  /// (from lane, to lane) -> dir of the connection (the to-lane is the one after the via lane).
  std::map<std::pair<int64_t, int64_t>, char> connection_dirs;
  std::vector<SumoSignalLink> signal_links;
  std::vector<SumoTlsProgram> tls_programs;
  std::set<std::string> roundabout_nodes;  ///< junction ids of every <roundabout>
  std::set<std::string> roundabout_edges;  ///< ring edge ids of every <roundabout>
  /// [lanes] 1 for an internal lane of a roundabout junction or a lane of a ring edge, else 0.
  std::vector<uint8_t> lane_on_roundabout;
  int num_skipped_lanes = 0;  ///< lanes present but not converted (see above)

  /// Lane::id of a SUMO lane name, or -2 when the net has no such lane (-1: present, skipped).
  [[nodiscard]] int64_t lane_id(const std::string& sumo_lane) const;
  [[nodiscard]] const SumoTlsProgram* program(const std::string& tls_id) const;
};

/// Reads a .net.xml or .net.xml.gz. Throws itraj::Error naming file:line:column and element for
/// a missing file, malformed XML, a missing attribute, an unparsable shape or number, a
/// connection naming an edge or lane that is not in the file, a file without <net>.
[[nodiscard]] SumoNet read_sumo_net(const std::string& path);

/// Signal states of every SignalLink at time t from the static programs (others are skipped),
/// in signal_links order. Returns false (out untouched) when the net has no signal links or no
/// static program covers them.
bool signal_states_at(const SumoNet& net, double t_s, std::vector<scene::SignalLaneState>* out);

}  // namespace itraj::sources
