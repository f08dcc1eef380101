// The planner: rules of the prompt, defaults from the seed, interaction templates, and the
// kinematic sketch (docs/interpreter.md, "Rules" and "Defaults").
//
// Steps (Planner::run), one file each (planner_<phase>.cc):
//   1. vehicles: the parsed entities, plus those a count asks for ("four vehicles", a jam);
//   2. interactions: the missing partner of each is the ego (or a vehicle added for it);
//   3. directions: oncoming, crossing (from the left = moving to the ego's right), compass;
//   4. roles: each interaction sets the placements and manoeuvres its template needs, unless the
//      text set them (overtake, follow, merge, cut in, yield, rear-end, cross);
//   5. the road: lanes on each side of the ego from the placements and lane changes, one-way or
//      two-way, the intersection and the ego's lane; rules that the text breaks are repaired with
//      a note (a lane change off the road is dropped, a turn adds an intersection, ...);
//   6. speeds and positions: the ego first, then every other vehicle by its template, so that
//      the interaction really happens within the window (an overtaker passes, a rear-ender
//      closes the gap, a yielding vehicle stops before the crossing one passes);
//   7. the sketch (sketch.h), whose discretisation gives the codes.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "description.h"
#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/validate.h"
#include "interacttraj/geometry/vec2.h"
#include "interacttraj/text/interpreter.h"
#include "planner.h"
#include "sketch.h"

namespace itraj::text::detail {

using codes::Direction;
using codes::TrajectoryType;
using geometry::kPi;
using geometry::Vec2;

/// Deterministic uniform numbers from a seed (std::uniform_*_distribution is not portable
/// across standard libraries; the raw mt19937_64 sequence is).
class Rng {
 public:
  explicit Rng(uint64_t seed) : g_(seed ^ 0x9e3779b97f4a7c15ULL) {}
  double uniform(double a, double b) { return a + (b - a) * (static_cast<double>(g_() >> 11) * 0x1.0p-53); }
  int integer(int a, int b) {
    const int n = b - a + 1;
    return a + std::min(static_cast<int>(uniform(0, 1) * n), n - 1);
  }
  bool chance(double p) { return uniform(0, 1) < p; }

 private:
  std::mt19937_64 g_;
};

/// One vehicle as the planner builds it: the parsed entity and what the phases decide for it.
struct PlannedVehicle {
  Entity e;
  Direction dir = Direction::kParallelSame;
  int lane = 0;         ///< same direction: lanes left (+) of the ego's lane; others: lane index from 1
  int side = 1;         ///< crossing: +1 comes from the ego's left (moves -y), -1 from the right
  double x = 0, y = 0;  ///< start position
  bool placed = false;
  bool speeds_done = false;
  SpeedKnots v{};
  std::vector<LaneChange> lcs;
  int turn = 0;
  bool accelerating_lc = false;  ///< overtaking / cutting in: no slow-down for the lane change
  bool jam = false;
  bool added = false;  ///< not in the text
  std::string role;    ///< template that placed it
};

inline bool is_turn(Maneuver m) {
  return m == Maneuver::kTurnLeft || m == Maneuver::kTurnRight || m == Maneuver::kTurnAny;
}
inline bool is_change(Maneuver m) {
  return m == Maneuver::kChangeLeft || m == Maneuver::kChangeRight || m == Maneuver::kChangeAny;
}
inline int change_dir(Maneuver m) { return m == Maneuver::kChangeLeft ? 1 : m == Maneuver::kChangeRight ? -1 : 0; }
inline bool rel_left(Rel r) { return r == Rel::kLeft || r == Rel::kFrontLeft || r == Rel::kBackLeft; }
inline bool rel_right(Rel r) { return r == Rel::kRight || r == Rel::kFrontRight || r == Rel::kBackRight; }
inline bool rel_back(Rel r) { return r == Rel::kBehind || r == Rel::kBackLeft || r == Rel::kBackRight; }

/// The road the phases agree on (phase 5 decides it; later phases read it).
struct RoadLayout {
  int same_lanes = 1;        ///< lanes in the ego's direction
  int opposite_lanes = 0;    ///< oncoming lanes (0: one-way)
  int cross_up_lanes = 0;    ///< lanes of the crossing road moving +y (from the ego's right)
  int cross_down_lanes = 0;  ///< lanes of the crossing road moving -y (from the ego's left)
  int ego_lane = 1;          ///< the ego's lane, counted from the right (1 = rightmost)
  bool has_intersection = false;
  double intersection_x_m = -1;  ///< intersection centre [m ahead], < 0 while undecided
  bool intersection_x_explicit = false;
};

/// What the phases share: the inputs, the vehicles as planned so far, the road, the notes.
struct PlanningState {
  PlanningState(const Description& d, const codes::CodeOptions& o, const InterpretOptions& io)
      : text(d),
        options(o),
        interpret(io),
        rng(io.seed),
        knot_times(detail::knot_times(o, io.window_s)),
        lane_width_m(o.lane_width_m) {
    last_sample_s = knot_times[codes::kNumSamples - 1];
    if (last_sample_s <= 0) last_sample_s = 4.0;
  }

