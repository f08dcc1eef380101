#include "range_check.h"

#include "interacttraj/core/error.h"

namespace itraj::codes::detail {

namespace {

void check(std::vector<FieldError>* out, int dim, const char* name, int value, int lo, int hi, bool allow_missing) {
  if (value >= lo && value <= hi) return;
  if (allow_missing && value == kMissing) return;
  out->push_back({dim, format("dim %d (%s) must be in [%d, %d]%s, found %d", dim, name, lo, hi,
                              allow_missing ? " or -1 (missing)" : "", value)});
}

std::string first(const std::vector<FieldError>& v) { return v.empty() ? std::string() : v.front().message; }

}  // namespace

std::vector<FieldError> vehicle_range_errors(const VehicleCode& v, const CodeOptions& o, bool allow_missing) {
  static const char* const kSpeedNames[kNumSpeedSamples] = {"speed at sample 0", "speed at sample 1",
                                                            "speed at sample 2", "speed at sample 3",
                                                            "speed at sample 4", "speed at the last step"};
  std::vector<FieldError> out;
  check(&out, 0, "region", v.region, kEgoRegion, o.num_regions - 1, false);
  check(&out, 1, "distance", v.distance, 0, o.max_vehicle_distance_bin(), false);
  check(&out, 2, "direction", v.direction, 0, kNumDirections - 1, false);
  for (int k = 0; k < kNumSpeedSamples; ++k) {
    check(&out, 3 + k, kSpeedNames[k], v.speed[static_cast<size_t>(k)], 0, o.max_speed_bin(), allow_missing);
  }
  check(&out, 9, "trajectory type", v.type, 0, kNumTrajectoryTypes - 1, false);
  return out;
}

std::vector<FieldError> map_range_errors(const MapCode& m, const CodeOptions& o) {
  std::vector<FieldError> out;
  check(&out, 0, "same-direction lanes", m.same_direction_lanes, 0, o.max_lane_count, false);
  check(&out, 1, "opposite lanes", m.opposite_lanes, 0, o.max_lane_count, false);
  check(&out, 2, "perpendicular up lanes", m.perpendicular_up_lanes, 0, o.max_lane_count, false);
  check(&out, 3, "perpendicular down lanes", m.perpendicular_down_lanes, 0, o.max_lane_count, false);
  check(&out, 4, "distance to intersection", m.intersection_distance, kNoIntersection,
        o.max_intersection_distance_bin(), false);
  check(&out, 5, "ego lane", m.ego_lane, 1, o.max_lane_count, false);
  return out;
}

std::vector<FieldError> interaction_range_errors(const InteractionCode& c, const CodeOptions& o, bool allow_missing) {
  static const char* const kD[kNumSamples] = {"distance at sample 0", "distance at sample 1", "distance at sample 2",
                                              "distance at sample 3", "distance at sample 4"};
  static const char* const kP[kNumSamples] = {"region at sample 0", "region at sample 1", "region at sample 2",
                                              "region at sample 3", "region at sample 4"};
  std::vector<FieldError> out;
  for (int k = 0; k < kNumSamples; ++k) {
    check(&out, k, kD[k], c.distance[static_cast<size_t>(k)], 0, o.max_interaction_distance_bin(), allow_missing);
  }
  for (int k = 0; k < kNumSamples; ++k) {
    check(&out, kNumSamples + k, kP[k], c.region[static_cast<size_t>(k)], 0, o.num_regions - 1, allow_missing);
  }
  return out;
}

std::string vehicle_range_error(const VehicleCode& v, const CodeOptions& o, bool allow_missing) {
  return first(vehicle_range_errors(v, o, allow_missing));
}
std::string map_range_error(const MapCode& m, const CodeOptions& o) { return first(map_range_errors(m, o)); }
std::string interaction_range_error(const InteractionCode& c, const CodeOptions& o, bool allow_missing) {
  return first(interaction_range_errors(c, o, allow_missing));
}

}  // namespace itraj::codes::detail
