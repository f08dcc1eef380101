// The planner: rules of the prompt, defaults from the seed, interaction templates, and the
// kinematic sketch (docs/interpreter.md, "Rules" and "Defaults").
//
// Steps (Planner::run):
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
#include "planner.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "interacttraj/core/error.h"

namespace itraj::text::detail {

namespace {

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

struct V {
  Entity e;
  Direction dir = Direction::kParallelSame;
  int lane = 0;          ///< same direction: lanes left (+) of the ego's lane; others: lane index from 1
  int side = 1;          ///< crossing: +1 comes from the ego's left (moves -y), -1 from the right
  double x = 0, y = 0;   ///< start position
  bool placed = false;
  bool speeds_done = false;
  SpeedKnots v{};
  std::vector<LaneChange> lcs;
  int turn = 0;
  bool accelerating_lc = false;  ///< overtaking / cutting in: no slow-down for the lane change
  bool jam = false;
  bool added = false;            ///< not in the text
  std::string role;              ///< template that placed it
};

bool is_turn(Maneuver m) { return m == Maneuver::kTurnLeft || m == Maneuver::kTurnRight || m == Maneuver::kTurnAny; }
bool is_change(Maneuver m) { return m == Maneuver::kChangeLeft || m == Maneuver::kChangeRight || m == Maneuver::kChangeAny; }
int change_dir(Maneuver m) { return m == Maneuver::kChangeLeft ? 1 : m == Maneuver::kChangeRight ? -1 : 0; }
bool rel_left(Rel r) { return r == Rel::kLeft || r == Rel::kFrontLeft || r == Rel::kBackLeft; }
bool rel_right(Rel r) { return r == Rel::kRight || r == Rel::kFrontRight || r == Rel::kBackRight; }
bool rel_back(Rel r) { return r == Rel::kBehind || r == Rel::kBackLeft || r == Rel::kBackRight; }

class Planner {
 public:
  Planner(const Description& d, const codes::CodeOptions& o, const InterpretOptions& io)
      : d_(d), o_(o), io_(io), rng_(io.seed), times_(knot_times(o, io.window_s)), lw_(o.lane_width_m) {
    t4_ = times_[codes::kNumSamples - 1];
    if (t4_ <= 0) t4_ = 4.0;
  }

  Plan run() {
    vehicles();
    interactions();
    directions();
    roles();
    road();
    speeds_and_positions();
    return build();
  }

 private:
  const Description& d_;
  const codes::CodeOptions& o_;
  const InterpretOptions& io_;
  Rng rng_;
  SpeedKnots times_;
  double lw_;
  double t4_ = 4.0;
  std::vector<V> vs_;
  std::vector<InteractionMention> ints_;
  std::vector<std::string> notes_;
  // The road.
  int S_ = 1, O_ = 0, up_ = 0, down_ = 0, L_ = 1;
  bool has_int_ = false;
  double x_int_ = -1;  // intersection centre [m ahead], < 0 while undecided
  bool x_int_explicit_ = false;

  void note(const std::string& s) { notes_.push_back(s); }
  /// An impossible request: the text asks for something a rule of the prompt forbids. The codes
  /// repair it (the note says how) and the rule is reported (Plan::impossible).
  void impossible(const std::string& where, const std::string& rule, const std::string& message) {
    impossible_.push_back({where, rule, message});
  }
  std::vector<codes::Violation> impossible_;
  V& ego() { return vs_[0]; }
  const std::string& label(int i) const { return vs_[static_cast<size_t>(i)].e.label; }

  // ---- 1. Vehicles ----------------------------------------------------------------------------

  void vehicles() {
    for (const Entity& e : d_.entities) {
      V v;
      v.e = e;
      vs_.push_back(v);
    }
    const int cap = o_.max_vehicles;
    const MapRequest& m = d_.map;
    int n = static_cast<int>(vs_.size());
    if (m.total_vehicles && *m.total_vehicles > n) {
      const int add = std::min(*m.total_vehicles, cap) - n;
      for (int k = 0; k < add; ++k) add_vehicle("vehicle (added: the text asks for " + std::to_string(*m.total_vehicles) + " vehicles)");
      note(format("the text asks for %d vehicles in all (the ego included); added %d unplaced ones", *m.total_vehicles, add));
    } else if (m.total_vehicles && *m.total_vehicles < n) {
      note(format("the text says %d vehicles but describes %d; kept all %d", *m.total_vehicles, n, n));
    }
    if (m.queue_position > 1) {
      // "we are the fourth car in the queue": three vehicles ahead of the ego in its lane.
      for (int k = 1; k < m.queue_position && static_cast<int>(vs_.size()) < cap; ++k) {
        const int j = add_vehicle(format("vehicle %d of the queue ahead of the ego (added)", k));
        Entity& e = vs_[static_cast<size_t>(j)].e;
        e.rel = Rel::kAhead;
        e.ref = kEgo;
        e.lane_offset = 0;
        e.group = 1000;
        e.group_rank = k - 1;
        if (d_.entities[kEgo].maneuver == Maneuver::kStationary) e.maneuver = Maneuver::kStationary;
      }
      note(format("the ego is car %d of a queue: added %d ahead of it", m.queue_position, m.queue_position - 1));
    }
    if (m.jam) {
      int others = static_cast<int>(vs_.size()) - 1;
      if (others < 3 && !m.total_vehicles) {
        const int want = rng_.integer(4, 6);
        for (int k = others; k < want; ++k) add_vehicle("vehicle in the jam (added)");
        note(format("traffic jam: added %d vehicles around the ego", want - others));
      }
      for (V& v : vs_) v.jam = true;
    }
    if (static_cast<int>(vs_.size()) > cap) {
      note(format("%zu vehicles, but the codes hold at most max_vehicles = %d; dropped the rest", vs_.size(), cap));
      impossible("codes", "vehicle_count",
                 format("the text asks for %zu vehicles; the codes hold at most max_vehicles = %d (dropped the rest)",
                        vs_.size(), cap));
      vs_.resize(static_cast<size_t>(cap));
    }
  }

  int add_vehicle(const std::string& lab) {
    V v;
    v.e.label = lab;
    v.e.noun = "vehicle";
    v.added = true;
    vs_.push_back(v);
    return static_cast<int>(vs_.size()) - 1;
  }

  // ---- 2. Interactions -------------------------------------------------------------------------

  void interactions() {
    const int n = static_cast<int>(vs_.size());
    for (InteractionMention im : d_.interactions) {
      if (im.actor >= n || im.other >= n) continue;
      if (im.other == im.actor) im.other = -1;
      const bool onto_road = im.kind == Interaction::kMerge && im.other < 0 && im.side == -1;
      if (im.other < 0 && !onto_road) {
        if (im.actor != kEgo) {
          im.other = kEgo;
        } else if (im.kind == Interaction::kMerge && im.other < 0) {
          // "the ego merges": a lane change into the next lane, with nobody named.
        } else {
          // The ego overtakes / follows / yields to someone unnamed: the most recent other
          // vehicle that has no interaction yet, else a new one.
          int pick = -1;
          for (int i = n - 1; i >= 1; --i) {
            bool busy = false;
            for (const auto& x : ints_) busy = busy || x.actor == i || x.other == i;
            if (!busy) {
              pick = i;
              break;
            }
          }
          if (pick < 0) {
            pick = add_vehicle(std::string("vehicle (added: the ego's ") + to_string(im.kind) + " needs a partner)");
            note(format("'%s' names no other vehicle; added one", im.phrase.c_str()));
          }
          im.other = pick;
        }
      }
      ints_.push_back(im);
    }
    // "lets the motorcycle merge": the merge carries the geometry; the yield makes the yielding
    // vehicle slow down.
    for (auto& im : ints_) {
      if (im.kind != Interaction::kYield) continue;
      for (const auto& x : ints_) {
        if ((x.kind == Interaction::kMerge || x.kind == Interaction::kCutIn) && x.actor == im.other &&
            (x.other == im.actor || x.other < 0)) {
          im.kind = Interaction::kYield;
          im.behind = true;  // marks "yield to a merging vehicle"
        }
      }
    }
    // Several vehicles following (or queueing behind) the same one form a chain.
    for (size_t a = 0; a < ints_.size(); ++a) {
      if (ints_[a].kind != Interaction::kFollow) continue;
      for (size_t b = a + 1; b < ints_.size(); ++b) {
        if (ints_[b].kind == Interaction::kFollow && ints_[b].other == ints_[a].other &&
            vs_[static_cast<size_t>(ints_[b].actor)].e.group >= 0 &&
            vs_[static_cast<size_t>(ints_[b].actor)].e.group == vs_[static_cast<size_t>(ints_[a].actor)].e.group) {
          ints_[b].other = ints_[a].actor;
        }
      }
    }
  }

  // ---- 3. Directions ----------------------------------------------------------------------------

