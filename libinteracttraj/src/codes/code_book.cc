#include "interacttraj/codes/code_book.h"

#include <cmath>

#include "interacttraj/core/error.h"
#include "interacttraj/codes/codes.h"
#include "rough_angle.h"

namespace itraj::codes {

using geometry::kPi;

const char* to_string(Direction d) {
  switch (d) {
    case Direction::kParallelSame:
      return "parallel same";
    case Direction::kParallelOpposite:
      return "parallel opposite";
    case Direction::kPerpendicularUp:
      return "perpendicular up";
    case Direction::kPerpendicularDown:
      return "perpendicular down";
  }
  return "?";
}

const char* to_string(TrajectoryType t) {
  switch (t) {
    case TrajectoryType::kStop:
      return "stop";
    case TrajectoryType::kStraight:
      return "straight";
    case TrajectoryType::kLeftTurn:
      return "left-turn";
    case TrajectoryType::kRightTurn:
      return "right-turn";
    case TrajectoryType::kLeftLaneChange:
      return "left-change-lane";
    case TrajectoryType::kRightLaneChange:
      return "right-change-lane";
  }
  return "?";
}

namespace {
bool positive_finite(double v) { return std::isfinite(v) && v > 0; }
}  // namespace

void CodeOptions::validate() const {
  auto gap = [](const char* name, double v) {
    ITRAJ_CHECK(positive_finite(v), "code options: %s must be a finite value > 0, found %g", name, v);
  };
  gap("vehicle_distance_gap_m", vehicle_distance_gap_m);
  gap("interaction_distance_gap_m", interaction_distance_gap_m);
  gap("intersection_distance_gap_m", intersection_distance_gap_m);
  gap("distance_range_m", distance_range_m);
  gap("speed_gap_mps", speed_gap_mps);
  gap("speed_range_mps", speed_range_mps);
  gap("sample_interval_s", sample_interval_s);
  gap("lane_width_m", lane_width_m);
  gap("turn_min_heading_change_rad", turn_min_heading_change_rad);
  gap("turn_min_lateral_lane_widths", turn_min_lateral_lane_widths);
  gap("lane_change_max_heading_change_rad", lane_change_max_heading_change_rad);
  gap("lane_change_min_lateral_lane_widths", lane_change_min_lateral_lane_widths);
  gap("lane_match_max_distance_m", lane_match_max_distance_m);
  gap("lane_match_max_heading_rad", lane_match_max_heading_rad);
  gap("section_half_width_m", section_half_width_m);
  gap("lane_dedupe_m", lane_dedupe_m);
  gap("max_lane_gap_m", max_lane_gap_m);
  gap("max_median_width_m", max_median_width_m);
  gap("junction_link_m", junction_link_m);
  gap("arm_touch_m", arm_touch_m);
  gap("corridor_half_width_m", corridor_half_width_m);
  ITRAJ_CHECK(std::isfinite(stop_max_displacement_m) && stop_max_displacement_m >= 0,
              "code options: stop_max_displacement_m must be >= 0, found %g", stop_max_displacement_m);
  ITRAJ_CHECK(std::isfinite(stop_max_speed_change_mps) && stop_max_speed_change_mps >= 0,
              "code options: stop_max_speed_change_mps must be >= 0, found %g", stop_max_speed_change_mps);
  ITRAJ_CHECK(num_regions >= 2 && num_regions <= 360, "code options: num_regions must be in [2, 360], found %d",
              num_regions);
  ITRAJ_CHECK(max_vehicles >= 1 && max_vehicles <= 100000,
              "code options: max_vehicles must be in [1, 100000], found %d", max_vehicles);
  ITRAJ_CHECK(max_lane_count >= 1 && max_lane_count <= 1000,
              "code options: max_lane_count must be in [1, 1000], found %d", max_lane_count);
  ITRAJ_CHECK(distance_range_m / vehicle_distance_gap_m <= 1000 &&
                  distance_range_m / interaction_distance_gap_m <= 1000 &&
                  distance_range_m / intersection_distance_gap_m <= 1000 && speed_range_mps / speed_gap_mps <= 1000,
              "code options: more than 1000 bins (range / gap); found distance range %g m, speed "
              "range %g m/s",
              distance_range_m, speed_range_mps);
}

int max_distance_bin(double gap_m, double range_m) {
  // kBinTolerance keeps 60 / 15 = 4 bins exact under rounding.
  // ceil without the library call: the truncation toward zero, plus one when it is below the
  // quotient (the same integer wherever the cast of ceil is defined).
  const double q = range_m / gap_m - kBinTolerance;
  const int t = static_cast<int>(q);
  const int n = static_cast<double>(t) < q ? t + 1 : t;
  return n >= 1 ? n - 1 : 0;
}

int distance_bin(double distance_m, double gap_m, double range_m) {
  const int top = max_distance_bin(gap_m, range_m);
  if (!(distance_m > 0)) return 0;  // also NaN
  // floor(b) >= top exactly when b >= top; below, b > 0 and the cast truncates as floor does.
  const double b = distance_m / gap_m + kBinTolerance;
  return b >= top ? top : static_cast<int>(b);
}

int CodeOptions::max_vehicle_distance_bin() const { return max_distance_bin(vehicle_distance_gap_m, distance_range_m); }
int CodeOptions::max_interaction_distance_bin() const {
  return max_distance_bin(interaction_distance_gap_m, distance_range_m);
}
int CodeOptions::max_intersection_distance_bin() const {
  return max_distance_bin(intersection_distance_gap_m, distance_range_m);
}
int CodeOptions::max_speed_bin() const {
  // floor without the library call: the truncation toward zero, minus one when it is above.
  const double q = speed_range_mps / speed_gap_mps + kBinTolerance;
  const int t = static_cast<int>(q);
  return static_cast<double>(t) > q ? t - 1 : t;
}

int32_t CodeOptions::sample_step(int k, double dt_s) const {
  return static_cast<int32_t>(std::lround(k * sample_interval_s / dt_s));
}

int speed_bin(double speed_mps, const CodeOptions& options) {
  const int top = options.max_speed_bin();
  if (!(speed_mps > 0)) return 0;
  const double b = speed_mps / options.speed_gap_mps + kBinTolerance;  // as in distance_bin
  return b >= top ? top : static_cast<int>(b);
}

int region_of(double bearing_rad, int num_regions) {
  ITRAJ_ASSERT(num_regions >= 1);
  const double w = 2.0 * kPi / num_regions;
  // a: counter-clockwise angle from the lower (clockwise) edge of the front sector, in [0, 2 pi).
  // fmod returns an x with |x| < 2 pi unchanged (most bearings): it is called for the others.
  double a = bearing_rad + 0.5 * w + kBoundaryToleranceRad;
  if (!(a > -2.0 * kPi && a < 2.0 * kPi)) a = std::fmod(a, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  int j = static_cast<int>(a / w);  // sectors counted counter-clockwise (a >= 0: the cast floors)
  if (j >= num_regions) j = num_regions - 1;
  if (j < 0) j = 0;
  return (num_regions - j) % num_regions;  // the prompt counts clockwise
}

namespace {

// region_of(bearing_rad, num_regions) when `rough`, a bearing within kRoughAtan2ErrorRad of it,
// decides it with room to spare: it is more than kRoughMarginRad from every sector edge, from 0
// and from +-2 pi (so that region_of's fmod and its wrap below 0 act on both alike); -1 otherwise.
int region_of_rough(double rough, int num_regions) {
  constexpr double kMargin = detail::kRoughMarginRad;
  const double w = 2.0 * kPi / num_regions;
  double a = rough + 0.5 * w + kBoundaryToleranceRad;
  if (!(std::fabs(a) < 2.0 * kPi - kMargin) || std::fabs(a) < kMargin) return -1;
  if (a < 0) a += 2.0 * kPi;
  const int j = static_cast<int>(a / w);
  if (j < 0 || j >= num_regions || !(a - j * w > kMargin) || !((j + 1) * w - a > kMargin)) return -1;
  return (num_regions - j) % num_regions;
}

}  // namespace

int region_of_offset(geometry::Vec2 offset, double ego_heading_rad, int num_regions) {
  // offset.norm() < kCoincidentM, decided on the squared norm unless it is within rounding of
  // the bound squared (then with the norm); a squared norm that underflowed is below it either way.
  const double q = offset.squared_norm(), q0 = kCoincidentM * kCoincidentM;
  if (q < q0 * (1 - 1e-9)) return 0;
  if (!(q > q0 * (1 + 1e-9)) && offset.norm() < kCoincidentM) return 0;
  // Most offsets are far from a sector edge: a rough bearing (no atan2) settles them.
  if (offset.x != 0 && offset.y != 0 && num_regions >= 1 && std::fabs(ego_heading_rad) < 1e3) {
    const int r = region_of_rough(detail::rough_atan2(offset.y, offset.x) - ego_heading_rad, num_regions);
    if (r >= 0) return r;
  }
  return region_of(std::atan2(offset.y, offset.x) - ego_heading_rad, num_regions);
}

double region_center_rad(int region, int num_regions) {
  return geometry::wrap_angle(-region * 2.0 * kPi / num_regions);
}

std::string region_name(int region, int num_regions) {
  static const char* const k4[] = {"front", "right", "back", "left"};
  static const char* const k6[] = {"front", "front right", "back right", "back", "back left", "front left"};
  static const char* const k8[] = {"front", "front right", "right", "back right",
                                   "back",  "back left",   "left",  "front left"};
  if (region >= 0 && region < num_regions) {
    if (num_regions == 4) return k4[region];
    if (num_regions == 6) return k6[region];
    if (num_regions == 8) return k8[region];
  }
  return "sector " + std::to_string(region);
}

Direction direction_of(double relative_heading_rad) {
  const double d = geometry::wrap_angle(relative_heading_rad);
  const double a = std::fabs(d);
  if (a < kPi / 4) return Direction::kParallelSame;
  if (a > 3 * kPi / 4) return Direction::kParallelOpposite;
  return d > 0 ? Direction::kPerpendicularUp : Direction::kPerpendicularDown;
}

// ---- codes.h value helpers -------------------------------------------------------------------

std::array<int, kMapCodeLength> MapCode::to_array() const {
  return {same_direction_lanes,     opposite_lanes,        perpendicular_up_lanes,
          perpendicular_down_lanes, intersection_distance, ego_lane};
}
MapCode MapCode::from_array(const std::array<int, kMapCodeLength>& a) {
  MapCode m;
  m.same_direction_lanes = a[0];
  m.opposite_lanes = a[1];
  m.perpendicular_up_lanes = a[2];
  m.perpendicular_down_lanes = a[3];
  m.intersection_distance = a[4];
  m.ego_lane = a[5];
  return m;
}

std::array<int, kVehicleCodeLength> VehicleCode::to_array() const {
  std::array<int, kVehicleCodeLength> a{};
  a[0] = region;
  a[1] = distance;
  a[2] = direction;
  for (int k = 0; k < kNumSpeedSamples; ++k) a[static_cast<size_t>(3 + k)] = speed[static_cast<size_t>(k)];
  a[9] = type;
  return a;
}
VehicleCode VehicleCode::from_array(const std::array<int, kVehicleCodeLength>& a) {
  VehicleCode v;
  v.region = a[0];
  v.distance = a[1];
  v.direction = a[2];
  for (int k = 0; k < kNumSpeedSamples; ++k) v.speed[static_cast<size_t>(k)] = a[static_cast<size_t>(3 + k)];
  v.type = a[9];
  return v;
}

std::array<int, kInteractionCodeLength> InteractionCode::to_array() const {
  std::array<int, kInteractionCodeLength> a{};
  for (size_t k = 0; k < kNumSamples; ++k) {
    a[k] = distance[k];
    a[kNumSamples + k] = region[k];
  }
  return a;
}
InteractionCode InteractionCode::from_array(const std::array<int, kInteractionCodeLength>& a) {
  InteractionCode c;
  for (size_t k = 0; k < kNumSamples; ++k) {
    c.distance[k] = a[k];
    c.region[k] = a[kNumSamples + k];
  }
  return c;
}

}  // namespace itraj::codes
