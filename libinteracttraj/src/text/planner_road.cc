// Planner phase 5. The road: lanes, one-way or two-way, the intersection, the ego's lane
// (planner_state.h).
#include "planner.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "interacttraj/core/error.h"
#include "planner_state.h"

namespace itraj::text::detail {

void Planner::road() {
  const MapRequest& m = st_.text.map;
  // Lanes of same-direction vehicles relative to the ego's lane (a reference other than the
  // ego adds its own lane).
  std::vector<int> order = dependency_order();
  for (int i : order) {
    if (i == kEgo) continue;
    PlannedVehicle& v = st_.vehicles[static_cast<size_t>(i)];
    if (v.dir != Direction::kParallelSame) continue;
    const Entity& e = v.e;
    int base = 0;
    if (e.ref != kEgo && e.ref > 0 && e.ref < static_cast<int>(st_.vehicles.size()) &&
        st_.vehicles[static_cast<size_t>(e.ref)].dir == Direction::kParallelSame) {
      base = st_.vehicles[static_cast<size_t>(e.ref)].lane;
    }
    if (e.lane_offset) {
      v.lane = *e.lane_offset;  // relative to the ego's lane (or outermost: resolved below)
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
  for (size_t i = 0; i < st_.vehicles.size(); ++i) {
    const PlannedVehicle& v = st_.vehicles[i];
    if (i > 0 && v.dir != Direction::kParallelSame) continue;
    const int lane = i == 0 ? 0 : v.lane;
    if (lane == kOutermostLeftLane) outer_left = true;
    if (lane == kOutermostRightLane) outer_right = true;
    const int l = is_outermost_lane(lane) ? 0 : lane;
    left = std::max(left, l);
    right = std::max(right, -l);
    const int c = v.e.maneuver == Maneuver::kChangeAny ? 1 : change_dir(v.e.maneuver);
    if (c > 0) left = std::max(left, l + 1);
    if (c < 0) right = std::max(right, -(l - 1));
  }
  if (outer_left) left = std::max(left, 1);
  if (outer_right) right = std::max(right, 1);
  const bool highway = m.highway;
  const int need = 1 + left + right;
  // Same-direction lanes.
  if (m.same_lanes) {
    st_.road.same_lanes = std::max(1, std::min(*m.same_lanes, st_.options.max_lane_count));
  } else {
    const double u = st_.rng.uniform(0, 1);
    int def = highway ? (u < 0.3 ? 2 : u < 0.8 ? 3 : 4) : (u < 0.35 ? 1 : u < 0.85 ? 2 : 3);
    if (m.jam) def = std::max(def, 2);
    if (m.ego_lane_word == "middle") def = std::max(def, 3);
    if (m.ego_lane_side_stated) def = std::max(def, 2);  // "the left lane" names one of several
    st_.road.same_lanes = std::min(std::max(need, def), st_.options.max_lane_count);
  }
  // "moves from the right lane onto the off-ramp": the ramp is coded as the lane beside the ego's stated
  // outermost lane (the map code has no ramps), when the text does not count the lanes.
  const int ramp_side = m.ego_exit_ramp_side;
  const bool ramp_lane =
      !m.same_lanes && !m.ego_lane && !m.ego_lane_from_left &&
      ((ramp_side < 0 && m.ego_lane_word == "rightmost") || (ramp_side > 0 && m.ego_lane_word == "leftmost"));
  if (ramp_lane) {
    st_.road.same_lanes = std::min(std::max(st_.road.same_lanes, 2), st_.options.max_lane_count);
    note(format("the ramp on the %s is coded as the lane beside the ego's %s lane", ramp_side > 0 ? "left" : "right",
                m.ego_lane_word.c_str()));
  }
  // The ego's lane.
  if (ramp_lane) {
    st_.road.ego_lane = ramp_side < 0 ? 2 : st_.road.same_lanes - 1;
  } else if (m.ego_lane) {
    st_.road.ego_lane = *m.ego_lane;
  } else if (m.ego_lane_from_left) {
    st_.road.ego_lane = st_.road.same_lanes - *m.ego_lane_from_left + 1;
  } else if (m.ego_lane_word == "leftmost") {
    st_.road.ego_lane = st_.road.same_lanes;
  } else if (m.ego_lane_word == "rightmost") {
    st_.road.ego_lane = 1;
  } else if (m.ego_lane_word == "middle") {
    st_.road.ego_lane = (st_.road.same_lanes + 1) / 2;
    if (st_.road.same_lanes % 2 == 0)
      note(format("'middle lane' of %d lanes: lane %d from the right", st_.road.same_lanes, st_.road.ego_lane));
  } else {
    const int lo = std::min(right + 1, st_.road.same_lanes), hi = std::max(lo, st_.road.same_lanes - left);
    st_.road.ego_lane = lo + static_cast<int>(st_.rng.uniform(0, 1) * (hi - lo + 1));
    st_.road.ego_lane = std::min(st_.road.ego_lane, hi);
  }
  if (st_.road.ego_lane > st_.road.same_lanes) {
    if (!m.same_lanes) {
      st_.road.same_lanes = std::min(st_.road.ego_lane, st_.options.max_lane_count);
    } else {
      note(format("the ego's lane %d does not exist on %d lanes; used lane %d", st_.road.ego_lane, st_.road.same_lanes,
                  st_.road.same_lanes));
      impossible("Map[5]", "map_ego_lane",
                 format("the ego's lane %d does not exist on the text's %d lane(s); used lane %d", st_.road.ego_lane,
                        st_.road.same_lanes, st_.road.same_lanes));
    }
    st_.road.ego_lane = std::min(st_.road.ego_lane, st_.road.same_lanes);
  }
  st_.road.ego_lane = std::max(1, st_.road.ego_lane);
  if (!m.same_lanes && st_.road.same_lanes - st_.road.ego_lane < left)
    st_.road.same_lanes = std::min(st_.road.ego_lane + left, st_.options.max_lane_count);
  // Vehicles and lane changes that the road cannot hold (rule: no lane change off the road;
  // with one lane nobody is beside the ego).
  const int max_left = st_.road.same_lanes - st_.road.ego_lane, max_right = st_.road.ego_lane - 1;
  for (size_t i = 0; i < st_.vehicles.size(); ++i) {
    PlannedVehicle& v = st_.vehicles[i];
    if (i > 0 && v.dir != Direction::kParallelSame) continue;
    if (i > 0) {
      if (v.lane == kOutermostLeftLane) v.lane = max_left;
      if (v.lane == kOutermostRightLane) v.lane = -max_right;
      if (v.lane > max_left || v.lane < -max_right) {
        const int was = v.lane;
        v.lane = std::clamp(v.lane, -max_right, max_left);
        impossible(
            v.e.label, "vehicle_lane_on_road",
            format("%s is placed %d lane(s) to the %s of the ego, but the text's road has %d lane(s) with the ego "
                   "in lane %d; moved it",
                   v.e.label.c_str(), std::abs(was), was > 0 ? "left" : "right", st_.road.same_lanes,
                   st_.road.ego_lane));
        note(
            format("rule: %d same-direction lane(s) with the ego in lane %d: %s cannot be %d lane(s) to the %s; moved "
                   "it to the ego's %s",
                   st_.road.same_lanes, st_.road.ego_lane, v.e.label.c_str(), std::abs(was), was > 0 ? "left" : "right",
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
        note(format("%s changes lanes; the text does not say which way: to the %s", v.e.label.c_str(),
                    c > 0 ? "left" : "right"));
      }
    }
    if ((c > 0 && lane + 1 > max_left) || (c < 0 && lane - 1 < -max_right) ||
        (v.e.maneuver == Maneuver::kChangeAny && c == 0)) {
      note(
          format("rule: no lane change off the road: %s has no lane to its %s (%d lane(s), ego in lane %d); it goes "
                 "straight",
                 v.e.label.c_str(), c > 0 ? "left" : "right", st_.road.same_lanes, st_.road.ego_lane));
      const char* rule = st_.road.same_lanes == 1 ? "lane_change_single_lane"
                         : c > 0                  ? "lane_change_left_from_leftmost_lane"
                                                  : "lane_change_right_from_rightmost_lane";
      impossible(
          i == 0 ? "V1" : v.e.label, rule,
          format("%s changes lanes to the %s, but %s %s (%d lane(s), the ego in lane %d); it goes straight",
                 v.e.label.c_str(), c > 0 ? "left" : "right", i == 0 ? "the ego is in the" : "it would leave the",
                 st_.road.same_lanes == 1 ? "road's only lane"
                 : c > 0                  ? "leftmost lane"
                                          : "rightmost lane",
                 st_.road.same_lanes, st_.road.ego_lane));
      v.e.maneuver = Maneuver::kStraight;
    }
  }
  // Opposite lanes.
  int opp_need = 0;
  for (size_t i = 1; i < st_.vehicles.size(); ++i) {
    if (st_.vehicles[i].dir == Direction::kParallelOpposite) opp_need = 1;
  }
  if (m.opposite_lanes) {
    st_.road.opposite_lanes = *m.opposite_lanes;
  } else if (m.one_way) {
    st_.road.opposite_lanes = 0;
  } else if (highway) {
    st_.road.opposite_lanes = st_.road.same_lanes;
  } else {
    st_.road.opposite_lanes = st_.rng.chance(0.7) ? st_.road.same_lanes : std::max(1, st_.road.same_lanes - 1);
  }
  if (opp_need > st_.road.opposite_lanes && (m.one_way || m.opposite_lanes)) {
    impossible("Map[1]", "opposite_needs_opposite_lane",
               "an oncoming vehicle needs an opposite lane, but the text's road has none; added one");
  }
  if (opp_need > st_.road.opposite_lanes) {
    note(m.one_way || m.opposite_lanes ? "rule: an oncoming vehicle needs an opposite lane; added one (the text's road "
                                         "had none)"
                                       : "rule: an oncoming vehicle needs an opposite lane; added one");
    st_.road.opposite_lanes = opp_need;
  }
  st_.road.opposite_lanes = std::min(st_.road.opposite_lanes, st_.options.max_lane_count);
  // Rule: a lane change needs a second lane in the vehicle's direction (oncoming ones too).
  for (size_t i = 1; i < st_.vehicles.size(); ++i) {
    PlannedVehicle& v = st_.vehicles[i];
    if (v.dir != Direction::kParallelOpposite || !is_change(v.e.maneuver)) continue;
    if (v.e.maneuver == Maneuver::kChangeAny) v.e.maneuver = Maneuver::kChangeLeft;
    if (st_.road.opposite_lanes >= 2) continue;
    if (!m.opposite_lanes && !m.one_way && 2 <= st_.options.max_lane_count) {
      st_.road.opposite_lanes = 2;
      note(format("rule: %s changes lanes, so the opposite direction needs two lanes; added one", v.e.label.c_str()));
    } else {
      note(format("rule: no lane change off the road: %s has a single opposite lane; it goes straight",
                  v.e.label.c_str()));
      impossible(v.e.label, "lane_change_single_lane",
                 format("%s changes lanes, but the text's road has a single opposite lane; it goes straight",
                        v.e.label.c_str()));
      v.e.maneuver = Maneuver::kStraight;
    }
  }
  // The intersection.
  bool needs = m.intersection || m.arms > 0 || m.intersection_distance_m.has_value();
  std::string why = needs ? "the text mentions it" : "";
  for (size_t i = 0; i < st_.vehicles.size(); ++i) {
    const PlannedVehicle& v = st_.vehicles[i];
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
                   (highway           ? "it is a highway"
                    : m.straight_road ? "the road is straight"
                                      : "there is none") +
                   "; added one anyway");
  }
  if (needs && !forbidden && why.rfind("rule", 0) == 0) note(why + "; added one");
  if (!needs && !forbidden && !road_described && st_.interpret.random_intersection_probability > 0 &&
      st_.rng.chance(st_.interpret.random_intersection_probability)) {
    needs = true;
    note("no intersection mentioned: added one at random (the prompt: 'generate intersection scenario randomly')");
  }
  st_.road.has_intersection = needs && !(forbidden && why.empty());
  if (st_.road.has_intersection) {
    if (m.cross_lanes) {
      st_.road.cross_up_lanes = (*m.cross_lanes + 1) / 2;
      st_.road.cross_down_lanes = *m.cross_lanes / 2;
    } else {
      st_.road.cross_up_lanes = st_.road.cross_down_lanes =
          std::min(std::max(1, st_.rng.chance(0.5) ? st_.road.same_lanes : 1), 2);
    }
    // "two lanes crossing from right to left": the cross street's lanes by their side.
    if (m.up_lanes) st_.road.cross_up_lanes = *m.up_lanes;
    if (m.down_lanes) st_.road.cross_down_lanes = *m.down_lanes;
    for (size_t i = 1; i < st_.vehicles.size(); ++i) {
      if (st_.vehicles[i].dir == Direction::kPerpendicularUp && st_.road.cross_up_lanes == 0)
        st_.road.cross_up_lanes = 1;
      if (st_.vehicles[i].dir == Direction::kPerpendicularDown && st_.road.cross_down_lanes == 0)
        st_.road.cross_down_lanes = 1;
    }
    if (st_.road.cross_up_lanes + st_.road.cross_down_lanes == 0) st_.road.cross_up_lanes = 1;
    st_.road.cross_up_lanes = std::min(st_.road.cross_up_lanes, st_.options.max_lane_count);
    st_.road.cross_down_lanes = std::min(st_.road.cross_down_lanes, st_.options.max_lane_count);
    if (m.intersection_distance_m) {
      st_.road.intersection_x_m = std::max(*m.intersection_distance_m, 1.0);
      st_.road.intersection_x_explicit = true;
    }
  }
}

std::vector<int> Planner::dependency_order() const {
  std::vector<int> order;
  std::vector<int> state(st_.vehicles.size(), 0);
  std::function<void(int)> visit = [&](int i) {
    if (state[static_cast<size_t>(i)] != 0) return;
    state[static_cast<size_t>(i)] = 1;
    const int r = st_.vehicles[static_cast<size_t>(i)].e.ref;
    if (i != kEgo && r > 0 && r < static_cast<int>(st_.vehicles.size()) && state[static_cast<size_t>(r)] == 0) visit(r);
    state[static_cast<size_t>(i)] = 2;
    order.push_back(i);
  };
  for (int i = 0; i < static_cast<int>(st_.vehicles.size()); ++i) visit(i);
  return order;
}

}  // namespace itraj::text::detail