  void directions() {
    const auto& egoc = vs_[0].e.compass_rad;
    for (size_t i = 1; i < vs_.size(); ++i) {
      V& v = vs_[i];
      Heading h = v.e.heading;
      if (v.e.compass_rad) {
        if (egoc) {
          v.dir = codes::direction_of(*v.e.compass_rad - *egoc);
          if (v.dir == Direction::kPerpendicularUp) h = Heading::kCrossFromRight;
          else if (v.dir == Direction::kPerpendicularDown) h = Heading::kCrossFromLeft;
          else if (v.dir == Direction::kParallelOpposite) h = Heading::kOpposite;
          else h = Heading::kSame;
        } else {
          note(format("%s: a compass heading but none for the ego; ignored", v.e.label.c_str()));
        }
      }
      if (h == Heading::kUnknown && v.e.opposite_lane) h = Heading::kOpposite;
      bool merges = false;
      for (const auto& im : ints_) {
        merges = merges || ((im.kind == Interaction::kMerge || im.kind == Interaction::kCutIn) &&
                            (im.actor == static_cast<int>(i) || im.other == static_cast<int>(i)));
      }
      // "a car coming from the left at the junction": from a side, at an intersection, with no
      // lane or heading of its own: on the crossing road.
      if (h == Heading::kUnknown && v.e.side_from != 0 && !merges && !v.e.lane_offset && !v.e.beside_unknown_side &&
          (d_.map.intersection || v.e.at_intersection || is_turn(v.e.maneuver)) && !d_.map.highway &&
          d_.map.ramp_side == 0) {
        h = Heading::kCrossing;
        note(format("%s comes from the %s at the intersection: on the crossing road", v.e.label.c_str(),
                    v.e.side_from > 0 ? "left" : "right"));
      }
      // Crossing traffic placed "on the right" / "one from each side": the side it comes from.
      if (h == Heading::kCrossing && v.e.side_from == 0) {
        if (v.e.side_hint != 0) v.e.side_from = v.e.side_hint;
        else if (rel_left(v.e.rel)) v.e.side_from = 1;
        else if (rel_right(v.e.rel)) v.e.side_from = -1;
        if (v.e.side_from != 0 && (rel_left(v.e.rel) || rel_right(v.e.rel))) v.e.rel = Rel::kNone;
      }
      // A yield partner with no heading: crossing at an intersection, unless it merges or follows.
      if (h == Heading::kUnknown) {
        for (const auto& im : ints_) {
          if (im.kind == Interaction::kYield && im.other == static_cast<int>(i) && !im.behind) h = Heading::kCrossing;
          if (im.kind == Interaction::kYield && im.actor == static_cast<int>(i) && im.other == kEgo && !im.behind &&
              (d_.map.intersection || v.e.at_intersection)) {
            h = Heading::kCrossing;
          }
          if (im.kind == Interaction::kCross && im.actor == static_cast<int>(i)) h = Heading::kCrossing;
        }
      }
      switch (h) {
        case Heading::kOpposite: v.dir = Direction::kParallelOpposite; break;
        case Heading::kCrossFromLeft:
          v.dir = Direction::kPerpendicularDown;
          v.side = 1;
          break;
        case Heading::kCrossFromRight:
          v.dir = Direction::kPerpendicularUp;
          v.side = -1;
          break;
        case Heading::kCrossing:
          v.side = v.e.side_from != 0 ? v.e.side_from : 1;
          if (v.e.side_from == 0) note(format("%s crosses; the text does not say from which side: from the left", v.e.label.c_str()));
          v.dir = v.side > 0 ? Direction::kPerpendicularDown : Direction::kPerpendicularUp;
          break;
        default: v.dir = Direction::kParallelSame;
      }
    }
  }

  // ---- 4. Roles -----------------------------------------------------------------------------------

  void set_rel(Entity& e, Rel r, int ref) {
    if (e.rel == Rel::kNone) {
      e.rel = r;
      e.ref = ref;
    }
  }
  void set_man(Entity& e, Maneuver m) {
    if (e.maneuver == Maneuver::kUnknown) e.maneuver = m;
  }
  void set_trend(Entity& e, Trend t) {
    if (e.trend == Trend::kUnknown) e.trend = t;
  }

