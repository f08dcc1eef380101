// Planner phase 4. Roles: the placements and manoeuvres of each interaction template
// (planner_state.h).
#include "planner.h"

#include <algorithm>
#include <map>
#include <cmath>
#include <functional>

#include "interacttraj/core/error.h"
#include "planner_state.h"

namespace itraj::text::detail {

void Planner::set_rel(Entity& e, Rel r, int ref) {
  if (e.rel == Rel::kNone) {
    e.rel = r;
    e.ref = ref;
  }
}

void Planner::set_man(Entity& e, Maneuver m) {
  if (e.maneuver == Maneuver::kUnknown) e.maneuver = m;
}

void Planner::set_trend(Entity& e, Trend t) {
  if (e.trend == Trend::kUnknown) e.trend = t;
}

void Planner::roles() {
  for (const auto& im : st_.interactions) {
    const int a = im.actor, b = im.other;
    Entity& A = st_.vehicles[static_cast<size_t>(a)].e;
    switch (im.kind) {
      case Interaction::kOvertake: {
        Entity& B = st_.vehicles[static_cast<size_t>(b)].e;
        // The side: stated, else the lane the overtaker is in ("a taxi in the lane to my right overtakes
        // me"), else the left.
        int lane_side = 0;
        if (a != kEgo && b == kEgo && A.lane_offset && *A.lane_offset != 0 && !is_outermost_lane(*A.lane_offset))
          lane_side = *A.lane_offset > 0 ? 1 : -1;
        if (a != kEgo && b == kEgo && lane_side == 0 && (rel_left(A.rel) || rel_right(A.rel)) && A.ref == kEgo)
          lane_side = rel_left(A.rel) ? 1 : -1;
        const int side = im.side != 0 ? im.side : A.side_hint != 0 ? A.side_hint : lane_side != 0 ? lane_side : 1;
        if (st_.vehicles[static_cast<size_t>(b)].dir != Direction::kParallelSame ||
            st_.vehicles[static_cast<size_t>(a)].dir != Direction::kParallelSame) {
          // An oncoming vehicle "passes": nothing to overtake; it just goes by.
          break;
        }
        // "passes a van parked in the right lane", "overtakes two slower cars in the right lane",
        // "drives past a saloon stopped on the right": the overtaken vehicle is already in the next lane,
        // so the ego passes it in its own lane (no lane change), on the side away from it.
        const bool b_in_other_lane = a == kEgo && !is_change(A.maneuver) &&
                                     ((B.lane_offset && *B.lane_offset != 0 && !is_outermost_lane(*B.lane_offset)) ||
                                      ((rel_left(B.rel) || rel_right(B.rel)) && B.ref == kEgo && !B.lane_offset));
        if (b_in_other_lane) {
          set_man(A, Maneuver::kStraight);
          if (B.speed_class == SpeedClass::kUnknown && !B.speed_mps && B.maneuver != Maneuver::kStationary)
            B.speed_class = SpeedClass::kSlow;
          note(format("overtake: %s passes %s, which is in the next lane, without changing lanes", A.label.c_str(),
                      B.label.c_str()));
        } else if (a == kEgo) {
          set_man(A, side > 0 ? Maneuver::kChangeLeft : Maneuver::kChangeRight);
          set_trend(A, Trend::kSpeedUp);
          st_.vehicles[0].accelerating_lc = true;
          set_rel(B, Rel::kAhead, kEgo);
          if (!B.lane_offset && B.rel == Rel::kAhead) B.lane_offset = 0;
          if (B.speed_class == SpeedClass::kUnknown && !B.speed_mps) B.speed_class = SpeedClass::kSlow;
          note(format("overtake: %s starts behind %s in its lane, changes lanes to the %s and passes it",
                      A.label.c_str(), B.label.c_str(), side > 0 ? "left" : "right"));
        } else {
          PlannedVehicle& va = st_.vehicles[static_cast<size_t>(a)];
          va.accelerating_lc = true;
          if (is_change(A.maneuver)) {
            set_rel(A, Rel::kBehind, b);
            if (!A.lane_offset)
              A.lane_offset = b == kEgo ? 0 : st_.vehicles[static_cast<size_t>(b)].e.lane_offset.value_or(0);
            if (A.maneuver == Maneuver::kChangeAny)
              A.maneuver = side > 0 ? Maneuver::kChangeLeft : Maneuver::kChangeRight;
          } else {
            set_rel(A, side > 0 ? Rel::kBackLeft : Rel::kBackRight, b);
            // "A car behind it overtakes it" without a lane change: it passes in the next lane
            // on `side`, not through the overtaken vehicle's own lane.
            if (A.rel == Rel::kBehind && !A.lane_offset) {
              A.lane_offset = (b == kEgo ? 0 : st_.vehicles[static_cast<size_t>(b)].e.lane_offset.value_or(0)) + side;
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
        Entity& B = st_.vehicles[static_cast<size_t>(b)].e;
        // "I tail a truck at 50 km/h": the leader, with no speed of its own, drives at the follower's
        // steady speed (not at one that changes: "slows from 50 to 20 km/h" says nothing of the
        // leader's speed).
        // ("stuck behind a learner at 20 mph; it overtakes, accelerating to 35 mph": a follower that then
        // overtakes shares the leader's speed until it pulls out.)
        bool overtakes_after = false;
        for (const auto& o : st_.interactions)
          overtakes_after = overtakes_after || (o.kind == Interaction::kOvertake && o.actor == a && o.other == b);
        if (b != kEgo && A.speed_mps &&
            (A.trend == Trend::kUnknown || A.trend == Trend::kConstant || overtakes_after) && !B.speed_mps &&
            B.speed_class == SpeedClass::kUnknown && (B.trend == Trend::kUnknown || B.trend == Trend::kConstant) &&
            B.same_speed_as < 0 && B.maneuver != Maneuver::kStationary) {
          B.speed_mps = A.speed_mps;
          if (A.trend == Trend::kConstant || overtakes_after) B.trend = Trend::kConstant;
        }
        // "... it follows us into the new lane": the follower changes lanes as the leader does.
        if (A.copies_lane_change && is_turn(B.maneuver) &&
            (A.maneuver == Maneuver::kUnknown || A.maneuver == Maneuver::kStraight)) {
          A.maneuver = B.maneuver;  // "follows them round the corner"
          note(format("%s follows %s round its turn: the same turn", A.label.c_str(), B.label.c_str()));
        }
        if (A.copies_lane_change && is_change(B.maneuver) &&
            (A.maneuver == Maneuver::kUnknown || A.maneuver == Maneuver::kStraight)) {
          A.maneuver = B.maneuver;
          note(format("%s follows %s into its new lane: the same lane change", A.label.c_str(), B.label.c_str()));
        }
        set_rel(A, Rel::kBehind, b);
        if (!A.lane_offset && b != kEgo) {
          const Entity& B = st_.vehicles[static_cast<size_t>(b)].e;
          if (B.lane_offset) A.lane_offset = B.lane_offset;
        } else if (!A.lane_offset) {
          A.lane_offset = 0;
        }
        break;
      }
      case Interaction::kMerge:
      case Interaction::kCutIn: {
        const bool cut = im.kind == Interaction::kCutIn;
        PlannedVehicle& va = st_.vehicles[static_cast<size_t>(a)];
        if (va.dir != Direction::kParallelSame ||
            (b >= 0 && st_.vehicles[static_cast<size_t>(b)].dir != Direction::kParallelSame)) {
          note(format("'%s': only vehicles driving in the same direction merge or cut in; ignored", im.phrase.c_str()));
          impossible(
              A.label, "merge_same_direction",
              format("'%s': a merge or cut-in needs both vehicles in the same direction; ignored", im.phrase.c_str()));
          break;
        }
        if (b < 0) {
          // Merging onto a road / into the next lane with nobody named.
          // "we merge right into the next lane": the stated direction of the move; else from the side of
          // its ramp.
          const int dir = im.move_dir != 0                     ? im.move_dir
                          : im.side == -1 || A.side_from == -1 ? 1
                                                               : (A.side_from == 1 ? -1 : 1);
          set_man(A, dir > 0 ? Maneuver::kChangeLeft : Maneuver::kChangeRight);
          if (a != kEgo && !A.lane_offset && st_.vehicles[static_cast<size_t>(a)].dir == Direction::kParallelSame) {
            A.lane_offset = -dir;  // it comes from the lane on the other side of its move
          }
          note(format("%s merges: a lane change to the %s", A.label.c_str(), dir > 0 ? "left" : "right"));
          break;
        }
        Entity& B = st_.vehicles[static_cast<size_t>(b)].e;
        // `side`: where A comes from, seen from B; for the ego as A, where B is, seen from the ego (so the
        // side the ego comes from, its ramp's, is the other one: "we come down the on-ramp and merge
        // behind a truck" puts the truck on the left).
        const int from = a == kEgo ? -1 : 1;
        int side = im.side != 0 ? im.side : from * A.side_from;
        if (side == 0 && A.lane_offset && *A.lane_offset != 0) side = *A.lane_offset > 0 ? 1 : -1;
        if (side == 0 && rel_left(A.rel)) side = 1;
        if (side == 0 && rel_right(A.rel)) side = -1;
        // "two cars, one on each side, both cut in": each from the side it was given.
        if (side == 0 && a != kEgo && A.side_hint != 0) side = A.side_hint;
        if (side == 0 && st_.text.map.ramp_side != 0) side = from * st_.text.map.ramp_side;
        if (side == 0) {
          side = cut ? 1 : -1;
          note(format("%s %s from the %s (the text does not say which side)", A.label.c_str(),
                      cut ? "cuts in" : "merges", side > 0 ? "left" : "right"));
        }
        if (a == kEgo) {
          set_man(A, side > 0 ? Maneuver::kChangeLeft : Maneuver::kChangeRight);
          // The ego moves into B's lane, ahead of it (or behind it).
          if (!B.lane_offset) B.lane_offset = side;
          set_rel(B,
                  im.behind ? (side > 0 ? Rel::kFrontLeft : Rel::kFrontRight)
                            : (side > 0 ? Rel::kBackLeft : Rel::kBackRight),
                  kEgo);
          st_.vehicles[0].accelerating_lc = cut;
        } else {
          if (!A.lane_offset) A.lane_offset = (b == kEgo ? 0 : B.lane_offset.value_or(0)) + side;
          set_man(A, side > 0 ? Maneuver::kChangeRight : Maneuver::kChangeLeft);
          if (A.maneuver == Maneuver::kChangeAny)
            A.maneuver = side > 0 ? Maneuver::kChangeRight : Maneuver::kChangeLeft;
          set_rel(A,
                  im.behind ? (side > 0 ? Rel::kBackLeft : Rel::kBackRight)
                            : (side > 0 ? Rel::kFrontLeft : Rel::kFrontRight),
                  b);
          va.accelerating_lc = !im.behind;
          va.role = cut ? "cut-in" : (im.behind ? "merge-behind" : "merge");
        }
        break;
      }
      case Interaction::kYield: {
        if (b < 0) break;
        PlannedVehicle& vb = st_.vehicles[static_cast<size_t>(b)];
        const bool crossing = vb.dir == Direction::kPerpendicularUp || vb.dir == Direction::kPerpendicularDown;
        const bool a_crossing = st_.vehicles[static_cast<size_t>(a)].dir == Direction::kPerpendicularUp ||
                                st_.vehicles[static_cast<size_t>(a)].dir == Direction::kPerpendicularDown;
        if (im.behind) {
          set_trend(A, Trend::kSlowDown);  // lets a merging vehicle in
        } else if (crossing || a_crossing) {
          if (A.maneuver != Maneuver::kStationary && !is_turn(A.maneuver)) set_trend(A, Trend::kStopping);
          if (is_turn(A.maneuver)) set_trend(A, Trend::kSlowDown);
          st_.vehicles[static_cast<size_t>(a)].role = "yield";
          note(format("yield: %s stops before the intersection while %s crosses", A.label.c_str(), label(b).c_str()));
        } else if (vb.dir == Direction::kParallelOpposite) {
          // (A turn that waits first, "waits for them to pass first", starts from its wait.)
          if (A.maneuver != Maneuver::kStationary && !(is_turn(A.maneuver) && A.proceeds_after))
            set_trend(A, is_turn(A.maneuver) ? Trend::kSlowDown : Trend::kStopping);
          st_.vehicles[static_cast<size_t>(a)].role = "yield";
          note(format("yield: %s slows down and waits while %s passes on the other side", A.label.c_str(),
                      label(b).c_str()));
        } else {
          set_trend(A, Trend::kSlowDown);
        }
        break;
      }
      case Interaction::kRearEnd: {
        Entity& B = st_.vehicles[static_cast<size_t>(b)].e;
        if (a == kEgo) {
          set_rel(B, Rel::kAhead, kEgo);
          if (!B.lane_offset) B.lane_offset = 0;
        }
        set_rel(A, Rel::kBehind, b);
        if (!A.lane_offset) A.lane_offset = b == kEgo ? 0 : B.lane_offset.value_or(0);
        // A stopped vehicle ("rear-ended while it is stopped at a red light") stays stopped.
        if ((B.trend == Trend::kUnknown || B.trend == Trend::kSlowDown) && B.maneuver != Maneuver::kStationary)
          B.trend = Trend::kSuddenBrake;
        st_.vehicles[static_cast<size_t>(a)].role = "rear-end";
        note(format("rear-end: %s brakes suddenly and %s, faster behind it, runs into it and stops", B.label.c_str(),
                    A.label.c_str()));
        break;
      }
      case Interaction::kCross: {
        PlannedVehicle& va = st_.vehicles[static_cast<size_t>(a)];
        if (va.dir != Direction::kPerpendicularUp && va.dir != Direction::kPerpendicularDown) break;
        // Rule: a vehicle passing in front of the ego makes the ego stop and wait, unless the
        // text gives the ego its own action or the crossing vehicle yields.
        bool crosser_yields = false;
        for (const auto& x : st_.interactions)
          crosser_yields = crosser_yields || (x.kind == Interaction::kYield && x.actor == a);
        Entity& E = st_.vehicles[0].e;
        if (!crosser_yields && E.maneuver == Maneuver::kUnknown && E.trend == Trend::kUnknown) {
          E.trend = Trend::kStopping;
          st_.vehicles[0].role = "yield";
          note(format("rule: %s passes in front of the ego, so the ego stops and waits for it", A.label.c_str()));
        }
        va.role = va.role.empty() ? "cross" : va.role;
        break;
      }
    }
  }
  // Crossing vehicles with no interaction still pass in front of the ego (same rule).
  for (size_t i = 1; i < st_.vehicles.size(); ++i) {
    PlannedVehicle& v = st_.vehicles[i];
    const bool crossing = v.dir == Direction::kPerpendicularUp || v.dir == Direction::kPerpendicularDown;
    bool involved = false;
    for (const auto& im : st_.interactions)
      involved = involved || im.actor == static_cast<int>(i) || im.other == static_cast<int>(i);
    if (crossing && !involved && v.e.maneuver != Maneuver::kStationary) {
      Entity& E = st_.vehicles[0].e;
      if (E.maneuver == Maneuver::kUnknown && E.trend == Trend::kUnknown && st_.vehicles[0].role.empty()) {
        E.trend = Trend::kStopping;
        st_.vehicles[0].role = "yield";
        note(format("rule: %s crosses in front of the ego, so the ego stops and waits for it", v.e.label.c_str()));
      }
      v.role = "cross";
    }
  }
  // "Our light is red": the ego waits, unless the text gives it its own action.
  Entity& E0 = st_.vehicles[0].e;
  if (st_.text.map.ego_red_light && E0.maneuver == Maneuver::kUnknown && E0.trend == Trend::kUnknown && !E0.speed_mps) {
    E0.maneuver = Maneuver::kStationary;
    note("the ego's light is red: it waits");
  }
  // "We're third in line", "first in line": a queue stands, unless the text gives the ego its own action.
  if (st_.text.map.queue_position >= 1 && E0.maneuver == Maneuver::kUnknown && E0.trend == Trend::kUnknown &&
      !E0.speed_mps && !E0.moves) {
    E0.maneuver = Maneuver::kStationary;
    note("the ego is in a queue: it waits");
  }
  // "A queue of five cars waits behind the AV at the lights": a standing queue (two or more of one group)
  // right behind the ego in its lane at a junction has the ego at its head, waiting too, unless the text
  // gives the ego its own action.
  if (st_.text.map.intersection && E0.maneuver == Maneuver::kUnknown && E0.trend == Trend::kUnknown && !E0.speed_mps &&
      !E0.moves && E0.speed_class == SpeedClass::kUnknown) {
    std::map<int, int> standing_behind;  // group -> members standing right behind the ego
    for (size_t i = 1; i < st_.vehicles.size(); ++i) {
      const Entity& e = st_.vehicles[i].e;
      if (e.group >= 0 && e.maneuver == Maneuver::kStationary && e.rel == Rel::kBehind && e.ref == kEgo &&
          (!e.lane_offset || *e.lane_offset == 0) && st_.vehicles[i].dir == Direction::kParallelSame)
        ++standing_behind[e.group];
    }
    for (const auto& [group, members] : standing_behind) {
      if (members < 2 || E0.maneuver == Maneuver::kStationary) continue;
      E0.maneuver = Maneuver::kStationary;
      note("a queue stands behind the ego at the junction: the ego waits at its head");
    }
  }
  // A queue at a light: vehicles just ahead of or behind a waiting ego, in its lane, with nothing
  // said about their own motion, wait too.
  const bool ego_waits = E0.maneuver == Maneuver::kStationary && !E0.proceeds_after;
  if (ego_waits && (st_.text.map.intersection || st_.text.map.queue_position > 0)) {
    for (size_t i = 1; i < st_.vehicles.size(); ++i) {
      PlannedVehicle& v = st_.vehicles[i];
      Entity& e = v.e;
      bool involved = false;
      for (const auto& im : st_.interactions)
        involved = involved || im.actor == static_cast<int>(i) || im.other == static_cast<int>(i);
      if (involved || v.dir != Direction::kParallelSame || e.maneuver != Maneuver::kUnknown ||
          e.trend != Trend::kUnknown || e.speed_mps || e.speed_class != SpeedClass::kUnknown || e.moves ||
          (e.lane_offset && *e.lane_offset != 0) || !(e.rel == Rel::kAhead || e.rel == Rel::kBehind) || e.ref != kEgo) {
        continue;
      }
      e.maneuver = Maneuver::kStationary;
      note(format("%s queues with the waiting ego: it waits too", e.label.c_str()));
    }
  }
  // The ego in a jam.
  if (st_.text.map.jam) {
    for (PlannedVehicle& v : st_.vehicles) {
      if (v.e.trend == Trend::kUnknown && v.e.maneuver != Maneuver::kStationary) v.e.trend = Trend::kStopAndGo;
    }
  }
}

}  // namespace itraj::text::detail
