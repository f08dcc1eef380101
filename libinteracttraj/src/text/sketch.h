// A kinematic sketch of a scene (internal to the text module): every vehicle's start pose in the
// ego frame, its speed at the sample times and its manoeuvres (lane changes, one turn). The
// interpreter's planner builds one; discretise() turns it into codes with the code book's own
// functions (region_of_offset, distance_bin, speed_bin), exactly as Psi reads a real scene.
//
// Frame: the ego at the origin heading +x at t = 0; metres, seconds, m/s, radians (CCW).
#pragma once

#include <array>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"
#include "interacttraj/geometry/vec2.h"

namespace itraj::text::detail {

/// Sample times: t_k = k * sample_interval_s for k = 0..4, then the window's end.
using SpeedKnots = std::array<double, codes::kNumSpeedSamples>;

[[nodiscard]] SpeedKnots knot_times(const codes::CodeOptions& options, double window_s);

struct LaneChange {
  int direction = 0;  ///< +1 to the left, -1 to the right
  double t0_s = 1.0;  ///< start and end of the lateral move (smooth)
  double t1_s = 3.0;
  double width_m = 3.5;
};

struct SketchVehicle {
  geometry::Vec2 start;      ///< position at t = 0
  double heading_rad = 0.0;  ///< heading at t = 0
  SpeedKnots speed{};        ///< m/s at the knot times (linear in between, constant after)
  std::vector<LaneChange> lane_changes;
  int turn = 0;               ///< +1 left, -1 right, 0 none: a 90 degree arc
  double turn_start_m = 0.0;  ///< path length at which the arc starts
  double turn_radius_m = 10.0;
};

struct Pose {
  geometry::Vec2 position;
  double heading_rad = 0.0;
};

/// Path length travelled by t [m] for speed knots at `times`.
[[nodiscard]] double path_length(const SpeedKnots& speed, const SpeedKnots& times, double t_s);
/// Speed at t (linear between knots).
[[nodiscard]] double speed_at(const SpeedKnots& speed, const SpeedKnots& times, double t_s);
/// Pose of a vehicle at t.
[[nodiscard]] Pose pose_at(const SketchVehicle& v, const SpeedKnots& times, double t_s);

/// The codes of a sketch: row i = vehicles[i] (row 0 the ego), types[i] its trajectory type.
[[nodiscard]] codes::SceneCodes discretise(const std::vector<SketchVehicle>& vehicles,
                                           const std::vector<codes::TrajectoryType>& types, const codes::MapCode& map,
                                           const codes::CodeOptions& options, double window_s);

}  // namespace itraj::text::detail