  void roles() {
    for (const auto& im : ints_) {
      const int a = im.actor, b = im.other;
      Entity& A = vs_[static_cast<size_t>(a)].e;
      switch (im.kind) {
        case Interaction::kOvertake: {
          Entity& B = vs_[static_cast<size_t>(b)].e;
          const int side = im.side != 0 ? im.side : A.side_hint != 0 ? A.side_hint : 1;
          if (vs_[static_cast<size_t>(b)].dir != Direction::kParallelSame ||
              vs_[static_cast<size_t>(a)].dir != Direction::kParallelSame) {
            // An oncoming vehicle "passes": nothing to overtake; it just goes by.
            break;
          }
          if (a == kEgo) {
            set_man(A, side > 0 ? Maneuver::kChangeLeft : Maneuver::kChangeRight);
            set_trend(A, Trend::kSpeedUp);
            vs_[0].accelerating_lc = true;
            set_rel(B, Rel::kAhead, kEgo);
            if (!B.lane_offset && B.rel == Rel::kAhead) B.lane_offset = 0;
            if (B.speed_class == SpeedClass::kUnknown && !B.speed_mps) B.speed_class = SpeedClass::kSlow;
            note(format("overtake: %s starts behind %s in its lane, changes lanes to the %s and passes it", A.label.c_str(),
                        B.label.c_str(), side > 0 ? "left" : "right"));
          } else {
            V& va = vs_[static_cast<size_t>(a)];
            va.accelerating_lc = true;
            if (is_change(A.maneuver)) {
              set_rel(A, Rel::kBehind, b);
              if (!A.lane_offset) A.lane_offset = b == kEgo ? 0 : vs_[static_cast<size_t>(b)].e.lane_offset.value_or(0);
              if (A.maneuver == Maneuver::kChangeAny) A.maneuver = side > 0 ? Maneuver::kChangeLeft : Maneuver::kChangeRight;
            } else {
              set_rel(A, side > 0 ? Rel::kBackLeft : Rel::kBackRight, b);
              // "A car behind it overtakes it" without a lane change: it passes in the next lane
              // on `side`, not through the overtaken vehicle's own lane.
              if (A.rel == Rel::kBehind && !A.lane_offset) {
                A.lane_offset = (b == kEgo ? 0 : vs_[static_cast<size_t>(b)].e.lane_offset.value_or(0)) + side;
              }
              if (A.returns_to_lane) set_man(A, side > 0 ? Maneuver::kChangeRight : Maneuver::kChangeLeft);
              set_man(A, Maneuver::kStraight);
            }
            if (A.speed_class == SpeedClass::kUnknown && !A.speed_mps) A.faster_than = b;
            va.role = "overtake";
            note(format("overtake: %s starts behind %s on its %s and ends ahead of it", A.label.c_str(), B.label.c_str(),
                        side > 0 ? "left" : "right"));
          }
          break;
        }
        case Interaction::kFollow: {
          set_rel(A, Rel::kBehind, b);
          if (!A.lane_offset && b != kEgo) {
            const Entity& B = vs_[static_cast<size_t>(b)].e;
            if (B.lane_offset) A.lane_offset = B.lane_offset;
          } else if (!A.lane_offset) {
            A.lane_offset = 0;
          }
          break;
        }
        case Interaction::kMerge:
        case Interaction::kCutIn: {
          const bool cut = im.kind == Interaction::kCutIn;
          V& va = vs_[static_cast<size_t>(a)];
          if (va.dir != Direction::kParallelSame || (b >= 0 && vs_[static_cast<size_t>(b)].dir != Direction::kParallelSame)) {
            note(format("'%s': only vehicles driving in the same direction merge or cut in; ignored", im.phrase.c_str()));
            impossible(A.label, "merge_same_direction",
                       format("'%s': a merge or cut-in needs both vehicles in the same direction; ignored", im.phrase.c_str()));
            break;
          }
          if (b < 0) {
            // Merging onto a road / into the next lane with nobody named.
            const int dir = im.side == -1 || A.side_from == -1 ? 1 : (A.side_from == 1 ? -1 : 1);
            set_man(A, dir > 0 ? Maneuver::kChangeLeft : Maneuver::kChangeRight);
            if (a != kEgo && !A.lane_offset && vs_[static_cast<size_t>(a)].dir == Direction::kParallelSame) {
              A.lane_offset = -dir;  // it comes from the lane on the other side of its move
            }
            note(format("%s merges: a lane change to the %s", A.label.c_str(), dir > 0 ? "left" : "right"));
            break;
          }
          Entity& B = vs_[static_cast<size_t>(b)].e;
          int side = im.side != 0 ? im.side : A.side_from;
          if (side == 0 && A.lane_offset && *A.lane_offset != 0) side = *A.lane_offset > 0 ? 1 : -1;
          if (side == 0 && rel_left(A.rel)) side = 1;
          if (side == 0 && rel_right(A.rel)) side = -1;
          if (side == 0 && d_.map.ramp_side != 0) side = d_.map.ramp_side;
          if (side == 0) {
            side = cut ? 1 : -1;
            note(format("%s %s from the %s (the text does not say which side)", A.label.c_str(), cut ? "cuts in" : "merges",
                        side > 0 ? "left" : "right"));
          }
          if (a == kEgo) {
            set_man(A, side > 0 ? Maneuver::kChangeLeft : Maneuver::kChangeRight);
            // The ego moves into B's lane, ahead of it (or behind it).
            if (!B.lane_offset) B.lane_offset = side;
            set_rel(B, im.behind ? (side > 0 ? Rel::kFrontLeft : Rel::kFrontRight) : (side > 0 ? Rel::kBackLeft : Rel::kBackRight), kEgo);
            vs_[0].accelerating_lc = cut;
          } else {
            if (!A.lane_offset) A.lane_offset = (b == kEgo ? 0 : B.lane_offset.value_or(0)) + side;
            set_man(A, side > 0 ? Maneuver::kChangeRight : Maneuver::kChangeLeft);
            if (A.maneuver == Maneuver::kChangeAny) A.maneuver = side > 0 ? Maneuver::kChangeRight : Maneuver::kChangeLeft;
            set_rel(A, im.behind ? (side > 0 ? Rel::kBackLeft : Rel::kBackRight) : (side > 0 ? Rel::kFrontLeft : Rel::kFrontRight), b);
            va.accelerating_lc = !im.behind;
            va.role = cut ? "cut-in" : (im.behind ? "merge-behind" : "merge");
          }
          break;
        }
        case Interaction::kYield: {
          if (b < 0) break;
          V& vb = vs_[static_cast<size_t>(b)];
          const bool crossing = vb.dir == Direction::kPerpendicularUp || vb.dir == Direction::kPerpendicularDown;
          const bool a_crossing = vs_[static_cast<size_t>(a)].dir == Direction::kPerpendicularUp ||
                                  vs_[static_cast<size_t>(a)].dir == Direction::kPerpendicularDown;
          if (im.behind) {
            set_trend(A, Trend::kSlowDown);  // lets a merging vehicle in
          } else if (crossing || a_crossing) {
            if (A.maneuver != Maneuver::kStationary && !is_turn(A.maneuver)) set_trend(A, Trend::kStopping);
            if (is_turn(A.maneuver)) set_trend(A, Trend::kSlowDown);
            vs_[static_cast<size_t>(a)].role = "yield";
            note(format("yield: %s stops before the intersection while %s crosses", A.label.c_str(), label(b).c_str()));
          } else if (vb.dir == Direction::kParallelOpposite) {
            if (A.maneuver != Maneuver::kStationary) set_trend(A, is_turn(A.maneuver) ? Trend::kSlowDown : Trend::kStopping);
            vs_[static_cast<size_t>(a)].role = "yield";
            note(format("yield: %s slows down and waits while %s passes on the other side", A.label.c_str(), label(b).c_str()));
          } else {
            set_trend(A, Trend::kSlowDown);
          }
          break;
        }
        case Interaction::kRearEnd: {
          Entity& B = vs_[static_cast<size_t>(b)].e;
          if (a == kEgo) {
            set_rel(B, Rel::kAhead, kEgo);
            if (!B.lane_offset) B.lane_offset = 0;
          }
          set_rel(A, Rel::kBehind, b);
          if (!A.lane_offset) A.lane_offset = b == kEgo ? 0 : B.lane_offset.value_or(0);
          if (B.trend == Trend::kUnknown || B.trend == Trend::kSlowDown) B.trend = Trend::kSuddenBrake;
          vs_[static_cast<size_t>(a)].role = "rear-end";
          note(format("rear-end: %s brakes suddenly and %s, faster behind it, runs into it and stops", B.label.c_str(),
                      A.label.c_str()));
          break;
        }
        case Interaction::kCross: {
          V& va = vs_[static_cast<size_t>(a)];
          if (va.dir != Direction::kPerpendicularUp && va.dir != Direction::kPerpendicularDown) break;
          // Rule: a vehicle passing in front of the ego makes the ego stop and wait, unless the
          // text gives the ego its own action or the crossing vehicle yields.
          bool crosser_yields = false;
          for (const auto& x : ints_) crosser_yields = crosser_yields || (x.kind == Interaction::kYield && x.actor == a);
          Entity& E = vs_[0].e;
          if (!crosser_yields && E.maneuver == Maneuver::kUnknown && E.trend == Trend::kUnknown) {
            E.trend = Trend::kStopping;
            vs_[0].role = "yield";
            note(format("rule: %s passes in front of the ego, so the ego stops and waits for it", A.label.c_str()));
          }
          va.role = va.role.empty() ? "cross" : va.role;
          break;
        }
      }
    }
    // Crossing vehicles with no interaction still pass in front of the ego (same rule).
    for (size_t i = 1; i < vs_.size(); ++i) {
      V& v = vs_[i];
      const bool crossing = v.dir == Direction::kPerpendicularUp || v.dir == Direction::kPerpendicularDown;
      bool involved = false;
      for (const auto& im : ints_) involved = involved || im.actor == static_cast<int>(i) || im.other == static_cast<int>(i);
      if (crossing && !involved && v.e.maneuver != Maneuver::kStationary) {
        Entity& E = vs_[0].e;
        if (E.maneuver == Maneuver::kUnknown && E.trend == Trend::kUnknown && vs_[0].role.empty()) {
          E.trend = Trend::kStopping;
          vs_[0].role = "yield";
          note(format("rule: %s crosses in front of the ego, so the ego stops and waits for it", v.e.label.c_str()));
        }
        v.role = "cross";
      }
    }
    // "Our light is red": the ego waits, unless the text gives it its own action.
    Entity& E0 = vs_[0].e;
    if (d_.map.ego_red_light && E0.maneuver == Maneuver::kUnknown && E0.trend == Trend::kUnknown && !E0.speed_mps) {
      E0.maneuver = Maneuver::kStationary;
      note("the ego's light is red: it waits");
    }
    // A queue at a light: vehicles just ahead of or behind a waiting ego, in its lane, with nothing
    // said about their own motion, wait too.
    const bool ego_waits = E0.maneuver == Maneuver::kStationary && !E0.proceeds_after;
    if (ego_waits && (d_.map.intersection || d_.map.queue_position > 0)) {
      for (size_t i = 1; i < vs_.size(); ++i) {
        V& v = vs_[i];
        Entity& e = v.e;
        bool involved = false;
        for (const auto& im : ints_) involved = involved || im.actor == static_cast<int>(i) || im.other == static_cast<int>(i);
        if (involved || v.dir != Direction::kParallelSame || e.maneuver != Maneuver::kUnknown || e.trend != Trend::kUnknown ||
            e.speed_mps || e.speed_class != SpeedClass::kUnknown || e.moves || (e.lane_offset && *e.lane_offset != 0) ||
            !(e.rel == Rel::kAhead || e.rel == Rel::kBehind) || e.ref != kEgo) {
          continue;
        }
        e.maneuver = Maneuver::kStationary;
        note(format("%s queues with the waiting ego: it waits too", e.label.c_str()));
      }
    }
    // The ego in a jam.
    if (d_.map.jam) {
      for (V& v : vs_) {
        if (v.e.trend == Trend::kUnknown && v.e.maneuver != Maneuver::kStationary) v.e.trend = Trend::kStopAndGo;
      }
    }
  }

  // ---- 5. The road ------------------------------------------------------------------------------

