// What the parser reads out of a description (internal to the text module): the vehicles, what
// each does and where it is, the interactions between them and the road. Everything is optional
// or "unknown": the planner (planner.h) fills in what the text leaves open.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace itraj::text::detail {

/// Index of the ego in Description::entities (always present, perhaps never mentioned).
inline constexpr int kEgo = 0;

/// Placement of a vehicle relative to a reference vehicle (normally the ego).
enum class Rel { kNone, kAhead, kBehind, kLeft, kRight, kFrontLeft, kFrontRight, kBackLeft, kBackRight, kBeside };
/// Heading relative to the ego. Crossing from the left = moving towards the ego's right.
enum class Heading { kUnknown, kSame, kOpposite, kCrossing, kCrossFromLeft, kCrossFromRight };
enum class Maneuver {
  kUnknown,
  kStationary,
  kStraight,
  kTurnLeft,
  kTurnRight,
  kTurnAny,
  kChangeLeft,
  kChangeRight,
  kChangeAny
};
enum class Trend { kUnknown, kConstant, kSlowDown, kSpeedUp, kStopping, kSuddenBrake, kStopAndGo, kFromRest };
enum class SpeedClass { kUnknown, kSlow, kFast, kVerySlow, kHighway, kModerate };
enum class Interaction { kOvertake, kFollow, kMerge, kCutIn, kYield, kRearEnd, kCross };

[[nodiscard]] const char* to_string(Rel r);
[[nodiscard]] const char* to_string(Maneuver m);
[[nodiscard]] const char* to_string(Interaction k);

/// Entity::lane_offset of "the leftmost / rightmost lane" (far outside any road the planner
/// builds; it replaces them by the outermost lane on that side).
inline constexpr int kOutermostLeftLane = 99;
inline constexpr int kOutermostRightLane = -99;
[[nodiscard]] inline bool is_outermost_lane(int lane_offset) {
  return lane_offset == kOutermostLeftLane || lane_offset == kOutermostRightLane;
}

struct Entity {
  std::string label;                    ///< how the text named it: "the ego", "a slow truck", "car 2 of 'three cars'"
  std::string noun;                     ///< "car", "truck", ...; "" for the unnamed ego
  std::vector<std::string> adjectives;  ///< descriptive words, for coreference ("red")
  int number = 0;                       ///< "vehicle 3" / "V3" -> 3
  int group = -1;                       ///< entities made from one plural mention share a group id
  int group_rank = 0;                   ///< 0, 1, 2, ... within its group

  // Placement (relative to `ref`, an entity index).
  Rel rel = Rel::kNone;
  int ref = kEgo;
  /// Where it ends up ("... and ends up in front of it"), relative to end_ref; kNone when the
  /// text does not say. Interactions (an overtake) decide the end; this is not a start placement.
  Rel end_rel = Rel::kNone;
  int end_ref = kEgo;
  std::optional<double> distance_m;
  bool close = false, far = false;
  /// Same-direction vehicles: lanes to the left (+) / right (-) of the ego's lane, or
  /// kOutermostLeftLane / kOutermostRightLane ("in the leftmost lane"), which the planner
  /// resolves once it knows the road. The ego: unused (see Description::ego_lane*).
  std::optional<int> lane_offset;
  bool beside_unknown_side = false;  ///< "in the adjacent lane"
  bool opposite_lane = false;        ///< "in the oncoming lane"

  Heading heading = Heading::kUnknown;
  std::optional<double> compass_rad;  ///< "northbound": CCW from east
  int side_from = 0;                  ///< "from the left" = +1, "from the right" = -1
  int signal_side = 0;  ///< "signals left": +1 / -1, the side of a turn or lane change the text leaves open

