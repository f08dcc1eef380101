// The prompt's rules as checks (docs/codes.md, "Validator rules").
#include "interacttraj/codes/validate.h"

#include "interacttraj/core/error.h"
#include "range_check.h"

namespace itraj::codes {

namespace {

constexpr int kStop = static_cast<int>(TrajectoryType::kStop);
constexpr int kLeftTurn = static_cast<int>(TrajectoryType::kLeftTurn);
constexpr int kRightTurn = static_cast<int>(TrajectoryType::kRightTurn);
constexpr int kLeftLc = static_cast<int>(TrajectoryType::kLeftLaneChange);
constexpr int kRightLc = static_cast<int>(TrajectoryType::kRightLaneChange);

const char* const kRules[] = {
    "vehicle_count",                      // 1 <= vehicles <= max_vehicles
    "interaction_count",                  // one interaction row per vehicle row
    "value_range",                        // every field within the code book's range
    "map_same_direction_lane",            // Map[0] >= 1
    "map_ego_lane",                       // 1 <= Map[5] <= Map[0]
    "map_intersection_lanes",             // an intersection has >= 1 perpendicular lane
    "map_no_intersection_lanes",          // without one (Map[4] = -1) Map[2] = Map[3] = 0
    "ego_row",                            // V1 = [-1, 0, 0, ...]
    "other_row_region",                   // only the ego has region -1
    "interaction_ego_row",                // I1 all zeros
    "interaction_missing_pair",           // a missing sample is missing in both halves
    "interaction_start_matches_vehicle",  // I_j at sample 0 = V_j region (and distance at equal gaps)
    "stop_speed",                         // a stop has speed bin 0 everywhere
    "turn_needs_intersection",            // a turn needs Map[4] != -1
    "lane_change_left_from_leftmost_lane",
    "lane_change_right_from_rightmost_lane",
    "lane_change_single_lane",           // no lane change where the vehicle's direction has 1 lane
    "perpendicular_needs_intersection",  // direction 2/3 only with an intersection
    "opposite_needs_opposite_lane",      // direction 1 needs Map[1] >= 1
};

}  // namespace

const std::vector<std::string>& validation_rules() {
  static const std::vector<std::string> rules(std::begin(kRules), std::end(kRules));
  return rules;
}

std::vector<Violation> validate_codes(const SceneCodes& c, const CodeOptions& o, bool allow_missing) {
  o.validate();
  std::vector<Violation> out;
  auto add = [&](std::string where, const char* rule, std::string message) {
    out.push_back({std::move(where), rule, std::move(message)});
  };
  const int n = c.num_vehicles();
  if (n < 1) add("codes", "vehicle_count", "expected at least one vehicle row (the ego, V1), found none");
  if (n > o.max_vehicles) {
    add("codes", "vehicle_count",
        format("expected at most max_vehicles = %d vehicle rows, found %d", o.max_vehicles, n));
  }
  if (c.interactions.size() != c.vehicles.size()) {
    add("codes", "interaction_count",
        format("expected one interaction row per vehicle row (%d), found %zu", n, c.interactions.size()));
  }

  // Map.
  const MapCode& m = c.map;
  for (const auto& e : detail::map_range_errors(m, o)) add(format("Map[%d]", e.dim), "value_range", e.message);
  if (m.same_direction_lanes < 1) {
    add("Map[0]", "map_same_direction_lane",
        format("expected at least one lane in the ego's direction, found %d", m.same_direction_lanes));
  }
  if (m.ego_lane < 1 || m.ego_lane > m.same_direction_lanes) {
    add("Map[5]", "map_ego_lane",
        format("expected the ego lane in [1, %d] (the same-direction lanes), found %d", m.same_direction_lanes,
               m.ego_lane));
  }
  if (m.has_intersection() && m.perpendicular_up_lanes + m.perpendicular_down_lanes < 1) {
    add("Map[2]", "map_intersection_lanes",
        "expected at least one perpendicular lane (up or down) at the intersection, found none");
  }
  if (!m.has_intersection() && (m.perpendicular_up_lanes != 0 || m.perpendicular_down_lanes != 0)) {
    add(m.perpendicular_up_lanes != 0 ? "Map[2]" : "Map[3]", "map_no_intersection_lanes",
        format("expected no perpendicular lanes without an intersection (Map[4] = -1), found Map[2] = %d, "
               "Map[3] = %d",
               m.perpendicular_up_lanes, m.perpendicular_down_lanes));
  }

  // Vehicles.
  for (int i = 0; i < n; ++i) {
    const VehicleCode& v = c.vehicles[static_cast<size_t>(i)];
    const std::string row = "V" + std::to_string(i + 1);
    for (const auto& e : detail::vehicle_range_errors(v, o, allow_missing)) {
      add(format("%s[%d]", row.c_str(), e.dim), "value_range", e.message);
    }
    if (i == 0) {
      if (v.region != kEgoRegion)
        add(row + "[0]", "ego_row", format("expected -1 (the ego) in the ego row, found %d", v.region));
      if (v.distance != 0)
        add(row + "[1]", "ego_row", format("expected distance 0 in the ego row, found %d", v.distance));
      if (v.direction != 0)
        add(row + "[2]", "ego_row", format("expected direction 0 in the ego row, found %d", v.direction));
    } else if (v.region == kEgoRegion) {
      add(row + "[0]", "other_row_region", "region -1 is reserved for the ego (V1); expected a region >= 0");
    }
    if (v.type == kStop) {
      for (int k = 0; k < kNumSpeedSamples; ++k) {
        const int s = v.speed[static_cast<size_t>(k)];
        if (s != 0 && s != kMissing) {
          add(format("%s[%d]", row.c_str(), 3 + k), "stop_speed",
              format("a stopping vehicle must have speed bin 0, found %d", s));
        }
      }
    }
    if ((v.type == kLeftTurn || v.type == kRightTurn) && !m.has_intersection()) {
      add(row + "[9]", "turn_needs_intersection",
          format("a %s needs an intersection ahead, but Map[4] is -1", to_string(static_cast<TrajectoryType>(v.type))));
    }
    if (v.type == kLeftLc || v.type == kRightLc) {
      const bool left = v.type == kLeftLc;
      if (i == 0 && left && m.ego_lane >= m.same_direction_lanes && m.same_direction_lanes >= 1) {
        add(row + "[9]", "lane_change_left_from_leftmost_lane",
            format("the ego cannot change lanes to the left from the leftmost lane (Map[5] = %d of %d)", m.ego_lane,
                   m.same_direction_lanes));
      }
      if (i == 0 && !left && m.ego_lane <= 1) {
        add(row + "[9]", "lane_change_right_from_rightmost_lane",
            "the ego cannot change lanes to the right from the rightmost lane (Map[5] = 1)");
      }
      const bool same = i == 0 || v.direction == static_cast<int>(Direction::kParallelSame);
      const bool opp = i != 0 && v.direction == static_cast<int>(Direction::kParallelOpposite);
      if ((same && m.same_direction_lanes == 1) || (opp && m.opposite_lanes == 1)) {
        add(row + "[9]", "lane_change_single_lane",
            format("a lane change needs a second lane in the vehicle's direction, but Map[%d] is 1", same ? 0 : 1));
      }
    }
    if (i > 0 &&
        (v.direction == static_cast<int>(Direction::kPerpendicularUp) ||
         v.direction == static_cast<int>(Direction::kPerpendicularDown)) &&
        !m.has_intersection()) {
      add(row + "[2]", "perpendicular_needs_intersection",
          "a vehicle driving perpendicular to the ego needs an intersection, but Map[4] is -1");
    }
    if (i > 0 && v.direction == static_cast<int>(Direction::kParallelOpposite) && m.opposite_lanes < 1) {
      add(row + "[2]", "opposite_needs_opposite_lane",
          "a vehicle in the opposite direction needs an opposite lane, but Map[1] is 0");
    }
  }

  // Interactions.
  const int ni = static_cast<int>(c.interactions.size());
  for (int i = 0; i < ni; ++i) {
    const InteractionCode& ic = c.interactions[static_cast<size_t>(i)];
    const std::string row = "I" + std::to_string(i + 1);
    for (const auto& e : detail::interaction_range_errors(ic, o, allow_missing)) {
      add(format("%s[%d]", row.c_str(), e.dim), "value_range", e.message);
    }
    const auto a = ic.to_array();
    if (i == 0) {
      for (int k = 0; k < kInteractionCodeLength; ++k) {
        if (a[static_cast<size_t>(k)] != 0) {
          add(format("%s[%d]", row.c_str(), k), "interaction_ego_row",
              format("the ego's interaction row must be all zeros, found %d", a[static_cast<size_t>(k)]));
        }
      }
      continue;
    }
    for (int k = 0; k < kNumSamples; ++k) {
      const bool dm = ic.distance[static_cast<size_t>(k)] == kMissing,
                 pm = ic.region[static_cast<size_t>(k)] == kMissing;
      if (dm != pm) {
        add(format("%s[%d]", row.c_str(), dm ? k : kNumSamples + k), "interaction_missing_pair",
            format("sample %d is missing (-1) in one half only", k));
      }
    }
    if (i < n) {
      const VehicleCode& v = c.vehicles[static_cast<size_t>(i)];
      if (ic.region[0] != kMissing && v.region >= 0 && ic.region[0] != v.region) {
        add(row + "[5]", "interaction_start_matches_vehicle",
            format("the region at sample 0 must equal %s[0] = %d, found %d", ("V" + std::to_string(i + 1)).c_str(),
                   v.region, ic.region[0]));
      }
      if (o.interaction_distance_gap_m == o.vehicle_distance_gap_m && ic.distance[0] != kMissing &&
          ic.distance[0] != v.distance) {
        add(row + "[0]", "interaction_start_matches_vehicle",
            format("the distance at sample 0 must equal %s[1] = %d (equal bin widths), found %d",
                   ("V" + std::to_string(i + 1)).c_str(), v.distance, ic.distance[0]));
      }
    }
  }
  return out;
}

}  // namespace itraj::codes