  void road() {
    const MapRequest& m = d_.map;
    // Lanes of same-direction vehicles relative to the ego's lane (a reference other than the
    // ego adds its own lane).
    std::vector<int> order = dependency_order();
    for (int i : order) {
      if (i == kEgo) continue;
      V& v = vs_[static_cast<size_t>(i)];
      if (v.dir != Direction::kParallelSame) continue;
      const Entity& e = v.e;
      int base = 0;
      if (e.ref != kEgo && e.ref > 0 && e.ref < static_cast<int>(vs_.size()) &&
          vs_[static_cast<size_t>(e.ref)].dir == Direction::kParallelSame) {
        base = vs_[static_cast<size_t>(e.ref)].lane;
      }
      if (e.lane_offset) {
        v.lane = *e.lane_offset;  // relative to the ego's lane (±99: outermost, resolved below)
      } else if (rel_left(e.rel)) {
        v.lane = base + 1;
      } else if (rel_right(e.rel)) {
        v.lane = base - 1;
      } else if (e.rel == Rel::kBeside || e.beside_unknown_side) {
        // Unknown side: the left; a second member of the same group goes to the right.
        const int side = e.side_hint != 0 ? e.side_hint : e.group >= 0 && e.group_rank % 2 == 1 ? -1 : 1;
        v.lane = base + side;
        note(format("%s is beside %s; the text does not say which side: the %s", e.label.c_str(),
                    e.ref == kEgo ? "the ego" : label(e.ref).c_str(), side > 0 ? "left" : "right"));
      } else {
        v.lane = base;
      }
    }
    // What the placements and lane changes need on each side of the ego's lane.
    int left = 0, right = 0;
    bool outer_left = false, outer_right = false;
    for (size_t i = 0; i < vs_.size(); ++i) {
      const V& v = vs_[i];
      if (i > 0 && v.dir != Direction::kParallelSame) continue;
      const int lane = i == 0 ? 0 : v.lane;
      if (lane == 99) outer_left = true;
      if (lane == -99) outer_right = true;
      const int l = std::abs(lane) == 99 ? 0 : lane;
      left = std::max(left, l);
      right = std::max(right, -l);
      const int c = v.e.maneuver == Maneuver::kChangeAny ? 1 : change_dir(v.e.maneuver);
      if (c > 0) left = std::max(left, l + 1);
      if (c < 0) right = std::max(right, -(l - 1));
      if (v.e.returns_to_lane && c != 0) {
        // lane of the return: back where it started
      }
    }
    if (outer_left) left = std::max(left, 1);
    if (outer_right) right = std::max(right, 1);
    const bool highway = m.highway;
    const int need = 1 + left + right;
    // Same-direction lanes.
    if (m.same_lanes) {
      S_ = std::max(1, std::min(*m.same_lanes, o_.max_lane_count));
    } else {
      const double u = rng_.uniform(0, 1);
      int def = highway ? (u < 0.3 ? 2 : u < 0.8 ? 3 : 4) : (u < 0.35 ? 1 : u < 0.85 ? 2 : 3);
      if (m.jam) def = std::max(def, 2);
      if (m.ego_lane_word == "middle") def = std::max(def, 3);
      if (m.ego_lane_side_stated) def = std::max(def, 2);  // "the left lane" names one of several
      S_ = std::min(std::max(need, def), o_.max_lane_count);
    }
    // The ego's lane.
    if (m.ego_lane) {
      L_ = *m.ego_lane;
    } else if (m.ego_lane_from_left) {
      L_ = S_ - *m.ego_lane_from_left + 1;
    } else if (m.ego_lane_word == "leftmost") {
      L_ = S_;
    } else if (m.ego_lane_word == "rightmost") {
      L_ = 1;
    } else if (m.ego_lane_word == "middle") {
      L_ = (S_ + 1) / 2;
      if (S_ % 2 == 0) note(format("'middle lane' of %d lanes: lane %d from the right", S_, L_));
    } else {
      const int lo = std::min(right + 1, S_), hi = std::max(lo, S_ - left);
      L_ = lo + static_cast<int>(rng_.uniform(0, 1) * (hi - lo + 1));
      L_ = std::min(L_, hi);
    }
    if (L_ > S_) {
      if (!m.same_lanes) {
        S_ = std::min(L_, o_.max_lane_count);
      } else {
        note(format("the ego's lane %d does not exist on %d lanes; used lane %d", L_, S_, S_));
        impossible("Map[5]", "map_ego_lane", format("the ego's lane %d does not exist on the text's %d lane(s); used lane %d", L_, S_, S_));
      }
      L_ = std::min(L_, S_);
    }
    L_ = std::max(1, L_);
    if (!m.same_lanes && S_ - L_ < left) S_ = std::min(L_ + left, o_.max_lane_count);
    // Vehicles and lane changes that the road cannot hold (rule: no lane change off the road;
    // with one lane nobody is beside the ego).
    const int max_left = S_ - L_, max_right = L_ - 1;
    for (size_t i = 0; i < vs_.size(); ++i) {
      V& v = vs_[i];
      if (i > 0 && v.dir != Direction::kParallelSame) continue;
      if (i > 0) {
        if (v.lane == 99) v.lane = max_left;
        if (v.lane == -99) v.lane = -max_right;
        if (v.lane > max_left || v.lane < -max_right) {
          const int was = v.lane;
          v.lane = std::clamp(v.lane, -max_right, max_left);
          impossible(v.e.label, "vehicle_lane_on_road",
                     format("%s is placed %d lane(s) to the %s of the ego, but the text's road has %d lane(s) with the ego "
                            "in lane %d; moved it",
                            v.e.label.c_str(), std::abs(was), was > 0 ? "left" : "right", S_, L_));
          note(format("rule: %d same-direction lane(s) with the ego in lane %d: %s cannot be %d lane(s) to the %s; moved "
                      "it to the ego's %s",
                      S_, L_, v.e.label.c_str(), std::abs(was), was > 0 ? "left" : "right",
                      v.lane == 0 ? "lane" : "nearest lane"));
          if (v.lane == 0 && (rel_left(v.e.rel) || rel_right(v.e.rel) || v.e.rel == Rel::kBeside)) {
            v.e.rel = rel_back(v.e.rel) ? Rel::kBehind : Rel::kAhead;
          }
        }
      }
      const int lane = i == 0 ? 0 : v.lane;
      int c = change_dir(v.e.maneuver);
      if (v.e.maneuver == Maneuver::kChangeAny) {
        c = lane < max_left ? 1 : -1;
        if (lane >= max_left && lane <= -max_right) c = 0;
        if (c != 0) {
          v.e.maneuver = c > 0 ? Maneuver::kChangeLeft : Maneuver::kChangeRight;
          note(format("%s changes lanes; the text does not say which way: to the %s", v.e.label.c_str(), c > 0 ? "left" : "right"));
        }
      }
      if ((c > 0 && lane + 1 > max_left) || (c < 0 && lane - 1 < -max_right) || (v.e.maneuver == Maneuver::kChangeAny && c == 0)) {
        note(format("rule: no lane change off the road: %s has no lane to its %s (%d lane(s), ego in lane %d); it goes "
                    "straight",
                    v.e.label.c_str(), c > 0 ? "left" : "right", S_, L_));
        const char* rule = S_ == 1 ? "lane_change_single_lane"
                           : c > 0 ? "lane_change_left_from_leftmost_lane"
                                   : "lane_change_right_from_rightmost_lane";
        impossible(i == 0 ? "V1" : v.e.label, rule,
                   format("%s changes lanes to the %s, but %s %s (%d lane(s), the ego in lane %d); it goes straight",
                          v.e.label.c_str(), c > 0 ? "left" : "right", i == 0 ? "the ego is in the" : "it would leave the",
                          S_ == 1 ? "road's only lane" : c > 0 ? "leftmost lane" : "rightmost lane", S_, L_));
        v.e.maneuver = Maneuver::kStraight;
      }
    }
    // Opposite lanes.
    int opp_need = 0;
    for (size_t i = 1; i < vs_.size(); ++i) {
      if (vs_[i].dir == Direction::kParallelOpposite) opp_need = 1;
    }
    if (m.opposite_lanes) {
      O_ = *m.opposite_lanes;
    } else if (m.one_way) {
      O_ = 0;
    } else if (highway) {
      O_ = S_;
    } else {
      O_ = rng_.chance(0.7) ? S_ : std::max(1, S_ - 1);
    }
    if (opp_need > O_ && (m.one_way || m.opposite_lanes)) {
      impossible("Map[1]", "opposite_needs_opposite_lane",
                 "an oncoming vehicle needs an opposite lane, but the text's road has none; added one");
    }
    if (opp_need > O_) {
      note(m.one_way || m.opposite_lanes ? "rule: an oncoming vehicle needs an opposite lane; added one (the text's road "
                                           "had none)"
                                         : "rule: an oncoming vehicle needs an opposite lane; added one");
      O_ = opp_need;
    }
    O_ = std::min(O_, o_.max_lane_count);
    // Rule: a lane change needs a second lane in the vehicle's direction (oncoming ones too).
    for (size_t i = 1; i < vs_.size(); ++i) {
      V& v = vs_[i];
      if (v.dir != Direction::kParallelOpposite || !is_change(v.e.maneuver)) continue;
      if (v.e.maneuver == Maneuver::kChangeAny) v.e.maneuver = Maneuver::kChangeLeft;
      if (O_ >= 2) continue;
      if (!m.opposite_lanes && !m.one_way && 2 <= o_.max_lane_count) {
        O_ = 2;
        note(format("rule: %s changes lanes, so the opposite direction needs two lanes; added one", v.e.label.c_str()));
      } else {
        note(format("rule: no lane change off the road: %s has a single opposite lane; it goes straight", v.e.label.c_str()));
        impossible(v.e.label, "lane_change_single_lane",
                   format("%s changes lanes, but the text's road has a single opposite lane; it goes straight", v.e.label.c_str()));
        v.e.maneuver = Maneuver::kStraight;
      }
    }
    // The intersection.
    bool needs = m.intersection || m.arms > 0 || m.intersection_distance_m.has_value();
    std::string why = needs ? "the text mentions it" : "";
    for (size_t i = 0; i < vs_.size(); ++i) {
      const V& v = vs_[i];
      if (is_turn(v.e.maneuver)) {
        if (!needs) why = "rule: a turn needs an intersection ahead";
        needs = true;
      }
      if (i > 0 && (v.dir == Direction::kPerpendicularUp || v.dir == Direction::kPerpendicularDown)) {
        if (!needs) why = "rule: a crossing vehicle needs an intersection";
        needs = true;
      }
      if (v.e.at_intersection) needs = true;
    }
    const bool forbidden = highway || m.straight_road || m.no_intersection;
    const bool road_described = m.same_lanes || m.opposite_lanes || m.one_way || m.two_way;
    if (needs && forbidden && why.rfind("rule", 0) == 0) {
      note(why + "; the text's road has none, added one anyway");
      const bool turn = why.find("turn") != std::string::npos;
      impossible("Map[4]", turn ? "turn_needs_intersection" : "perpendicular_needs_intersection",
                 std::string(turn ? "a turn" : "a crossing vehicle") + " needs an intersection, but the text says " +
                     (highway ? "it is a highway" : m.straight_road ? "the road is straight" : "there is none") +
                     "; added one anyway");
    }
    if (needs && !forbidden && why.rfind("rule", 0) == 0) note(why + "; added one");
    if (!needs && !forbidden && !road_described && io_.random_intersection_probability > 0 &&
        rng_.chance(io_.random_intersection_probability)) {
      needs = true;
      note("no intersection mentioned: added one at random (the prompt: 'generate intersection scenario randomly')");
    }
    has_int_ = needs && !(forbidden && why.empty());
    if (has_int_) {
      if (m.cross_lanes) {
        up_ = (*m.cross_lanes + 1) / 2;
        down_ = *m.cross_lanes / 2;
      } else {
        up_ = down_ = std::min(std::max(1, rng_.chance(0.5) ? S_ : 1), 2);
      }
      for (size_t i = 1; i < vs_.size(); ++i) {
        if (vs_[i].dir == Direction::kPerpendicularUp && up_ == 0) up_ = 1;
        if (vs_[i].dir == Direction::kPerpendicularDown && down_ == 0) down_ = 1;
      }
      if (up_ + down_ == 0) up_ = 1;
      up_ = std::min(up_, o_.max_lane_count);
      down_ = std::min(down_, o_.max_lane_count);
      if (m.intersection_distance_m) {
        x_int_ = std::max(*m.intersection_distance_m, 1.0);
        x_int_explicit_ = true;
      }
    }
  }