  Maneuver maneuver = Maneuver::kUnknown;
  Trend trend = Trend::kUnknown;
  SpeedClass speed_class = SpeedClass::kUnknown;
  std::optional<double> speed_mps;                             ///< initial speed
  std::optional<double> final_speed_mps;                       ///< "slows down to 20 km/h"
  int faster_than = -1, slower_than = -1, same_speed_as = -1;  ///< entity indices
  std::optional<double> speed_delta_mps;                       ///< "10 km/h faster than X": by how much (else 3-5 m/s)
  double speed_factor = 1;                                     ///< "twice our speed": same_speed_as's speed times this
  /// "a car in lane 3", "moves into lane 2": the lane by its number (from the right, or from the left), read
  /// against the ego's numbered lane once the text is read; the target is where a lane change ends.
  std::optional<int> lane_number, target_lane_number;
  bool lane_number_from_left = false, target_lane_from_left = false;
  std::string lane_number_phrase;
  bool moves = false;               ///< a motion verb was used (so not a parked vehicle)
  bool proceeds_after = false;      ///< "waits ..., then goes"
  bool returns_to_lane = false;     ///< "... and returns to its lane" / "cuts back in"
  bool at_intersection = false;     ///< its action happens at the intersection
  int side_hint = 0;                ///< "one on each side": +1 left / -1 right for this member of a group
  bool in_group_with_ego = false;   ///< "four cars, including ours"
  int ramp_side = 0;                ///< on a ramp on that side ("on the on-ramp on the right": -1)
  bool on_ramp = false;             ///< on a ramp whose side the text has not given (yet)
  bool copies_lane_change = false;  ///< "follows us into the new lane": the followed vehicle's lane change too
};

struct InteractionMention {
  Interaction kind;
  int actor = kEgo;
  int other = -1;          ///< -1: none named (the planner picks, normally the ego)
  int side = 0;            ///< +1 left / -1 right when the text says ("overtakes on the left")
  bool behind = false;     ///< "merges behind"
  bool onto_road = false;  ///< "joins the motorway": from a ramp (its side: the actor's, else the scene's, else right)
  int move_dir = 0;        ///< "merges right": +1 left / -1 right, the direction of the actor's move when stated
  bool no_agent = false;   ///< a passive with no "by X": the partner the planner picks acts on `actor`
  std::string phrase;
};

struct MapRequest {
  std::optional<int> same_lanes, opposite_lanes, up_lanes, down_lanes, cross_lanes;
  bool one_way = false, two_way = false, highway = false, straight_road = false;
  bool motorway = false;  ///< "motorway", "freeway": "an N-lane motorway" is N lanes in the ego's direction
  bool intersection = false, no_intersection = false;
  int arms = 0;                                   ///< 3 / 4 when stated
  std::optional<double> intersection_distance_m;  ///< "an intersection 30 m ahead"
  std::optional<int> ego_lane;                    ///< from the right, from 1
  std::optional<int> ego_lane_from_left;          ///< "the second lane from the left"
  std::string ego_lane_word;                      ///< "leftmost", "rightmost", "middle"
  bool jam = false;
  std::optional<int> total_vehicles;  ///< "a scene with four vehicles"
  bool no_other_vehicles = false;     ///< "there are no other vehicles"
  int queue_position = 0;             ///< "we are the fourth car in the queue"
  int queue_length = 0;               ///< "second in a line of three cars": the queue's vehicles, the ego included
  bool queue_in_text = false;         ///< the parser made the queue's vehicles (entities the text can name)
  int ramp_side = 0;                  ///< "joining from a slip road on the left": +1 / -1
  bool ego_red_light = false;         ///< "our light is red"
  bool ego_lane_side_stated = false;  ///< "we're in the left lane": at least two lanes
  int ego_exit_ramp_side = 0;  ///< the ego leaves onto an off-ramp on the left (+1) / right (-1): the ramp is a lane
  bool ego_at_line = false;    ///< "first in line", "at the stop line": the ego waits right at the junction
};

struct Description {
  std::vector<Entity> entities;  ///< [0] is the ego
  std::vector<InteractionMention> interactions;
  MapRequest map;
  bool ego_named = false;  ///< the text names the ego ("the ego", "we", "vehicle 1", ...)
  std::vector<std::string> not_understood;
  std::vector<std::string> notes;
  std::vector<std::string> corrected;  ///< misspelt words read as known ones ("'vehicel' read as 'vehicle'")
};

/// Reads a description. Never throws on odd text: what it cannot read goes to not_understood.
[[nodiscard]] Description parse_description(const std::string& text);

}  // namespace itraj::text::detail