  const Description& text;
  const codes::CodeOptions& options;
  const InterpretOptions& interpret;
  Rng rng;
  SpeedKnots knot_times;  ///< times of the speed samples
  double lane_width_m;
  double last_sample_s = 4.0;            ///< time of the last interaction sample
  std::vector<PlannedVehicle> vehicles;  ///< [0] the ego
  std::vector<InteractionMention> interactions;
  std::vector<std::string> notes;
  RoadLayout road;
  std::vector<codes::Violation> impossible;  ///< requests a rule forbids (repaired; see notes)
};

/// The phases, in run() order, as member functions over one PlanningState.
class Planner {
 public:
  Planner(const Description& d, const codes::CodeOptions& o, const InterpretOptions& io) : st_(d, o, io) {}

  Plan run();

 private:
  PlanningState st_;

  void note(const std::string& s) { st_.notes.push_back(s); }
  /// An impossible request: the text asks for something a rule of the prompt forbids. The codes
  /// repair it (the note says how) and the rule is reported (Plan::impossible).
  void impossible(const std::string& where, const std::string& rule, const std::string& message);
  PlannedVehicle& ego() { return st_.vehicles[0]; }
  const std::string& label(int i) const { return st_.vehicles[static_cast<size_t>(i)].e.label; }

  // ---- 1. Vehicles ----------------------------------------------------------------------------

  void vehicles();

  int add_vehicle(const std::string& lab);

  // ---- 2. Interactions -------------------------------------------------------------------------

  void interactions();

  // ---- 3. Directions ----------------------------------------------------------------------------

  void directions();

  // ---- 4. Roles -----------------------------------------------------------------------------------

  void set_rel(Entity& e, Rel r, int ref);
  void set_man(Entity& e, Maneuver m);
  void set_trend(Entity& e, Trend t);

  void roles();

  // ---- 5. The road ------------------------------------------------------------------------------

  void road();

  // Reference order: a vehicle placed relative to another comes after it.
  std::vector<int> dependency_order() const;

  // ---- 6. Speeds and positions ------------------------------------------------------------------

  double clip_speed(double v) const { return std::clamp(v, 0.0, st_.options.speed_range_mps); }

  double context_speed(const Entity& e);

  /// The speed profile implied by a vehicle's own words (trend, manoeuvre, numbers).
  SpeedKnots own_profile(PlannedVehicle& v, double v0);

  double base_speed(PlannedVehicle& v);

  double travelled(const SpeedKnots& s, double t) const { return path_length(s, st_.knot_times, t); }

  void profile(int i);

  double x_of_rel(const Entity& e, Rel r, int lane, double dist_default);

  double default_gap(const Entity& e);

  int stack_rank(int i) const;

  double lane_y(int lane) const { return lane * st_.lane_width_m; }
  double opposite_y(int k) const { return (st_.road.same_lanes - st_.road.ego_lane + k) * st_.lane_width_m; }
  double up_x(int k) const { return st_.road.intersection_x_m + (k - 0.5) * st_.lane_width_m; }
  double down_x(int k) const { return st_.road.intersection_x_m - (k - 0.5) * st_.lane_width_m; }

  void speeds_and_positions();

  // Where the intersection is when the ego's actions fix it; the ego's slow-down for it.
  void ego_intersection();

  void place(int i);

  /// Moves a vehicle placed by default along its lane until it is 7 m clear of every vehicle
  /// placed before it (two vehicles never start on top of each other).
  void keep_clear(int i, double direction);

  void jam_slot(int i);

  // A vehicle on the crossing road: it passes the ego's road at t_pass, or (waits) stops before it.
  void crossing(int i, bool waits);

  bool apply_actor_template(int i, const InteractionMention& im);

  bool apply_other_template(int i, const InteractionMention& im);

  void manoeuvres(int i);

  // ---- 7. Build ---------------------------------------------------------------------------------

  /// Rows: the ego first; "vehicle k" / "Vk" in row k where it can be; the others in the order
  /// the text introduced them.
  std::vector<size_t> row_order() const;

  Plan build();
};

}  // namespace itraj::text::detail