  // Reference order: a vehicle placed relative to another comes after it.
  std::vector<int> dependency_order() const {
    std::vector<int> order;
    std::vector<int> state(vs_.size(), 0);
    std::function<void(int)> visit = [&](int i) {
      if (state[static_cast<size_t>(i)] != 0) return;
      state[static_cast<size_t>(i)] = 1;
      const int r = vs_[static_cast<size_t>(i)].e.ref;
      if (i != kEgo && r > 0 && r < static_cast<int>(vs_.size()) && state[static_cast<size_t>(r)] == 0) visit(r);
      state[static_cast<size_t>(i)] = 2;
      order.push_back(i);
    };
    for (int i = 0; i < static_cast<int>(vs_.size()); ++i) visit(i);
    return order;
  }

  // ---- 6. Speeds and positions ------------------------------------------------------------------

  double clip_speed(double v) const { return std::clamp(v, 0.0, o_.speed_range_mps); }

  double context_speed(const Entity& e) {
    if (e.speed_class == SpeedClass::kSlow) return rng_.uniform(2.5, 4.8);
    if (e.speed_class == SpeedClass::kFast) return rng_.uniform(15.5, 19.5);
    if (e.speed_class == SpeedClass::kVerySlow) return rng_.uniform(0.8, 2.2);
    if (e.speed_class == SpeedClass::kHighway) return rng_.uniform(17.8, 19.8);
    if (d_.map.jam) return rng_.uniform(1.5, 4.0);
    if (d_.map.highway) return rng_.uniform(16.0, 19.5);
    return rng_.uniform(8.0, 11.5);
  }

  /// The speed profile implied by a vehicle's own words (trend, manoeuvre, numbers).
  SpeedKnots own_profile(V& v, double v0) {
    const Entity& e = v.e;
    SpeedKnots m{1, 1, 1, 1, 1, 1};
    switch (e.trend) {
      case Trend::kSlowDown: m = {1, 0.8, 0.65, 0.55, 0.5, 0.5}; break;
      case Trend::kSpeedUp: m = {1, 1.15, 1.3, 1.4, 1.5, 1.5}; break;
      case Trend::kStopping: m = e.proceeds_after ? SpeedKnots{1, 0.5, 0.1, 0, 0.35, 0.6} : SpeedKnots{1, 0.6, 0.25, 0, 0, 0}; break;
      case Trend::kSuddenBrake: m = {1, 0.2, 0, 0, 0, 0}; break;
      case Trend::kStopAndGo: m = {0.6, 0.25, 0, 0.4, 0.8, 0.8}; break;
      default: break;
    }
    if (e.trend == Trend::kSlowDown && e.proceeds_after) m = {1, 0.7, 0.5, 0.6, 0.8, 0.9};
    // A start from a standstill ("pulls away", "sets off", "waits, then turns right").
    const bool from_rest = e.trend == Trend::kFromRest ||
                           (e.proceeds_after && e.trend == Trend::kUnknown && e.maneuver != Maneuver::kUnknown &&
                            e.maneuver != Maneuver::kStationary && e.maneuver != Maneuver::kStraight);
    if (from_rest) {
      SpeedKnots s{};
      const SpeedKnots r{0, 0.3, 0.55, 0.75, 0.9, 1.0};
      for (size_t k = 0; k < s.size(); ++k) s[k] = clip_speed(v0 * r[k]);
      return s;
    }
    if (is_turn(e.maneuver)) {
      // Rule: slow down for the turn, re-accelerate after it.
      const SpeedKnots dip = e.trend == Trend::kSlowDown ? SpeedKnots{1, 0.7, 0.45, 0.45, 0.6, 0.75}
                                                         : SpeedKnots{1, 0.75, 0.55, 0.55, 0.75, 0.9};
      if (e.trend == Trend::kUnknown || e.trend == Trend::kConstant || e.trend == Trend::kSlowDown) m = dip;
    }
    SpeedKnots s{};
    for (size_t k = 0; k < s.size(); ++k) s[k] = v0 * m[k];
    if (e.final_speed_mps) {
      const double vf = clip_speed(*e.final_speed_mps);
      for (size_t k = 0; k < s.size(); ++k) s[k] = v0 + (vf - v0) * std::min(static_cast<double>(k) / 3.0, 1.0);
    }
    if (is_change(e.maneuver) && !v.accelerating_lc && e.trend != Trend::kSpeedUp) {
      // Rule: a lane change shows a deceleration (one speed bin) and the re-acceleration.
      const SpeedKnots dip{0, 0.5, 1, 0.5, 0, 0};
      for (size_t k = 0; k < s.size(); ++k) s[k] = std::max(s[k] - o_.speed_gap_mps * dip[k], 0.4 * s[k]);
    }
    for (double& x : s) x = clip_speed(x);
    return s;
  }

  double base_speed(V& v) {
    const Entity& e = v.e;
    if (e.speed_mps) {
      if (*e.speed_mps > o_.speed_range_mps) {
        note(format("%s: %.1f m/s is above the code book's %.0f m/s; clipped (the prompt: 'the maximum speed should "
                    "not exceed')",
                    e.label.c_str(), *e.speed_mps, o_.speed_range_mps));
      }
      return clip_speed(*e.speed_mps);
    }
    return context_speed(e);
  }

  double travelled(const SpeedKnots& s, double t) const { return path_length(s, times_, t); }

  void profile(int i) {
    V& v = vs_[static_cast<size_t>(i)];
    if (v.speeds_done) return;
    v.speeds_done = true;
    if (v.e.maneuver == Maneuver::kStationary && !v.e.proceeds_after) {
      v.v = SpeedKnots{};
      return;
    }
    if (v.e.maneuver == Maneuver::kStationary && v.e.proceeds_after) {
      const double v0 = v.e.speed_mps ? clip_speed(*v.e.speed_mps) : context_speed(v.e);
      v.v = {0, 0, 0, 0.3 * v0, 0.6 * v0, 0.7 * v0};
      return;
    }
    double v0 = base_speed(v);
    // Traffic moves together: a same-direction vehicle with no speed of its own drives about as
    // fast as the ego (a little faster when ahead, a little slower when behind), so that nobody
    // drives through anybody.
    if (i != kEgo && !v.e.speed_mps && v.e.speed_class == SpeedClass::kUnknown && !d_.map.jam &&
        v.dir == Direction::kParallelSame && vs_[0].speeds_done && vs_[0].v[0] > 0.5) {
      v0 = clip_speed(vs_[0].v[0] * (rel_back(v.e.rel) ? rng_.uniform(0.85, 1.0) : rng_.uniform(1.0, 1.15)));
    }
    // Relative speeds: faster / slower than / same as another vehicle.
    auto rel_base = [&](int r) -> double {
      if (r < 0 || r >= static_cast<int>(vs_.size()) || r == i) return -1;
      profile(r);
      return vs_[static_cast<size_t>(r)].v[0];
    };
    if (!v.e.speed_mps) {
      if (v.e.same_speed_as >= 0 && rel_base(v.e.same_speed_as) >= 0) {
        v.v = vs_[static_cast<size_t>(v.e.same_speed_as)].v;
        return;
      }
      if (v.e.faster_than >= 0 && rel_base(v.e.faster_than) >= 0) v0 = clip_speed(rel_base(v.e.faster_than) + rng_.uniform(3, 5));
      if (v.e.slower_than >= 0 && rel_base(v.e.slower_than) >= 0) {
        v0 = std::max(1.5, rel_base(v.e.slower_than) - rng_.uniform(3, 5));
      }
    }
    v.v = own_profile(v, v0);
  }

  double x_of_rel(const Entity& e, Rel r, int lane, double dist_default) {
    const double y = std::abs(lane) * lw_;
    double d = e.distance_m ? *e.distance_m : dist_default;
    switch (r) {
      case Rel::kAhead: return d;
      case Rel::kBehind: return -d;
      case Rel::kLeft:
      case Rel::kRight:
      case Rel::kBeside:
        return rng_.uniform(0.3, 1.0);
      case Rel::kFrontLeft:
      case Rel::kFrontRight:
        if (e.distance_m) return std::sqrt(std::max(d * d - y * y, 0.25));
        return std::max(y, lw_) * rng_.uniform(0.85, 1.15);
      case Rel::kBackLeft:
      case Rel::kBackRight:
        if (e.distance_m) return -std::sqrt(std::max(d * d - y * y, 0.25));
        return -std::max(y, lw_) * rng_.uniform(0.85, 1.15);
      default: return d;
    }
  }

