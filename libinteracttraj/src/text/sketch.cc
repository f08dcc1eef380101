#include "sketch.h"

#include <algorithm>
#include <cmath>

#include "interacttraj/core/error.h"

namespace itraj::text::detail {

using codes::kNumSamples;
using codes::kNumSpeedSamples;
using geometry::kPi;
using geometry::Vec2;

SpeedKnots knot_times(const codes::CodeOptions& o, double window_s) {
  SpeedKnots t{};
  for (int k = 0; k < kNumSamples; ++k) t[static_cast<size_t>(k)] = k * o.sample_interval_s;
  t[kNumSamples] = std::max(window_s, t[kNumSamples - 1]);
  return t;
}

double speed_at(const SpeedKnots& v, const SpeedKnots& t, double s) {
  if (s <= t[0]) return v[0];
  for (size_t k = 0; k + 1 < v.size(); ++k) {
    if (s <= t[k + 1]) {
      const double span = t[k + 1] - t[k];
      if (span <= 0) return v[k + 1];
      const double u = (s - t[k]) / span;
      return v[k] + (v[k + 1] - v[k]) * u;
    }
  }
  return v.back();
}

double path_length(const SpeedKnots& v, const SpeedKnots& t, double s) {
  double total = 0.0;
  for (size_t k = 0; k + 1 < v.size(); ++k) {
    if (s <= t[k]) return total;
    const double b = std::min(s, t[k + 1]);
    const double span = b - t[k];
    if (span > 0) total += 0.5 * (v[k] + speed_at(v, t, b)) * span;
  }
  if (s > t.back()) total += v.back() * (s - t.back());
  return total;
}

namespace {

double smoothstep(double u) {
  if (u <= 0) return 0;
  if (u >= 1) return 1;
  return 0.5 - 0.5 * std::cos(kPi * u);
}

double lateral_at(const SketchVehicle& v, double t) {
  double lat = 0;
  for (const LaneChange& c : v.lane_changes) {
    const double span = std::max(c.t1_s - c.t0_s, 1e-3);
    lat += c.direction * c.width_m * smoothstep((t - c.t0_s) / span);
  }
  return lat;
}

// Pose on the base path (straight, optional arc, straight) at path length s.
Pose base_pose(const SketchVehicle& v, double s) {
  const Vec2 u{std::cos(v.heading_rad), std::sin(v.heading_rad)};
  if (v.turn == 0 || s <= v.turn_start_m) return {v.start + u * s, v.heading_rad};
  const Vec2 n = Vec2{-u.y, u.x} * static_cast<double>(v.turn);  // towards the turn's centre
  const Vec2 p0 = v.start + u * v.turn_start_m;
  const double R = v.turn_radius_m;
  const double arc = R * kPi / 2;
  const double a = std::min(s - v.turn_start_m, arc) / R;
  Vec2 p = p0 + u * (R * std::sin(a)) + n * (R * (1 - std::cos(a)));
  const double h = v.heading_rad + v.turn * a;
  if (s > v.turn_start_m + arc) {
    const Vec2 u2{std::cos(h), std::sin(h)};
    p = p + u2 * (s - v.turn_start_m - arc);
  }
  return {p, h};
}

}  // namespace

Pose pose_at(const SketchVehicle& v, const SpeedKnots& times, double t) {
  const double s = path_length(v.speed, times, t);
  const Pose b = base_pose(v, s);
  const double lat = lateral_at(v, t);
  const Vec2 n{-std::sin(b.heading_rad), std::cos(b.heading_rad)};
  Pose p{b.position + n * lat, b.heading_rad};
  // The heading leans into a lane change: atan(lateral rate / speed).
  const double dt = 0.05;
  const double dlat = (lateral_at(v, t + dt) - lateral_at(v, t - dt)) / (2 * dt);
  const double sp = std::max(speed_at(v.speed, times, t), 0.5);
  if (dlat != 0) p.heading_rad += std::atan2(dlat, sp);
  return p;
}

codes::SceneCodes discretise(const std::vector<SketchVehicle>& vehicles,
                             const std::vector<codes::TrajectoryType>& types, const codes::MapCode& map,
                             const codes::CodeOptions& o, double window_s) {
  ITRAJ_ASSERT(!vehicles.empty() && vehicles.size() == types.size());
  const SpeedKnots times = knot_times(o, window_s);
  codes::SceneCodes c;
  c.map = map;
  std::array<Pose, kNumSamples> ego{};
  for (int k = 0; k < kNumSamples; ++k)
    ego[static_cast<size_t>(k)] = pose_at(vehicles[0], times, times[static_cast<size_t>(k)]);
  for (size_t i = 0; i < vehicles.size(); ++i) {
    const SketchVehicle& v = vehicles[i];
    codes::VehicleCode vc;
    if (i == 0) {
      vc.region = codes::kEgoRegion;
      vc.distance = 0;
      vc.direction = 0;
    } else {
      vc.region = codes::region_of_offset(v.start, 0.0, o.num_regions);
      vc.distance = codes::distance_bin(v.start.norm(), o.vehicle_distance_gap_m, o.distance_range_m);
      vc.direction = static_cast<int>(codes::direction_of(v.heading_rad));
    }
    const bool stop = types[i] == codes::TrajectoryType::kStop;
    for (int k = 0; k < kNumSpeedSamples; ++k) {
      vc.speed[static_cast<size_t>(k)] = stop ? 0 : codes::speed_bin(v.speed[static_cast<size_t>(k)], o);
    }
    vc.type = static_cast<int>(types[i]);
    codes::InteractionCode ic;
    if (i > 0) {
      for (int k = 0; k < kNumSamples; ++k) {
        const Pose p = pose_at(v, times, times[static_cast<size_t>(k)]);
        const Vec2 rel = p.position - ego[static_cast<size_t>(k)].position;
        ic.distance[static_cast<size_t>(k)] =
            codes::distance_bin(rel.norm(), o.interaction_distance_gap_m, o.distance_range_m);
        ic.region[static_cast<size_t>(k)] =
            codes::region_of_offset(rel, ego[static_cast<size_t>(k)].heading_rad, o.num_regions);
      }
      // Sample 0 is the vehicle code's own placement (the ego has not moved yet).
      ic.region[0] = vc.region;
    }
    c.vehicles.push_back(vc);
    c.interactions.push_back(ic);
  }
  return c;
}

}  // namespace itraj::text::detail
