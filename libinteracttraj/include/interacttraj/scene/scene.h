// The Scene: one traffic situation on a time grid, the value every data source (WOMD, SUMO,
// nuPlan, the generators) fills in the same way and every consumer (codes, metrics, shards,
// renderer) reads.
//
// Units: SI (metres, seconds, m/s, radians). Headings are counter-clockwise from +x, wrapped to
// [-pi, pi). Frame: every position, velocity and heading of a Scene is in ONE Cartesian frame,
// `Scene::frame`:
//   * FrameKind::kSource: the source's own frame (WOMD's arbitrary scene origin, SUMO's net
//     frame, nuPlan's UTM zone), as readers produce it;
//   * FrameKind::kEgoAtWindowStart: the ego's box centre at step 0 of the window is the origin
//     and its heading at step 0 is +x, as windowing (scene/window.h) produces it.
// Agent boxes are centred (WOMD convention; the SUMO reader converts from SUMO's front bumper).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "interacttraj/geometry/vec2.h"

namespace itraj::scene {

using geometry::Vec2;

/// WOMD's Track.ObjectType numbering.
enum class AgentType : int8_t { kUnset = 0, kVehicle = 1, kPedestrian = 2, kCyclist = 3, kOther = 4 };
[[nodiscard]] const char* to_string(AgentType t);

/// One agent at one step. When valid is false every other field is meaningless (and zero).
struct AgentState {
  double x_m = 0.0;          ///< box centre x
  double y_m = 0.0;          ///< box centre y
  double heading_rad = 0.0;  ///< yaw of the box, CCW from +x
  double vx_mps = 0.0;       ///< velocity x
  double vy_mps = 0.0;       ///< velocity y
  bool valid = false;
  [[nodiscard]] Vec2 position() const { return {x_m, y_m}; }
  [[nodiscard]] Vec2 velocity() const { return {vx_mps, vy_mps}; }
  [[nodiscard]] double speed_mps() const { return velocity().norm(); }
  bool operator==(const AgentState& o) const {
    return x_m == o.x_m && y_m == o.y_m && heading_rad == o.heading_rad && vx_mps == o.vx_mps && vy_mps == o.vy_mps &&
           valid == o.valid;
  }
};

/// Are x_m, y_m, heading_rad, vx_mps and vy_mps all finite? (v - v is +0 for a finite v and NaN
/// otherwise, so the sum is 0 exactly when all five are.) Reads the fields whether or not the state
/// is valid.
[[nodiscard]] inline bool all_finite(const AgentState& s) {
  return (s.x_m - s.x_m) + (s.y_m - s.y_m) + (s.heading_rad - s.heading_rad) + (s.vx_mps - s.vx_mps) +
             (s.vy_mps - s.vy_mps) ==
         0.0;
}

/// The name of the first of x_m, y_m, heading_rad, vx_mps, vy_mps that is not finite (its value in
/// *value), or nullptr when all five are. Reads the fields whether or not the state is valid.
[[nodiscard]] const char* first_non_finite_field(const AgentState& s, double* value);

struct Agent {
  int64_t id = 0;    ///< the source's track id (WOMD Track.id, SUMO vehicle index, nuPlan track)
  std::string name;  ///< the source's own name where it has one (SUMO vehicle id, nuPlan token hex)
  AgentType type = AgentType::kUnset;
  double length_m = 0.0;
  double width_m = 0.0;
  double height_m = 0.0;
  std::vector<AgentState> states;  ///< [num_steps]
  [[nodiscard]] bool is_vehicle() const { return type == AgentType::kVehicle; }
  bool operator==(const Agent& o) const {
    return id == o.id && name == o.name && type == o.type && length_m == o.length_m && width_m == o.width_m &&
           height_m == o.height_m && states == o.states;
  }
};

/// WOMD LaneCenter.Type numbering.
enum class LaneType : int8_t { kUndefined = 0, kFreeway = 1, kSurfaceStreet = 2, kBikeLane = 3 };

struct Lane {
  int64_t id = 0;
  LaneType type = LaneType::kUndefined;
  double speed_limit_mps = 0.0;          ///< 0 when unknown
  bool interpolating = false;            ///< WOMD: lane inside an intersection (interpolated)
  bool is_junction_internal = false;     ///< SUMO/nuPlan: lane connector inside a junction
  std::vector<Vec2> centerline;          ///< in travel direction
  std::vector<int64_t> entry_lanes;      ///< ids of lanes that flow into this lane
  std::vector<int64_t> exit_lanes;       ///< ids of lanes this lane flows into
  std::vector<int64_t> left_neighbors;   ///< same-direction neighbours to the left
  std::vector<int64_t> right_neighbors;  ///< same-direction neighbours to the right
};

/// WOMD RoadLine.Type numbering (0 unknown ... 8 passing double yellow).
enum class RoadLineType : int8_t {
  kUnknown = 0,
  kBrokenSingleWhite = 1,
  kSolidSingleWhite = 2,
  kSolidDoubleWhite = 3,
  kBrokenSingleYellow = 4,
  kBrokenDoubleYellow = 5,
  kSolidSingleYellow = 6,
  kSolidDoubleYellow = 7,
  kPassingDoubleYellow = 8
};
struct RoadLine {
  int64_t id = 0;
  RoadLineType type = RoadLineType::kUnknown;
  std::vector<Vec2> polyline;
};

/// WOMD RoadEdge.Type numbering.
enum class RoadEdgeType : int8_t { kUnknown = 0, kBoundary = 1, kMedian = 2 };
struct RoadEdge {
  int64_t id = 0;
  RoadEdgeType type = RoadEdgeType::kUnknown;
  std::vector<Vec2> polyline;
};

/// A closed polygon feature (crosswalk, speed bump, driveway); first point not repeated.
enum class AreaType : int8_t { kCrosswalk = 0, kSpeedBump = 1, kDriveway = 2 };
struct Area {
  int64_t id = 0;
  AreaType type = AreaType::kCrosswalk;
  std::vector<Vec2> polygon;
};

struct StopSign {
  int64_t id = 0;
  std::vector<int64_t> lanes;  ///< lanes it controls
  Vec2 position;
};

/// WOMD TrafficSignalLaneState.State numbering.
enum class SignalState : int8_t {
  kUnknown = 0,
  kArrowStop = 1,
  kArrowCaution = 2,
  kArrowGo = 3,
  kStop = 4,
  kCaution = 5,
  kGo = 6,
  kFlashingStop = 7,
  kFlashingCaution = 8
};
struct SignalLaneState {
  int64_t lane_id = 0;
  SignalState state = SignalState::kUnknown;
  Vec2 stop_point;
};

struct Map {
  std::vector<Lane> lanes;
  std::vector<RoadLine> road_lines;
  std::vector<RoadEdge> road_edges;
  std::vector<Area> areas;
  std::vector<StopSign> stop_signs;
  [[nodiscard]] size_t num_features() const {
    return lanes.size() + road_lines.size() + road_edges.size() + areas.size() + stop_signs.size();
  }
};

/// Ground-truth manoeuvre labels that a simulator knows (SUMO); empty for logged data.
/// Agent fields are indices into Scene::agents; steps are indices into the scene's time grid.
enum class LaneChangeDirection : int8_t { kLeft = 1, kRight = -1 };
struct LaneChangeLabel {
  int32_t agent = 0;
  int32_t step = 0;
  LaneChangeDirection direction = LaneChangeDirection::kLeft;
  std::string reason;  ///< SUMO's reason, e.g. "speedGain", "strategic|urgent"
};
/// SUMO connection `dir`: s straight, l left, r right, t turnaround, L partly left, R partly right.
enum class TurnDirection : int8_t {
  kStraight = 0,
  kLeft = 1,
  kRight = 2,
  kTurnaround = 3,
  kPartlyLeft = 4,
  kPartlyRight = 5
};
struct JunctionPassageLabel {
  int32_t agent = 0;
  int32_t enter_step = 0;  ///< first step on the junction-internal lane
  int32_t exit_step = 0;   ///< last step on it
  TurnDirection direction = TurnDirection::kStraight;
  /// The junction is a node of a roundabout (SUMO <roundabout>): `direction` is then the merge
  /// into or out of the ring, not the vehicle's manoeuvre through the roundabout.
  bool roundabout = false;
};
struct FollowLabel {
  int32_t follower = 0;
  int32_t leader = 0;
  int32_t start_step = 0;  ///< inclusive
  int32_t end_step = 0;    ///< inclusive
};
/// SUMO SSM encounter types collapsed: following, merging, crossing.
enum class ConflictType : int8_t { kFollowing = 1, kMerging = 2, kCrossing = 3, kOther = 0 };
struct ConflictLabel {
  int32_t agent_a = 0;
  int32_t agent_b = 0;
  ConflictType type = ConflictType::kOther;
  int32_t step = 0;          ///< step of the conflict (minimum TTC or the conflict-point entry)
  int32_t first_agent = -1;  ///< which of the two passed the conflict point first; -1 unknown
  double min_ttc_s = -1.0;   ///< -1 when SUMO gave none
  double pet_s = -1.0;       ///< post-encroachment time, -1 when none
};
struct Labels {
  std::vector<LaneChangeLabel> lane_changes;
  std::vector<JunctionPassageLabel> junction_passages;
  std::vector<FollowLabel> follows;
  std::vector<ConflictLabel> conflicts;
  [[nodiscard]] bool empty() const {
    return lane_changes.empty() && junction_passages.empty() && follows.empty() && conflicts.empty();
  }
};

struct Provenance {
  std::string source;          ///< "womd", "sumo", "nuplan", "generated"
  std::string file;            ///< the input file the scene came from
  std::string scenario_id;     ///< WOMD scenario_id, nuPlan scene token, SUMO run id
  int64_t record_offset = -1;  ///< byte offset of the source record, -1 when not applicable
  int32_t window_start = 0;    ///< step of the source scenario that is step 0 here
};

enum class FrameKind : int8_t { kSource = 0, kEgoAtWindowStart = 1 };

struct Scene {
  double dt_s = 0.1;
  int32_t num_steps = 0;             ///< T
  std::vector<double> timestamps_s;  ///< [T] source timestamps (may be empty)
  std::vector<Agent> agents;
  int32_t ego_index = 0;                     ///< index into agents
  int32_t current_time_index = 0;            ///< WOMD's "now" step; 0 for windows
  std::vector<int32_t> tracks_to_predict;    ///< indices into agents
  std::vector<int64_t> objects_of_interest;  ///< agent ids
  Map map;
  std::vector<std::vector<SignalLaneState>> signals;  ///< [T][lanes with a signal]
  Labels labels;
  FrameKind frame = FrameKind::kSource;
  Provenance provenance;