  double default_gap(const Entity& e) {
    if (e.close) return rng_.uniform(6, 9.5);
    if (e.far) return rng_.uniform(35, 50);
    return rng_.uniform(12, 25);
  }

  int stack_rank(int i) const {
    // Rank among vehicles of the same group with the same placement (stacked one after another).
    const V& v = vs_[static_cast<size_t>(i)];
    if (v.e.group < 0) return 0;
    int r = 0;
    for (int j = 1; j < i; ++j) {
      const V& w = vs_[static_cast<size_t>(j)];
      if (w.e.group == v.e.group && w.e.rel == v.e.rel && w.e.ref == v.e.ref && w.lane == v.lane && w.dir == v.dir) ++r;
    }
    return r;
  }

  double lane_y(int lane) const { return lane * lw_; }
  double opposite_y(int k) const { return (S_ - L_ + k) * lw_; }
  double up_x(int k) const { return x_int_ + (k - 0.5) * lw_; }
  double down_x(int k) const { return x_int_ - (k - 0.5) * lw_; }

  void speeds_and_positions() {
    // The ego.
    V& e = ego();
    // Constraints from the ego's partners with stated speeds.
    for (const auto& im : ints_) {
      if (im.actor == kEgo && im.kind == Interaction::kOvertake && im.other > 0 && !e.e.speed_mps) {
        const V& b = vs_[static_cast<size_t>(im.other)];
        if (b.e.speed_mps) e.e.speed_mps = clip_speed(*b.e.speed_mps + rng_.uniform(4, 6));
      }
      if (im.actor == kEgo && im.kind == Interaction::kFollow && im.other > 0 && !e.e.speed_mps) {
        const V& b = vs_[static_cast<size_t>(im.other)];
        if (b.e.speed_mps) e.e.speed_mps = b.e.speed_mps;
      }
    }
    // The ego follows a vehicle whose speeds the text gives ("the car in front pulls away; we
    // follow it"): the ego drives its profile.
    for (const auto& im : ints_) {
      if (im.actor != kEgo || im.kind != Interaction::kFollow || im.other <= 0 || e.e.speed_mps ||
          e.e.trend != Trend::kUnknown || e.e.speed_class != SpeedClass::kUnknown || e.e.maneuver == Maneuver::kStationary) {
        continue;
      }
      V& b = vs_[static_cast<size_t>(im.other)];
      if (b.dir != Direction::kParallelSame || (b.e.trend == Trend::kUnknown && !b.e.speed_mps)) continue;
      profile(im.other);
      e.v = b.v;
      e.speeds_done = true;
      note(format("the ego follows %s at its speeds", b.e.label.c_str()));
      break;
    }
    profile(kEgo);
    e.x = e.y = 0;
    e.placed = true;
    ego_intersection();
    for (int i : dependency_order()) {
      if (i == kEgo) continue;
      place(i);
    }
    // Lane changes and turns of every vehicle.
    for (size_t i = 0; i < vs_.size(); ++i) manoeuvres(static_cast<int>(i));
  }

  // Where the intersection is when the ego's actions fix it; the ego's slow-down for it.
  void ego_intersection() {
    if (!has_int_) return;
    V& e = ego();
    const double down_w = std::max(down_, 1) * lw_;
    if (e.role == "yield") {
      // The ego stops before the crossing road: its stopping distance fixes the intersection.
      if (e.e.maneuver == Maneuver::kStationary) {
        if (!x_int_explicit_) x_int_ = down_w + 1.5 + rng_.uniform(0.5, 3.0);
      } else {
        const double stop_at = e.e.proceeds_after ? travelled(e.v, 3 * o_.sample_interval_s) : travelled(e.v, times_.back());
        if (!x_int_explicit_) {
          x_int_ = stop_at + down_w + 1.5 + rng_.uniform(0.3, 1.5);
        } else if (!e.e.speed_mps) {
          const double want = x_int_ - down_w - 2.0;
          if (want > 1.0 && stop_at > 0.1) {
            const double f = want / stop_at;
            for (double& s : e.v) s = clip_speed(s * f);
          }
        }
      }
      return;
    }
    if (is_turn(e.e.maneuver) && !x_int_explicit_) {
      const bool left = e.e.maneuver != Maneuver::kTurnRight;
      const double r = left ? 10.0 : 6.0;
      const double start = travelled(e.v, rng_.uniform(1.0, 1.8) * o_.sample_interval_s);
      x_int_ = std::max(5.0, start + (left ? r - 0.5 * lw_ : r + 0.5 * lw_));
      return;
    }
    if (x_int_ < 0) x_int_ = rng_.uniform(12, 40);
    // Rule: slow down when approaching an intersection (going straight, nothing else said).
    if (e.e.trend == Trend::kUnknown && e.e.maneuver != Maneuver::kStationary && !is_turn(e.e.maneuver) &&
        x_int_ < travelled(e.v, times_.back()) && !d_.map.jam && e.v[0] > 0.5) {
      const SpeedKnots dip{1, 0.85, 0.75, 0.8, 0.9, 1};
      const double v0 = e.v[0];
      for (size_t k = 0; k < e.v.size(); ++k) e.v[k] = clip_speed(v0 * dip[k]);
      note("rule: the ego slows down as it drives through the intersection");
    }
  }

  void place(int i) {
    V& v = vs_[static_cast<size_t>(i)];
    if (v.placed) return;
    v.placed = true;
    Entity& e = v.e;
    const int ref = (e.ref >= 0 && e.ref < static_cast<int>(vs_.size()) && e.ref != i) ? e.ref : kEgo;
    if (ref != kEgo) place(ref);
    V& r = vs_[static_cast<size_t>(ref)];
    if (!r.speeds_done) profile(ref);

    // Templates first: they solve speeds and positions together.
    for (const auto& im : ints_) {
      if (im.actor == i && apply_actor_template(i, im)) return;
    }
    for (const auto& im : ints_) {
      if (im.other == i && apply_other_template(i, im)) return;
    }
    // Generic placement.
    profile(i);
    if (v.dir == Direction::kParallelSame) {
      Rel rel = e.rel;
      if (rel == Rel::kNone) {
        if (v.jam) {
          jam_slot(i);
          return;
        }
        rel = v.lane == 0 ? (rng_.chance(0.65) ? Rel::kAhead : Rel::kBehind) : (v.lane > 0 ? Rel::kLeft : Rel::kRight);
        if (v.lane == 0) {
          note(format("%s: the text does not say where it is: %s", e.label.c_str(), rel == Rel::kAhead ? "ahead" : "behind"));
        }
      }
      const int rank = e.rel == Rel::kBeside ? 0 : stack_rank(i);
      const double gap = default_gap(e) + rank * rng_.uniform(8, 12);
      v.x = r.x + x_of_rel(e, rel, v.lane - (ref == kEgo ? 0 : r.lane), gap);
      // A group side by side, or a group at one stated distance, forms a queue.
      const bool beside = rel == Rel::kLeft || rel == Rel::kRight || rel == Rel::kBeside;
      if ((e.distance_m || beside) && rank > 0) v.x += (rel_back(rel) ? -1 : 1) * rank * rng_.uniform(7, 10);
      v.y = lane_y(v.lane);
      keep_clear(i, rel_back(rel) ? -1.0 : 1.0);
    } else if (v.dir == Direction::kParallelOpposite) {
      v.lane = 1;
      v.y = opposite_y(1);
      double d = e.distance_m ? *e.distance_m : (e.close ? rng_.uniform(10, 15) : e.far ? rng_.uniform(40, 55) : rng_.uniform(22, 40));
      d += stack_rank(i) * rng_.uniform(10, 14);
      v.x = rel_back(e.rel) ? -d : d;
    } else {
      crossing(i, /*waits=*/e.maneuver == Maneuver::kStationary || e.trend == Trend::kStopping);
    }
  }

  /// Moves a vehicle placed by default along its lane until it is 7 m clear of every vehicle
  /// placed before it (two vehicles never start on top of each other).
  void keep_clear(int i, double direction) {
    V& v = vs_[static_cast<size_t>(i)];
    for (int guard = 0; guard < 64; ++guard) {
      bool clash = false;
      for (size_t j = 0; j < vs_.size(); ++j) {
        if (static_cast<int>(j) == i || !vs_[j].placed || vs_[j].dir != Direction::kParallelSame) continue;
        if (std::abs(vs_[j].y - v.y) < 0.5 * lw_ && std::abs(vs_[j].x - v.x) < 7.0) clash = true;
      }
      if (!clash) return;
      v.x += direction * 8.0;
    }
  }

