// Planner phase 7. Build: the sketch and the plan (planner_state.h).
#include "planner.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "interacttraj/core/error.h"
#include "planner_state.h"

namespace itraj::text::detail {

std::vector<size_t> Planner::row_order() const {
  const size_t n = st_.vehicles.size();
  std::vector<size_t> row(n, n);  // row -> vehicle
  std::vector<bool> used(n, false);
  row[0] = 0;
  used[0] = true;
  for (size_t i = 1; i < n; ++i) {
    const int k = st_.vehicles[i].e.number;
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

Plan Planner::build() {
  Plan p;
  p.map.same_direction_lanes = st_.road.same_lanes;
  p.map.opposite_lanes = st_.road.opposite_lanes;
  p.map.perpendicular_up_lanes = st_.road.has_intersection ? st_.road.cross_up_lanes : 0;
  p.map.perpendicular_down_lanes = st_.road.has_intersection ? st_.road.cross_down_lanes : 0;
  p.map.ego_lane = st_.road.ego_lane;
  p.map.intersection_distance = codes::kNoIntersection;
  if (st_.road.has_intersection) {
    if (st_.road.intersection_x_m < 0) st_.road.intersection_x_m = st_.rng.uniform(12, 40);
    p.map.intersection_distance = codes::distance_bin(
        st_.road.intersection_x_m, st_.options.intersection_distance_gap_m, st_.options.distance_range_m);
    p.junction_arms = st_.text.map.arms;
  }
  for (size_t i : row_order()) {
    PlannedVehicle& v = st_.vehicles[i];
    SketchVehicle s;
    s.start = {v.x, v.y};
    switch (v.dir) {
      case Direction::kParallelSame:
        s.heading_rad = 0;
        break;
      case Direction::kParallelOpposite:
        s.heading_rad = kPi;
        break;
      case Direction::kPerpendicularUp:
        s.heading_rad = kPi / 2;
        break;
      case Direction::kPerpendicularDown:
        s.heading_rad = -kPi / 2;
        break;
    }
    s.speed = v.v;
    s.lane_changes = v.lcs;
    if (v.turn != 0) {
      s.turn = v.turn;
      const bool left = v.turn > 0;
      s.turn_radius_m = left ? 10.0 : 6.0;
      // Arc start: so that the turn ends on the crossing road's lane of the new direction.
      const Vec2 u{std::cos(s.heading_rad), std::sin(s.heading_rad)};
      const double to_centre = st_.road.has_intersection ? dot(Vec2{st_.road.intersection_x_m, 0} - s.start, u) : 20.0;
      s.turn_start_m = std::max(0.0, to_centre + (left ? 0.5 * st_.lane_width_m - s.turn_radius_m
                                                       : -0.5 * st_.lane_width_m - s.turn_radius_m));
      if (v.dir == Direction::kPerpendicularUp || v.dir == Direction::kPerpendicularDown) {
        s.turn_start_m = std::max(0.0, std::abs(v.y) - s.turn_radius_m);
      }
      const double reach = path_length(v.v, st_.knot_times, st_.knot_times.back());
      if (reach < s.turn_start_m + s.turn_radius_m * kPi / 4) {
        note(format("%s: at these speeds the turn does not complete within the %.0f s window", v.e.label.c_str(),
                    st_.knot_times.back()));
      }
    }
    // Trajectory type.
    TrajectoryType type = TrajectoryType::kStraight;
    const bool all_zero =
        std::all_of(v.v.begin(), v.v.end(), [&](double x) { return codes::speed_bin(x, st_.options) == 0; });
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
  p.notes = st_.notes;
  p.impossible = st_.impossible;
  return p;
}

}  // namespace itraj::text::detail
