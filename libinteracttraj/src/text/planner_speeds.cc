// Planner phase 6. Speeds and positions: the ego first, then every other vehicle by its template
// (planner_state.h).
#include "planner.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "interacttraj/core/error.h"
#include "planner_state.h"

namespace itraj::text::detail {

double Planner::context_speed(const Entity& e) {
  if (e.speed_class == SpeedClass::kSlow) return st_.rng.uniform(2.5, 4.8);
  if (e.speed_class == SpeedClass::kFast) return st_.rng.uniform(15.5, 19.5);
  if (e.speed_class == SpeedClass::kVerySlow) return st_.rng.uniform(0.8, 2.2);
  // "at highway / motorway speed": the code book's top speed bin (at least 20 m/s, 72 km/h).
  if (e.speed_class == SpeedClass::kHighway) return clip_speed(st_.rng.uniform(20.5, 30.0));
  if (e.speed_class == SpeedClass::kModerate) return st_.rng.uniform(8.5, 12.0);
  // In a jam, one that slows down starts in the jam's upper speeds, so that its slowing shows in the bins
  // (2.5 m/s wide: from 1.5-4 m/s a slowing to half stays in bin 0).
  if (st_.text.map.jam) return e.trend == Trend::kSlowDown ? st_.rng.uniform(4.2, 4.9) : st_.rng.uniform(1.5, 4.0);
  if (st_.text.map.highway) return st_.rng.uniform(16.0, 19.5);
  return st_.rng.uniform(8.0, 11.5);
}

SpeedKnots Planner::own_profile(PlannedVehicle& v, double v0) {
  const Entity& e = v.e;
  SpeedKnots m{1, 1, 1, 1, 1, 1};
  switch (e.trend) {
    case Trend::kSlowDown:
      m = {1, 0.8, 0.65, 0.55, 0.5, 0.5};
      break;
    case Trend::kSpeedUp:
      m = {1, 1.15, 1.3, 1.4, 1.5, 1.5};
      break;
    case Trend::kStopping:
      m = e.proceeds_after ? SpeedKnots{1, 0.5, 0.1, 0, 0.35, 0.6} : SpeedKnots{1, 0.6, 0.25, 0, 0, 0};
      break;
    case Trend::kSuddenBrake:
      m = {1, 0.2, 0, 0, 0, 0};
      break;
    case Trend::kStopAndGo:
      m = {0.6, 0.25, 0, 0.4, 0.8, 0.8};
      break;
    default:
      break;
  }
  if (e.trend == Trend::kSlowDown && e.proceeds_after) m = {1, 0.7, 0.5, 0.6, 0.8, 0.9};
  // A start from a standstill ("pulls away", "sets off", "waits, then turns right").
  const bool from_rest = e.trend == Trend::kFromRest ||
                         (e.proceeds_after && e.trend == Trend::kUnknown && e.maneuver != Maneuver::kUnknown &&
                          e.maneuver != Maneuver::kStationary && e.maneuver != Maneuver::kStraight);
  if (from_rest) {
    SpeedKnots s{};
    const SpeedKnots r{0, 0.3, 0.55, 0.75, 0.9, 1.0};
    // "from a standstill ... accelerates to 30 km/h": that speed at the end.
    const double top = e.final_speed_mps ? clip_speed(*e.final_speed_mps) : v0;
    for (size_t k = 0; k < s.size(); ++k) s[k] = clip_speed(top * r[k]);
    return s;
  }
  if (is_turn(e.maneuver)) {
    // Rule: slow down for the turn, re-accelerate after it.
    const SpeedKnots dip = e.trend == Trend::kSlowDown ? SpeedKnots{1, 0.7, 0.45, 0.45, 0.6, 0.75}
                                                       : SpeedKnots{1, 0.75, 0.55, 0.55, 0.75, 0.9};
    if (e.trend == Trend::kUnknown || e.trend == Trend::kConstant || e.trend == Trend::kSlowDown) m = dip;
  }
  // "the van ahead speeds up" with no speed of its own: from low enough that the increase shows.
  if (e.trend == Trend::kSpeedUp && !e.speed_mps && !e.final_speed_mps && e.speed_class == SpeedClass::kUnknown &&
      &v != &st_.vehicles[0] && v0 * 1.5 > st_.options.speed_range_mps)
    v0 = std::max(st_.options.speed_range_mps / 1.5 - 0.5, 0.5 * v0);
  SpeedKnots s{};
  for (size_t k = 0; k < s.size(); ++k) s[k] = v0 * m[k];
  if (e.final_speed_mps) {
    const double vf = clip_speed(*e.final_speed_mps);
    for (size_t k = 0; k < s.size(); ++k) s[k] = v0 + (vf - v0) * std::min(static_cast<double>(k) / 3.0, 1.0);
  }
  if (is_change(e.maneuver) && !v.accelerating_lc && e.trend != Trend::kSpeedUp) {
    // Rule: a lane change shows a deceleration (one speed bin) and the re-acceleration.
    const SpeedKnots dip{0, 0.5, 1, 0.5, 0, 0};
    for (size_t k = 0; k < s.size(); ++k) s[k] = std::max(s[k] - st_.options.speed_gap_mps * dip[k], 0.4 * s[k]);
  }
  for (double& x : s) x = clip_speed(x);
  return s;
}

double Planner::base_speed(PlannedVehicle& v) {
  const Entity& e = v.e;
  if (e.speed_mps) {
    if (*e.speed_mps > st_.options.speed_range_mps) {
      note(
          format("%s: %.1f m/s is above the code book's %.0f m/s; clipped (the prompt: 'the maximum speed should "
                 "not exceed')",
                 e.label.c_str(), *e.speed_mps, st_.options.speed_range_mps));
    }
    return clip_speed(*e.speed_mps);
  }
  return context_speed(e);
}

void Planner::profile(int i) {
  PlannedVehicle& v = st_.vehicles[static_cast<size_t>(i)];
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
  if (i != kEgo && !v.e.speed_mps && v.e.speed_class == SpeedClass::kUnknown && !st_.text.map.jam &&
      v.dir == Direction::kParallelSame && st_.vehicles[0].speeds_done && st_.vehicles[0].v[0] > 0.5) {
    v0 = clip_speed(st_.vehicles[0].v[0] *
                    (rel_back(v.e.rel) ? st_.rng.uniform(0.85, 1.0) : st_.rng.uniform(1.0, 1.15)));
  }
  // "a van keeps pace with us at 70 km/h": a speed stated for a vehicle that matches this one's is this
  // one's too, when this one has none of its own.
  if (!v.e.speed_mps && v.e.speed_class == SpeedClass::kUnknown && v.e.same_speed_as < 0) {
    for (size_t j = 0; j < st_.vehicles.size(); ++j) {
      const Entity& o = st_.vehicles[j].e;
      if (static_cast<int>(j) != i && o.same_speed_as == i && o.speed_mps && o.speed_factor == 1)
        v0 = clip_speed(*o.speed_mps);
    }
  }
  // Relative speeds: faster / slower than / same as another vehicle.
  auto rel_base = [&](int r) -> double {
    if (r < 0 || r >= static_cast<int>(st_.vehicles.size()) || r == i) return -1;
    profile(r);
    return st_.vehicles[static_cast<size_t>(r)].v[0];
  };
  if (!v.e.speed_mps) {
    if (v.e.same_speed_as >= 0 && rel_base(v.e.same_speed_as) >= 0 && v.e.speed_factor != 1) {
      v0 = clip_speed(rel_base(v.e.same_speed_as) * v.e.speed_factor);  // "twice our speed"
    } else if (v.e.same_speed_as >= 0 && rel_base(v.e.same_speed_as) >= 0) {
      v.v = st_.vehicles[static_cast<size_t>(v.e.same_speed_as)].v;
      return;
    }
    const auto& d = v.e.speed_delta_mps;  // "10 km/h faster": that much, else 3-5 m/s
    if (v.e.faster_than >= 0 && rel_base(v.e.faster_than) >= 0)
      v0 = clip_speed(rel_base(v.e.faster_than) + (d ? *d : st_.rng.uniform(3, 5)));
    if (v.e.slower_than >= 0 && rel_base(v.e.slower_than) >= 0) {
      v0 = std::max(1.5, rel_base(v.e.slower_than) - (d ? *d : st_.rng.uniform(3, 5)));
    }
  }
  v.v = own_profile(v, v0);
}

double Planner::x_of_rel(const Entity& e, Rel r, int lane, double dist_default) {
  const double y = std::abs(lane) * st_.lane_width_m;
  double d = e.distance_m ? *e.distance_m : dist_default;
  switch (r) {
    case Rel::kAhead:
      return d;
    case Rel::kBehind:
      return -d;
    case Rel::kLeft:
    case Rel::kRight:
    case Rel::kBeside:
      return st_.rng.uniform(0.3, 1.0);
    case Rel::kFrontLeft:
    case Rel::kFrontRight:
      if (e.distance_m) return std::sqrt(std::max(d * d - y * y, 0.25));
      return std::max(y, st_.lane_width_m) * st_.rng.uniform(0.85, 1.15);
    case Rel::kBackLeft:
    case Rel::kBackRight:
      if (e.distance_m) return -std::sqrt(std::max(d * d - y * y, 0.25));
      return -std::max(y, st_.lane_width_m) * st_.rng.uniform(0.85, 1.15);
    default:
      return d;
  }
}

double Planner::default_gap(const Entity& e) {
  if (e.close) return st_.rng.uniform(6, 9.5);
  if (e.far) return st_.rng.uniform(35, 50);
  return st_.rng.uniform(12, 25);
}

int Planner::stack_rank(int i) const {
  // Rank among vehicles of the same group with the same placement (stacked one after another).
  const PlannedVehicle& v = st_.vehicles[static_cast<size_t>(i)];
  if (v.e.group < 0) return 0;
  int r = 0;
  for (int j = 1; j < i; ++j) {
    const PlannedVehicle& w = st_.vehicles[static_cast<size_t>(j)];
    if (w.e.group == v.e.group && w.e.rel == v.e.rel && w.e.ref == v.e.ref && w.lane == v.lane && w.dir == v.dir) ++r;
  }
  return r;
}

void Planner::speeds_and_positions() {
  // The ego.
  PlannedVehicle& e = ego();
  // Constraints from the ego's partners with stated speeds.
  for (const auto& im : st_.interactions) {
    if (im.actor == kEgo && im.kind == Interaction::kOvertake && im.other > 0 && !e.e.speed_mps) {
      const PlannedVehicle& b = st_.vehicles[static_cast<size_t>(im.other)];
      if (b.e.speed_mps) e.e.speed_mps = clip_speed(*b.e.speed_mps + st_.rng.uniform(4, 6));
    }
    if (im.actor == kEgo && im.kind == Interaction::kFollow && im.other > 0 && !e.e.speed_mps) {
      const PlannedVehicle& b = st_.vehicles[static_cast<size_t>(im.other)];
      if (b.e.speed_mps) e.e.speed_mps = b.e.speed_mps;
    }
  }
  // The ego follows a vehicle whose speeds the text gives ("the car in front pulls away; we
  // follow it"): the ego drives its profile.
  for (const auto& im : st_.interactions) {
    if (im.actor != kEgo || im.kind != Interaction::kFollow || im.other <= 0 || e.e.speed_mps ||
        e.e.trend != Trend::kUnknown || e.e.speed_class != SpeedClass::kUnknown ||
        e.e.maneuver == Maneuver::kStationary) {
      continue;
    }
    PlannedVehicle& b = st_.vehicles[static_cast<size_t>(im.other)];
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
  for (size_t i = 0; i < st_.vehicles.size(); ++i) manoeuvres(static_cast<int>(i));
}

void Planner::ego_intersection() {
  if (!st_.road.has_intersection) return;
  PlannedVehicle& e = ego();
  const double down_w = std::max(st_.road.cross_down_lanes, 1) * st_.lane_width_m;
  if (e.role == "yield") {
    // The ego stops before the crossing road: its stopping distance fixes the intersection.
    if (e.e.maneuver == Maneuver::kStationary) {
      if (!st_.road.intersection_x_explicit) st_.road.intersection_x_m = down_w + 1.5 + st_.rng.uniform(0.5, 3.0);
    } else {
      const double stop_at = e.e.proceeds_after ? travelled(e.v, 3 * st_.options.sample_interval_s)
                                                : travelled(e.v, st_.knot_times.back());
      if (!st_.road.intersection_x_explicit) {
        st_.road.intersection_x_m = stop_at + down_w + 1.5 + st_.rng.uniform(0.3, 1.5);
      } else if (!e.e.speed_mps) {
        const double want = st_.road.intersection_x_m - down_w - 2.0;
        if (want > 1.0 && stop_at > 0.1) {
          const double f = want / stop_at;
          for (double& s : e.v) s = clip_speed(s * f);
        }
      }
    }
    return;
  }
  if (is_turn(e.e.maneuver) && !st_.road.intersection_x_explicit) {
    const bool left = e.e.maneuver != Maneuver::kTurnRight;
    const double r = left ? 10.0 : 6.0;
    const double start = travelled(e.v, st_.rng.uniform(1.0, 1.8) * st_.options.sample_interval_s);
    st_.road.intersection_x_m = std::max(5.0, start + (left ? r - 0.5 * st_.lane_width_m : r + 0.5 * st_.lane_width_m));
    return;
  }
  // "First in line", "at the stop line": the waiting ego is right at the junction.
  if (e.e.maneuver == Maneuver::kStationary && !st_.road.intersection_x_explicit && st_.road.intersection_x_m < 0 &&
      (st_.text.map.ego_at_line || st_.text.map.queue_position == 1)) {
    st_.road.intersection_x_m = down_w + 1.5 + st_.rng.uniform(0.5, 3.0);
  }
  if (st_.road.intersection_x_m < 0) st_.road.intersection_x_m = st_.rng.uniform(12, 40);
  // Rule: slow down when approaching an intersection (going straight, nothing else said).
  // (Not when the text gives the speed it ends at: "from 30 km/h to 45 km/h".)
  if (e.e.trend == Trend::kUnknown && !e.e.final_speed_mps && e.e.maneuver != Maneuver::kStationary &&
      !is_turn(e.e.maneuver) && st_.road.intersection_x_m < travelled(e.v, st_.knot_times.back()) &&
      !st_.text.map.jam && e.v[0] > 0.5) {
    const SpeedKnots dip{1, 0.85, 0.75, 0.8, 0.9, 1};
    const double v0 = e.v[0];
    for (size_t k = 0; k < e.v.size(); ++k) e.v[k] = clip_speed(v0 * dip[k]);
    note("rule: the ego slows down as it drives through the intersection");
  }
}

void Planner::place(int i) {
  PlannedVehicle& v = st_.vehicles[static_cast<size_t>(i)];
  if (v.placed) return;
  v.placed = true;
  Entity& e = v.e;
  const int ref = (e.ref >= 0 && e.ref < static_cast<int>(st_.vehicles.size()) && e.ref != i) ? e.ref : kEgo;
  if (ref != kEgo) place(ref);
  PlannedVehicle& r = st_.vehicles[static_cast<size_t>(ref)];
  if (!r.speeds_done) profile(ref);

  // Templates first: they solve speeds and positions together.
  for (const auto& im : st_.interactions) {
    if (im.actor == i && apply_actor_template(i, im)) return;
  }
  for (const auto& im : st_.interactions) {
    if (im.other == i && apply_other_template(i, im)) return;
  }
  // Generic placement.
  profile(i);
  if (v.dir == Direction::kParallelSame) {
    Rel rel = e.rel;
    int lead_depth = 0;  // the ego's leader's leader: 2, ...
    if (rel == Rel::kNone) {
      if (v.jam) {
        jam_slot(i);
        return;
      }
      rel = v.lane == 0 ? (st_.rng.chance(0.65) ? Rel::kAhead : Rel::kBehind) : (v.lane > 0 ? Rel::kLeft : Rel::kRight);
      // "a car waiting at the lights (ahead of us)": the junction is ahead of the ego, so is a vehicle at it.
      // "we follow a truck, which follows a bus": a vehicle at the head of the ego's chain of leaders is ahead.
      bool leads_ego = false;
      lead_depth = 0;
      for (int cur = kEgo, step = 0; step < 16 && !leads_ego; ++step) {
        int next = -1;
        for (const auto& im : st_.interactions)
          if (im.kind == Interaction::kFollow && im.actor == cur && im.other >= 0 && im.other != cur) next = im.other;
        if (next < 0) break;
        leads_ego = next == i;
        if (leads_ego) lead_depth = step + 1;
        cur = next;
      }
      if (v.lane == 0 && e.at_intersection && st_.text.map.intersection && i != kEgo) {
        rel = Rel::kAhead;
        note(format("%s: at the intersection, so ahead of the ego", e.label.c_str()));
      } else if (v.lane == 0 && leads_ego) {
        rel = Rel::kAhead;
        note(format("%s: the ego follows it (through the vehicles between them), so ahead", e.label.c_str()));
      } else if (v.lane == 0) {
        note(format("%s: the text does not say where it is: %s", e.label.c_str(),
                    rel == Rel::kAhead ? "ahead" : "behind"));
      }
    }
    const int rank = e.rel == Rel::kBeside ? 0 : stack_rank(i);
    const double gap = default_gap(e) + rank * st_.rng.uniform(8, 12);
    v.x = r.x + x_of_rel(e, rel, v.lane - (ref == kEgo ? 0 : r.lane), gap);
    if (lead_depth > 1) v.x += (lead_depth - 1) * 16.0;  // room for the leaders between it and the ego
    // A group side by side, or a group at one stated distance, forms a queue.
    const bool beside = rel == Rel::kLeft || rel == Rel::kRight || rel == Rel::kBeside;
    if ((e.distance_m || beside) && rank > 0) v.x += (rel_back(rel) ? -1 : 1) * rank * st_.rng.uniform(7, 10);
    // "A bus is ahead of us ... the taxi is stuck behind it": behind a vehicle ahead in the ego's lane is
    // between the two (the one ahead moved on when there is no room and the text gives it no distance).
    if (ref != kEgo && rel == Rel::kBehind && v.lane == 0 && r.lane == 0 && r.dir == Direction::kParallelSame &&
        r.x > 0 && !e.distance_m && v.x < 9.0 && st_.vehicles[0].e.maneuver != Maneuver::kChangeAny &&
        change_dir(st_.vehicles[0].e.maneuver) == 0 &&
        std::none_of(st_.interactions.begin(), st_.interactions.end(), [](const auto& im) {
          return im.actor == kEgo && (im.kind == Interaction::kMerge || im.kind == Interaction::kCutIn);
        })) {
      v.x = 9.0;
      if (r.x < v.x + 9.0 && !r.e.distance_m) r.x = v.x + st_.rng.uniform(9, 12);
    }
    v.y = lane_y(v.lane);
    keep_clear(i, rel_back(rel) ? -1.0 : 1.0);
  } else if (v.dir == Direction::kParallelOpposite) {
    v.lane = 1;
    v.y = opposite_y(1);
    double d = e.distance_m ? *e.distance_m
                            : (e.close ? st_.rng.uniform(10, 15)
                               : e.far ? st_.rng.uniform(40, 55)
                                       : st_.rng.uniform(22, 40));
    d += stack_rank(i) * st_.rng.uniform(10, 14);
    v.x = rel_back(e.rel) ? -d : d;
  } else {
    crossing(i, /*waits=*/e.maneuver == Maneuver::kStationary || e.trend == Trend::kStopping);
  }
}

void Planner::keep_clear(int i, double direction) {
  PlannedVehicle& v = st_.vehicles[static_cast<size_t>(i)];
  for (int guard = 0; guard < 64; ++guard) {
    bool clash = false;
    for (size_t j = 0; j < st_.vehicles.size(); ++j) {
      if (static_cast<int>(j) == i || !st_.vehicles[j].placed || st_.vehicles[j].dir != Direction::kParallelSame)
        continue;
      if (std::abs(st_.vehicles[j].y - v.y) < 0.5 * st_.lane_width_m && std::abs(st_.vehicles[j].x - v.x) < 7.0)
        clash = true;
    }
    if (!clash) return;
    v.x += direction * 8.0;
  }
}

void Planner::jam_slot(int i) {
  PlannedVehicle& v = st_.vehicles[static_cast<size_t>(i)];
  // Lanes round-robin (ego lane, left, right, ...), alternately ahead and behind, 7-9 m apart.
  static const int kOrder[] = {0, 1, -1, 2, -2, 3, -3};
  int slot = 0;
  for (int j = 1; j < i; ++j)
    slot +=
        st_.vehicles[static_cast<size_t>(j)].jam && st_.vehicles[static_cast<size_t>(j)].e.rel == Rel::kNone ? 1 : 0;
  int lane = 0;
  int n_lanes = 0;
  for (int l : kOrder) {
    if (l <= st_.road.same_lanes - st_.road.ego_lane && l >= -(st_.road.ego_lane - 1)) ++n_lanes;
  }
  int k = 0;
  for (int l : kOrder) {
    if (l > st_.road.same_lanes - st_.road.ego_lane || l < -(st_.road.ego_lane - 1)) continue;
    if (k == slot % std::max(n_lanes, 1)) lane = l;
    ++k;
  }
  const int depth = slot / std::max(n_lanes, 1);
  const bool ahead = depth % 2 == 0;
  const int rank = depth / 2 + 1;
  v.lane = lane;
  v.y = lane_y(lane);
  v.x = (ahead ? 1 : -1) * rank * st_.rng.uniform(7, 9) + (lane != 0 ? st_.rng.uniform(-2, 2) : 0);
}

void Planner::crossing(int i, bool waits) {
  PlannedVehicle& v = st_.vehicles[static_cast<size_t>(i)];
  if (st_.road.intersection_x_m < 0) st_.road.intersection_x_m = st_.rng.uniform(12, 30);
  const bool down = v.dir == Direction::kPerpendicularDown;  // from the left, moving -y
  v.x = down ? down_x(1) : up_x(1);
  profile(i);
  if (waits) {
    // Stops before the ego's road: from the right at its right edge, from the left beyond the
    // opposite lanes.
    const double stop_y =
        down ? (st_.road.same_lanes - st_.road.ego_lane + 0.5 + st_.road.opposite_lanes) * st_.lane_width_m + 1.5
             : -((st_.road.ego_lane - 0.5) * st_.lane_width_m + 1.5);
    const double run = v.e.maneuver == Maneuver::kStationary ? 0.0 : travelled(v.v, st_.knot_times.back());
    v.y = down ? stop_y + run : stop_y - run;
    return;
  }
  // It reaches the ego's road at 1.2-2.2 s, starting at least 40 degrees off the ego's heading
  // (clearly front left / front right, not front).
  const double t_pass = st_.rng.uniform(1.2, 2.2) * st_.options.sample_interval_s;
  double s = travelled(v.v, t_pass);
  const double ahead = std::max(v.x - ego().x, 0.0);
  s = std::max(s, 0.9 * ahead + 2.0);
  v.y = down ? s : -s;
}

bool Planner::apply_actor_template(int i, const InteractionMention& im) {
  PlannedVehicle& v = st_.vehicles[static_cast<size_t>(i)];
  Entity& e = v.e;
  const int b = im.other;
  if (b < 0) return false;
  PlannedVehicle& B = st_.vehicles[static_cast<size_t>(b)];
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
      double start = e.distance_m                  ? *e.distance_m
                     : dy > 0.5 * st_.lane_width_m ? dy / std::tan(st_.rng.uniform(35, 45) * kPi / 180)
                                                   : st_.rng.uniform(7, 10);
      const double end = st_.rng.uniform(7, 11);
      v.x = B.x - start;
      if (!e.speed_mps) {
        double need = travelled(B.v, st_.last_sample_s) + start + end;
        // "rockets past us at very high speed": a fast overtaker keeps a fast speed (15.5-19.5 m/s, as
        // "fast" anywhere) and starts further back, so that it still ends 7-11 m ahead.
        // "zooms past at highway speed": the same with the top speed bin.
        const bool highway = e.speed_class == SpeedClass::kHighway;
        if ((e.speed_class == SpeedClass::kFast || highway) && !e.distance_m &&
            need / st_.last_sample_s < (highway ? 20.0 : 15.5)) {
          const double vf = highway ? st_.options.speed_range_mps
                                    : std::min(st_.rng.uniform(15.5, 19.5), st_.options.speed_range_mps - 0.3);
          start += vf * st_.last_sample_s - need;
          v.x = B.x - start;
          need = vf * st_.last_sample_s;
        }
        // A truck passing the ego on a highway: when the code book's top speed leaves the overtaker no
        // room, the ego (with no speed of its own in the text) drives slower.
        const double top = st_.options.speed_range_mps - 0.3;
        if (b == kEgo && !B.e.speed_mps && B.e.speed_class == SpeedClass::kUnknown && !B.e.final_speed_mps &&
            need / st_.last_sample_s > top && travelled(B.v, st_.last_sample_s) > 1.0) {
          const double f = std::max(0.6, (top * st_.last_sample_s - start - end) / travelled(B.v, st_.last_sample_s));
          for (double& x : B.v) x *= f;
          need = travelled(B.v, st_.last_sample_s) + start + end;
          note(format("overtake: %s needs more than the code book's top speed to pass; the ego drives slower",
                      e.label.c_str()));
        }
        // "accelerates past us": the speed-up profile that covers the same distance (its initial
        // speed lower); otherwise a constant speed.
        const SpeedKnots speed_up{1, 1.15, 1.3, 1.4, 1.5, 1.5};
        const bool accelerates = e.trend == Trend::kSpeedUp &&
                                 need / travelled(speed_up, st_.last_sample_s) * 1.5 <= st_.options.speed_range_mps;
        const double v0 = clip_speed(need / (accelerates ? travelled(speed_up, st_.last_sample_s) : st_.last_sample_s));
        v.e.speed_mps = v0;
        v.speeds_done = false;
        v.accelerating_lc = true;
        Trend keep = e.trend;
        if (keep == Trend::kSpeedUp && !accelerates) e.trend = Trend::kUnknown;  // the solved speed already passes
        profile(i);
        e.trend = keep;
        e.speed_mps.reset();
      } else {
        profile(i);
        // "comes up behind us at 120 km/h and passes": with its speed stated (and clipped to the code book's
        // top), the ego with no speed of its own drives slower, so that the overtaker still ends ahead.
        const double run = travelled(v.v, st_.last_sample_s);
        const double b_run = travelled(B.v, st_.last_sample_s);
        if (b == kEgo && !B.e.speed_mps && B.e.speed_class == SpeedClass::kUnknown && !B.e.final_speed_mps &&
            B.e.trend == Trend::kUnknown && b_run > 1.0 && run < b_run + start + end) {
          const double f = std::clamp((run - start - end) / b_run, 0.3, 1.0);
          for (double& x : B.v) x *= f;
          note(format("overtake: %s at its stated speed passes only if the ego drives slower", e.label.c_str()));
        }
      }
      return true;
    }
    case Interaction::kFollow: {
      if (v.dir != B.dir) return false;
      for (const auto& o : st_.interactions)  // follows, then overtakes: the overtake's template
        if (o.kind == Interaction::kOvertake && o.actor == i && o.other == b) return false;
      const double gap = e.distance_m ? *e.distance_m : (e.close ? st_.rng.uniform(6, 9.5) : st_.rng.uniform(10, 18));
      if (v.dir == Direction::kParallelSame) {
        v.x = B.x - gap;
        v.y = lane_y(v.lane);
        // "two cars ahead; the second one follows the first": following one that is ahead in the ego's lane is
        // between the two (as for a vehicle placed behind it, in the generic placement).
        if (b != kEgo && v.lane == 0 && B.lane == 0 && B.x > 0 && v.x < 9.0 && !e.distance_m &&
            change_dir(st_.vehicles[0].e.maneuver) == 0 && st_.vehicles[0].e.maneuver != Maneuver::kChangeAny &&
            std::none_of(st_.interactions.begin(), st_.interactions.end(),
                         [i](const auto& x) {
                           return (x.actor == kEgo &&
                                   (x.kind == Interaction::kMerge || x.kind == Interaction::kCutIn)) ||
                                  (x.actor == kEgo && x.other == i);
                         }) &&
            (e.rel == Rel::kNone || e.rel == Rel::kAhead || (e.rel == Rel::kBehind && e.ref != kEgo))) {
          v.x = 9.0;
          if (B.x < v.x + gap && !B.e.distance_m) B.x = v.x + gap;
        }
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
      const double dx =
          e.distance_m ? std::sqrt(std::max(*e.distance_m * *e.distance_m - st_.lane_width_m * st_.lane_width_m, 0.25))
                       : (cut ? st_.rng.uniform(1.5, 3.0) : st_.rng.uniform(3.0, 5.0));
      v.x = B.x + (behind ? -dx : dx);
      v.y = lane_y(v.lane);
      if (!e.speed_mps && e.speed_class == SpeedClass::kUnknown) {
        const double dv = cut ? st_.rng.uniform(1.5, 2.5) : st_.rng.uniform(1.5, 2.5);
        const double vb = travelled(B.v, st_.last_sample_s) / st_.last_sample_s;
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
      if (crossing_v && st_.road.has_intersection) {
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
      double v0 = e.speed_mps ? clip_speed(*e.speed_mps) : clip_speed(vb0 + st_.rng.uniform(3, 5));
      double s_shape = path_length(shape, st_.knot_times, st_.last_sample_s);
      const double gap_end = st_.rng.uniform(0.5, 1.5);
      const double sb = travelled(B.v, st_.last_sample_s);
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
      for (const auto& x : st_.interactions) waits = waits || (x.kind == Interaction::kYield && x.actor == i);
      crossing(i, waits);
      return true;
    }
  }
  return false;
}

bool Planner::apply_other_template(int i, const InteractionMention& im) {
  PlannedVehicle& v = st_.vehicles[static_cast<size_t>(i)];
  Entity& e = v.e;
  const int a = im.actor;
  PlannedVehicle& A = st_.vehicles[static_cast<size_t>(a)];
  switch (im.kind) {
    case Interaction::kOvertake: {
      if (a != kEgo || v.dir != Direction::kParallelSame) return false;
      // The ego overtakes v: v ahead in the ego's lane, slow enough that the ego ends 6-10 m
      // ahead of it.
      // Several vehicles overtaken ("three parked cars"): a row in that lane, 7-9 m apart, the ego
      // passing the last one too.
      int row = 0;
      for (const auto& o : st_.interactions) {
        if (&o == &im) break;
        if (o.actor == kEgo && o.kind == Interaction::kOvertake && o.other > 0 && o.other != i) ++row;
      }
      double start = e.distance_m ? *e.distance_m : (e.close ? st_.rng.uniform(8, 11) : st_.rng.uniform(10, 18));
      if (row > 0 && !e.distance_m) start = st_.rng.uniform(8, 11) + row * st_.rng.uniform(7, 9);
      const double end = st_.rng.uniform(6, 10);
      v.x = start;
      v.y = lane_y(v.lane);
      if (!e.speed_mps && e.trend == Trend::kUnknown) {
        double vb = (travelled(A.v, st_.last_sample_s) - start - end) / st_.last_sample_s;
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
        // Both speeds given ("stuck behind a learner at 20 mph ... accelerating to 35 mph"): start close
        // enough that the ego's gain on it still puts it 6-10 m ahead.
        const double gain = travelled(A.v, st_.last_sample_s) - travelled(v.v, st_.last_sample_s);
        if (row == 0 && !e.distance_m && A.e.speed_mps && gain - end < start && gain - end >= 5) {
          start = gain - end;
          v.x = start;
        }
        if (row > 0 && !A.e.speed_mps) {
          // A parked or slowing one further along the row: the ego still gets past it.
          const double got = travelled(A.v, st_.last_sample_s);
          const double want = start + end + travelled(v.v, st_.last_sample_s);
          if (got < want) {
            for (double& x : A.v) x = clip_speed(x + (want - got) / st_.last_sample_s);
          }
        }
      }
      return true;
    }
    case Interaction::kFollow: {
      if (a != kEgo || v.dir != Direction::kParallelSame) return false;
      // "stuck behind it ...; then overtakes it": the overtake places and times both.
      for (const auto& o : st_.interactions)
        if (o.kind == Interaction::kOvertake && o.actor == a && o.other == i) return false;
      // The ego follows v: v ahead in the ego's lane at the ego's speed.
      const double gap =
          e.distance_m ? *e.distance_m : (A.e.close || e.close ? st_.rng.uniform(6, 9.5) : st_.rng.uniform(10, 18));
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
      const double dx = e.distance_m ? *e.distance_m : st_.rng.uniform(4, 8);
      v.x = im.behind ? dx : -dx;
      v.y = lane_y(v.lane);
      if (!e.speed_mps && e.trend == Trend::kUnknown) {
        const double ve = travelled(A.v, st_.last_sample_s) / st_.last_sample_s;
        v.v.fill(clip_speed(std::max(1.0, ve + (im.behind ? 1.0 : -1.0) * st_.rng.uniform(1.0, 2.0))));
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
        const double v0 = clip_speed(std::max(A.v[0], v.v[0] + st_.rng.uniform(3, 5)));
        for (size_t k = 0; k < A.v.size(); ++k) A.v[k] = clip_speed(v0 * shape[k]);
      }
      const double gap_end = st_.rng.uniform(0.5, 1.5);
      v.x = e.distance_m
                ? *e.distance_m
                : std::max(3.0, travelled(A.v, st_.last_sample_s) - travelled(v.v, st_.last_sample_s) + gap_end);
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
        const double t_pass = st_.rng.uniform(1.5, 2.5) * st_.options.sample_interval_s;
        v.x = e.distance_m ? *e.distance_m : A.x + travelled(v.v, t_pass) + travelled(A.v, t_pass);
        return true;
      }
      return false;
    }
    default:
      return false;
  }
}

void Planner::manoeuvres(int i) {
  PlannedVehicle& v = st_.vehicles[static_cast<size_t>(i)];
  const Entity& e = v.e;
  const double T = st_.options.sample_interval_s;
  int c = change_dir(e.maneuver);
  if (c != 0) {
    LaneChange lc;
    lc.direction = c;
    lc.width_m = st_.lane_width_m;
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
      lc.t0_s = st_.rng.uniform(0.4, 0.9) * T;
      lc.t1_s = lc.t0_s + st_.rng.uniform(1.6, 2.2) * T;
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

}  // namespace itraj::text::detail