  void jam_slot(int i) {
    V& v = vs_[static_cast<size_t>(i)];
    // Lanes round-robin (ego lane, left, right, ...), alternately ahead and behind, 7-9 m apart.
    static const int kOrder[] = {0, 1, -1, 2, -2, 3, -3};
    int slot = 0;
    for (int j = 1; j < i; ++j) slot += vs_[static_cast<size_t>(j)].jam && vs_[static_cast<size_t>(j)].e.rel == Rel::kNone ? 1 : 0;
    int lane = 0;
    int n_lanes = 0;
    for (int l : kOrder) {
      if (l <= S_ - L_ && l >= -(L_ - 1)) ++n_lanes;
    }
    int k = 0;
    for (int l : kOrder) {
      if (l > S_ - L_ || l < -(L_ - 1)) continue;
      if (k == slot % std::max(n_lanes, 1)) lane = l;
      ++k;
    }
    const int depth = slot / std::max(n_lanes, 1);
    const bool ahead = depth % 2 == 0;
    const int rank = depth / 2 + 1;
    v.lane = lane;
    v.y = lane_y(lane);
    v.x = (ahead ? 1 : -1) * rank * rng_.uniform(7, 9) + (lane != 0 ? rng_.uniform(-2, 2) : 0);
  }

  // A vehicle on the crossing road: it passes the ego's road at t_pass, or (waits) stops before it.
  void crossing(int i, bool waits) {
    V& v = vs_[static_cast<size_t>(i)];
    if (x_int_ < 0) x_int_ = rng_.uniform(12, 30);
    const bool down = v.dir == Direction::kPerpendicularDown;  // from the left, moving -y
    v.x = down ? down_x(1) : up_x(1);
    profile(i);
    if (waits) {
      // Stops before the ego's road: from the right at its right edge, from the left beyond the
      // opposite lanes.
      const double stop_y = down ? (S_ - L_ + 0.5 + O_) * lw_ + 1.5 : -((L_ - 0.5) * lw_ + 1.5);
      const double run = v.e.maneuver == Maneuver::kStationary ? 0.0 : travelled(v.v, times_.back());
      v.y = down ? stop_y + run : stop_y - run;
      return;
    }
    // It reaches the ego's road at 1.2-2.2 s, starting at least 40 degrees off the ego's heading
    // (clearly front left / front right, not front).
    const double t_pass = rng_.uniform(1.2, 2.2) * o_.sample_interval_s;
    double s = travelled(v.v, t_pass);
    const double ahead = std::max(v.x - ego().x, 0.0);
    s = std::max(s, 0.9 * ahead + 2.0);
    v.y = down ? s : -s;
  }

  bool apply_actor_template(int i, const InteractionMention& im) {
    V& v = vs_[static_cast<size_t>(i)];
    Entity& e = v.e;
    const int b = im.other;
    if (b < 0) return false;
    V& B = vs_[static_cast<size_t>(b)];
    if (!B.speeds_done) profile(b);
    switch (im.kind) {
      case Interaction::kOvertake: {
        if (v.dir != Direction::kParallelSame || B.dir != Direction::kParallelSame) return false;
        // Starts 7-10 m behind the overtaken vehicle in its lane, and ends 7-11 m ahead of it.
        // From the next lane it starts closer, at a bearing of 135-145 deg from the overtaken
        // vehicle's heading: its start region is then the back sector of that side (with 6
        // regions back left / back right), so the codes say which side it passes on; 7-10 m
        // behind it would read as plain "back".
        v.y = lane_y(v.lane);
        const double dy = std::fabs(v.y - B.y);
        const double start = e.distance_m   ? *e.distance_m
                             : dy > 0.5 * lw_ ? dy / std::tan(rng_.uniform(35, 45) * kPi / 180)
                                              : rng_.uniform(7, 10);
        const double end = rng_.uniform(7, 11);
        v.x = B.x - start;
        if (!e.speed_mps) {
          const double need = travelled(B.v, t4_) + start + end;
          const double v0 = clip_speed(need / t4_);
          v.e.speed_mps = v0;
          v.speeds_done = false;
          v.accelerating_lc = true;
          Trend keep = e.trend;
          if (keep == Trend::kSpeedUp) e.trend = Trend::kUnknown;  // the solved speed already passes
          profile(i);
          e.trend = keep;
          e.speed_mps.reset();
        } else {
          profile(i);
        }
        return true;
      }
      case Interaction::kFollow: {
        if (v.dir != B.dir) return false;
        const double gap = e.distance_m ? *e.distance_m : (e.close ? rng_.uniform(6, 9.5) : rng_.uniform(10, 18));
        if (v.dir == Direction::kParallelSame) {
          v.x = B.x - gap;
          v.y = lane_y(v.lane);
        } else {
          v.x = B.x + gap;
          v.y = B.y;
        }
        if (!e.speed_mps && e.trend == Trend::kUnknown && e.speed_class == SpeedClass::kUnknown) {
          v.v = B.v;
          v.speeds_done = true;
          if (e.maneuver == Maneuver::kUnknown && is_turn(B.e.maneuver)) e.maneuver = B.e.maneuver;
        } else {
          profile(i);
        }
        return true;
      }
      case Interaction::kMerge:
      case Interaction::kCutIn: {
        if (v.dir != Direction::kParallelSame || B.dir != Direction::kParallelSame || i == kEgo) return false;
        const bool cut = im.kind == Interaction::kCutIn;
        const bool behind = im.behind;
        const double dx = e.distance_m ? std::sqrt(std::max(*e.distance_m * *e.distance_m - lw_ * lw_, 0.25))
                                       : (cut ? rng_.uniform(1.5, 3.0) : rng_.uniform(3.0, 5.0));
        v.x = B.x + (behind ? -dx : dx);
        v.y = lane_y(v.lane);
        if (!e.speed_mps && e.speed_class == SpeedClass::kUnknown) {
          const double dv = cut ? rng_.uniform(1.5, 2.5) : rng_.uniform(1.5, 2.5);
          const double vb = travelled(B.v, t4_) / t4_;
          v.e.speed_mps = clip_speed(std::max(1.0, vb + (behind ? -dv : dv)));
          profile(i);
          v.e.speed_mps.reset();
        } else {
          profile(i);
        }
        return true;
      }
      case Interaction::kYield: {
        const bool crossing_v = v.dir == Direction::kPerpendicularUp || v.dir == Direction::kPerpendicularDown;
        if (crossing_v && has_int_) {
          crossing(i, true);
          return true;
        }
        return false;
      }
      case Interaction::kRearEnd: {
        if (v.dir != B.dir || v.dir != Direction::kParallelSame) return false;
        // B brakes suddenly; v comes from behind faster and ends 0.5-1.5 m behind it, stopped.
        const SpeedKnots shape{1, 1, 0.85, 0.35, 0, 0};
        const double vb0 = B.v[0];
        double v0 = e.speed_mps ? clip_speed(*e.speed_mps) : clip_speed(vb0 + rng_.uniform(3, 5));
        double s_shape = path_length(shape, times_, t4_);
        const double gap_end = rng_.uniform(0.5, 1.5);
        const double sb = travelled(B.v, t4_);
        double start_gap;
        if (e.distance_m) {
          start_gap = *e.distance_m;
          if (!e.speed_mps) v0 = clip_speed((start_gap + sb - gap_end) / s_shape);
        } else {
          start_gap = std::max(3.0, v0 * s_shape - sb + gap_end);
        }
        for (size_t k = 0; k < v.v.size(); ++k) v.v[k] = clip_speed(v0 * shape[k]);
        v.speeds_done = true;
        v.x = B.x - start_gap;
        v.y = lane_y(v.lane);
        return true;
      }
      case Interaction::kCross: {
        const bool crossing_v = v.dir == Direction::kPerpendicularUp || v.dir == Direction::kPerpendicularDown;
        if (!crossing_v) return false;
        bool waits = e.maneuver == Maneuver::kStationary || e.trend == Trend::kStopping;
        for (const auto& x : ints_) waits = waits || (x.kind == Interaction::kYield && x.actor == i);
        crossing(i, waits);
        return true;
      }
    }
    return false;
  }