  [[nodiscard]] const Agent& ego() const { return agents.at(static_cast<size_t>(ego_index)); }
  [[nodiscard]] int num_vehicles() const;
};

// Exact field-by-field equality (used by the shard round-trip tests).
bool operator==(const Lane& a, const Lane& b);
bool operator==(const RoadLine& a, const RoadLine& b);
bool operator==(const RoadEdge& a, const RoadEdge& b);
bool operator==(const Area& a, const Area& b);
bool operator==(const StopSign& a, const StopSign& b);
bool operator==(const SignalLaneState& a, const SignalLaneState& b);
bool operator==(const Map& a, const Map& b);
bool operator==(const LaneChangeLabel& a, const LaneChangeLabel& b);
bool operator==(const JunctionPassageLabel& a, const JunctionPassageLabel& b);
bool operator==(const FollowLabel& a, const FollowLabel& b);
bool operator==(const ConflictLabel& a, const ConflictLabel& b);
bool operator==(const Labels& a, const Labels& b);
bool operator==(const Provenance& a, const Provenance& b);
bool operator==(const Scene& a, const Scene& b);

/// Throws itraj::Error naming the first inconsistency (state count != num_steps, ego index out of
/// range, non-finite value in a valid state, ...). `where` prefixes the message (e.g. a file name).
void validate(const Scene& scene, const std::string& where);

}  // namespace itraj::scene
