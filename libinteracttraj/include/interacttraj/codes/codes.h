// The codes of one scene: a map code, one vehicle code per vehicle and one interaction code per
// vehicle (row i of both belongs to the same vehicle; row 0 is the ego). Plain values; the
// meaning and ranges of every field are in codes/code_book.h and docs/codes.md.
#pragma once

#include <array>
#include <vector>

#include "interacttraj/codes/code_book.h"

namespace itraj::codes {

/// Map code, the prompt's 'Map': [dim 0 .. dim 5].
struct MapCode {
  int same_direction_lanes = 1;                 ///< dim 0: lanes in the ego's direction (>= 1)
  int opposite_lanes = 0;                       ///< dim 1: lanes in the opposite direction
  int perpendicular_up_lanes = 0;               ///< dim 2: crossing-road lanes flowing to the ego's left (+y)
  int perpendicular_down_lanes = 0;             ///< dim 3: crossing-road lanes flowing to the ego's right (-y)
  int intersection_distance = kNoIntersection;  ///< dim 4: distance bin, -1 when none ahead
  int ego_lane = 1;                             ///< dim 5: the ego's lane counted from the right, from 1

  [[nodiscard]] bool has_intersection() const { return intersection_distance != kNoIntersection; }
  [[nodiscard]] std::array<int, kMapCodeLength> to_array() const;
  [[nodiscard]] static MapCode from_array(const std::array<int, kMapCodeLength>& a);
  bool operator==(const MapCode& o) const { return to_array() == o.to_array(); }
  bool operator!=(const MapCode& o) const { return !(*this == o); }
};

/// Vehicle code, the prompt's 'Vn': [dim 0 .. dim 9].
struct VehicleCode {
  int region = kEgoRegion;  ///< dim 0: region relative to the ego at step 0; -1 for the ego
  int distance = 0;         ///< dim 1: distance bin to the ego at step 0; 0 for the ego
  int direction = 0;        ///< dim 2: Direction at step 0; 0 for the ego
  /// dims 3-8: speed bins at samples 0..4 (0, 1, 2, 3, 4 s) and at the window's last step;
  /// kMissing where the vehicle has no valid state.
  std::array<int, kNumSpeedSamples> speed{};
  int type = static_cast<int>(TrajectoryType::kStraight);  ///< dim 9: TrajectoryType

  [[nodiscard]] std::array<int, kVehicleCodeLength> to_array() const;
  [[nodiscard]] static VehicleCode from_array(const std::array<int, kVehicleCodeLength>& a);
  bool operator==(const VehicleCode& o) const { return to_array() == o.to_array(); }
  bool operator!=(const VehicleCode& o) const { return !(*this == o); }
};

/// Interaction code, the prompt's 'In': [d0..d4] | [p0..p4]. Sample k is at the same absolute
/// step for every vehicle (CodeOptions::sample_step). The ego row is all zeros; a sample where
/// the vehicle or the ego has no valid state is kMissing in both halves.
struct InteractionCode {
  std::array<int, kNumSamples> distance{};  ///< interaction distance bins
  std::array<int, kNumSamples> region{};    ///< regions relative to the ego's pose at that step

  /// [d0..d4, p0..p4], the JSON layout and the decoder's input layout.
  [[nodiscard]] std::array<int, kInteractionCodeLength> to_array() const;
  [[nodiscard]] static InteractionCode from_array(const std::array<int, kInteractionCodeLength>& a);
  bool operator==(const InteractionCode& o) const { return to_array() == o.to_array(); }
  bool operator!=(const InteractionCode& o) const { return !(*this == o); }
};

/// All codes of one scene. vehicles[0] / interactions[0] are the ego; the others are ordered
/// nearest to the ego at step 0 first. A well-formed value has vehicles.size() ==
/// interactions.size() >= 1 (both parsers require at least the ego row of each block; the row counts
/// agreeing is validate_codes's "interaction_count" rule).
struct SceneCodes {
  MapCode map;
  std::vector<VehicleCode> vehicles;
  std::vector<InteractionCode> interactions;

  [[nodiscard]] int num_vehicles() const { return static_cast<int>(vehicles.size()); }
  bool operator==(const SceneCodes& o) const {
    return map == o.map && vehicles == o.vehicles && interactions == o.interactions;
  }
  bool operator!=(const SceneCodes& o) const { return !(*this == o); }
};

}  // namespace itraj::codes