  bool apply_other_template(int i, const InteractionMention& im) {
    V& v = vs_[static_cast<size_t>(i)];
    Entity& e = v.e;
    const int a = im.actor;
    V& A = vs_[static_cast<size_t>(a)];
    switch (im.kind) {
      case Interaction::kOvertake: {
        if (a != kEgo || v.dir != Direction::kParallelSame) return false;
        // The ego overtakes v: v ahead in the ego's lane, slow enough that the ego ends 6-10 m
        // ahead of it.
        const double start = e.distance_m ? *e.distance_m : (e.close ? rng_.uniform(8, 11) : rng_.uniform(10, 18));
        const double end = rng_.uniform(6, 10);
        v.x = start;
        v.y = lane_y(v.lane);
        if (!e.speed_mps && e.trend == Trend::kUnknown) {
          double vb = (travelled(A.v, t4_) - start - end) / t4_;
          if (vb < 1.5) {
            // The ego is too slow to pass: raise its speeds (they are not stated).
            const double add = 1.5 - vb;
            if (!A.e.speed_mps) {
              for (double& s : A.v) s = clip_speed(s + add);
            }
            vb = 1.5;
          }
          v.v.fill(clip_speed(vb));
          v.speeds_done = true;
        } else {
          profile(i);
        }
        return true;
      }
      case Interaction::kFollow: {
        if (a != kEgo || v.dir != Direction::kParallelSame) return false;
        // The ego follows v: v ahead in the ego's lane at the ego's speed.
        const double gap = e.distance_m ? *e.distance_m : (A.e.close || e.close ? rng_.uniform(6, 9.5) : rng_.uniform(10, 18));
        v.x = gap;
        v.y = lane_y(v.lane);
        if (!e.speed_mps && e.trend == Trend::kUnknown && e.speed_class == SpeedClass::kUnknown) {
          v.v = A.v;
          v.speeds_done = true;
        } else {
          profile(i);
        }
        return true;
      }
      case Interaction::kMerge:
      case Interaction::kCutIn: {
        if (a != kEgo || v.dir != Direction::kParallelSame) return false;
        // The ego moves into v's lane ahead of it (v behind, a little slower) or behind it.
        const double dx = e.distance_m ? *e.distance_m : rng_.uniform(4, 8);
        v.x = im.behind ? dx : -dx;
        v.y = lane_y(v.lane);
        if (!e.speed_mps && e.trend == Trend::kUnknown) {
          const double ve = travelled(A.v, t4_) / t4_;
          v.v.fill(clip_speed(std::max(1.0, ve + (im.behind ? 1.0 : -1.0) * rng_.uniform(1.0, 2.0))));
          v.speeds_done = true;
        } else {
          profile(i);
        }
        return true;
      }
      case Interaction::kRearEnd: {
        if (a != kEgo || v.dir != Direction::kParallelSame) return false;
        // The ego runs into v from behind: v brakes suddenly, the ego (faster, not stated)
        // closes the gap and stops 0.5-1.5 m behind it.
        profile(i);
        const SpeedKnots shape{1, 1, 0.85, 0.35, 0, 0};
        if (!A.e.speed_mps) {
          const double v0 = clip_speed(std::max(A.v[0], v.v[0] + rng_.uniform(3, 5)));
          for (size_t k = 0; k < A.v.size(); ++k) A.v[k] = clip_speed(v0 * shape[k]);
        }
        const double gap_end = rng_.uniform(0.5, 1.5);
        v.x = e.distance_m ? *e.distance_m : std::max(3.0, travelled(A.v, t4_) - travelled(v.v, t4_) + gap_end);
        v.y = lane_y(v.lane);
        return true;
      }
      case Interaction::kYield: {
        // v is the one yielded to: it crosses (or passes) while the actor waits.
        if (im.behind) return false;  // a merging vehicle: its merge template places it
        if (v.dir == Direction::kPerpendicularUp || v.dir == Direction::kPerpendicularDown) {
          crossing(i, false);
          return true;
        }
        if (v.dir == Direction::kParallelOpposite) {
          profile(i);
          v.lane = 1;
          v.y = opposite_y(1);
          // Passes the actor at about t = 1.5-2.5 s.
          const double t_pass = rng_.uniform(1.5, 2.5) * o_.sample_interval_s;
          v.x = e.distance_m ? *e.distance_m : A.x + travelled(v.v, t_pass) + travelled(A.v, t_pass);
          return true;
        }
        return false;
      }
      default: return false;
    }
  }

  void manoeuvres(int i) {
    V& v = vs_[static_cast<size_t>(i)];
    const Entity& e = v.e;
    const double T = o_.sample_interval_s;
    int c = change_dir(e.maneuver);
    if (c != 0) {
      LaneChange lc;
      lc.direction = c;
      lc.width_m = lw_;
      if (v.role == "cut-in") {
        lc.t0_s = 0.4 * T;
        lc.t1_s = 1.8 * T;
      } else if (v.role == "overtake" && e.returns_to_lane) {
        // Passes first, then cuts back in.
        lc.t0_s = 2.4 * T;
        lc.t1_s = 3.8 * T;
      } else if (v.role == "overtake") {
        lc.t0_s = 0.2 * T;
        lc.t1_s = 1.6 * T;
      } else {
        lc.t0_s = rng_.uniform(0.4, 0.9) * T;
        lc.t1_s = lc.t0_s + rng_.uniform(1.6, 2.2) * T;
      }
      v.lcs.push_back(lc);
    }
    if (is_turn(e.maneuver)) {
      int t = e.maneuver == Maneuver::kTurnLeft ? 1 : e.maneuver == Maneuver::kTurnRight ? -1 : 0;
      if (t == 0) {
        t = 1;
        note(format("%s turns; the text does not say which way: left", e.label.c_str()));
        v.e.maneuver = Maneuver::kTurnLeft;
      }
      v.turn = t;
    }
  }

  // ---- 7. Build ---------------------------------------------------------------------------------

  /// Rows: the ego first; "vehicle k" / "Vk" in row k where it can be; the others in the order
  /// the text introduced them.
  std::vector<size_t> row_order() const {
    const size_t n = vs_.size();
    std::vector<size_t> row(n, n);  // row -> vehicle
    std::vector<bool> used(n, false);
    row[0] = 0;
    used[0] = true;
    for (size_t i = 1; i < n; ++i) {
      const int k = vs_[i].e.number;
      if (k >= 2 && static_cast<size_t>(k - 1) < n && row[static_cast<size_t>(k - 1)] == n) {
        row[static_cast<size_t>(k - 1)] = i;
        used[i] = true;
      }
    }
    size_t next = 1;
    for (size_t i = 1; i < n; ++i) {
      if (used[i]) continue;
      while (next < n && row[next] != n) ++next;
      row[next] = i;
    }
    return row;
  }

  Plan build() {
    Plan p;
    p.map.same_direction_lanes = S_;
    p.map.opposite_lanes = O_;
    p.map.perpendicular_up_lanes = has_int_ ? up_ : 0;
    p.map.perpendicular_down_lanes = has_int_ ? down_ : 0;
    p.map.ego_lane = L_;
    p.map.intersection_distance = codes::kNoIntersection;
    if (has_int_) {
      if (x_int_ < 0) x_int_ = rng_.uniform(12, 40);
      p.map.intersection_distance = codes::distance_bin(x_int_, o_.intersection_distance_gap_m, o_.distance_range_m);
      p.junction_arms = d_.map.arms;
    }
    for (size_t i : row_order()) {
      V& v = vs_[i];
      SketchVehicle s;
      s.start = {v.x, v.y};
      switch (v.dir) {
        case Direction::kParallelSame: s.heading_rad = 0; break;
        case Direction::kParallelOpposite: s.heading_rad = kPi; break;
        case Direction::kPerpendicularUp: s.heading_rad = kPi / 2; break;
        case Direction::kPerpendicularDown: s.heading_rad = -kPi / 2; break;
      }
      s.speed = v.v;
      s.lane_changes = v.lcs;
      if (v.turn != 0) {
        s.turn = v.turn;
        const bool left = v.turn > 0;
        s.turn_radius_m = left ? 10.0 : 6.0;
        // Arc start: so that the turn ends on the crossing road's lane of the new direction.
        const Vec2 u{std::cos(s.heading_rad), std::sin(s.heading_rad)};
        const double to_centre = has_int_ ? dot(Vec2{x_int_, 0} - s.start, u) : 20.0;
        s.turn_start_m = std::max(0.0, to_centre + (left ? 0.5 * lw_ - s.turn_radius_m : -0.5 * lw_ - s.turn_radius_m));
        if (v.dir == Direction::kPerpendicularUp || v.dir == Direction::kPerpendicularDown) {
          s.turn_start_m = std::max(0.0, std::abs(v.y) - s.turn_radius_m);
        }
        const double reach = path_length(v.v, times_, times_.back());
        if (reach < s.turn_start_m + s.turn_radius_m * kPi / 4) {
          note(format("%s: at these speeds the turn does not complete within the %.0f s window", v.e.label.c_str(),
                      times_.back()));
        }
      }
      // Trajectory type.
      TrajectoryType type = TrajectoryType::kStraight;
      const bool all_zero = std::all_of(v.v.begin(), v.v.end(), [&](double x) { return codes::speed_bin(x, o_) == 0; });
      const bool stationary = v.e.maneuver == Maneuver::kStationary && !v.e.proceeds_after;
      if (stationary || (all_zero && v.v[0] < 1e-6 && v.v.back() < 1e-6 && v.lcs.empty() && v.turn == 0)) {
        type = TrajectoryType::kStop;
        s.speed = SpeedKnots{};
        s.lane_changes.clear();
        s.turn = 0;
      } else if (v.turn > 0) {
        type = TrajectoryType::kLeftTurn;
      } else if (v.turn < 0) {
        type = TrajectoryType::kRightTurn;
      } else if (!v.lcs.empty()) {
        type = v.lcs.back().direction > 0 ? TrajectoryType::kLeftLaneChange : TrajectoryType::kRightLaneChange;
      }
      p.vehicles.push_back(s);
      p.types.push_back(type);
      p.labels.push_back(v.e.label.empty() ? (i == 0 ? "the ego" : "vehicle") : v.e.label);
    }
    p.notes = notes_;
    p.impossible = impossible_;
    return p;
  }
};

}  // namespace

Plan plan_scene(const Description& d, const codes::CodeOptions& options, const InterpretOptions& interpret) {
  Planner p(d, options, interpret);
  return p.run();
}

}  // namespace itraj::text::detail
