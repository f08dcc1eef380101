// The codes-only baseline (generate/baseline.h; docs/baseline.md): the options, the report and
// the per-row loop. The steps of a row are in placement.h; lanes and routes in lane_graph.h and
// route.h; speed profiles in speed_profile.h.
#include "interacttraj/generate/baseline.h"

#include <algorithm>
#include <cmath>

#include "generate/lane_graph.h"
#include "generate/placement.h"
#include "interacttraj/codes/code_book.h"
#include "interacttraj/core/error.h"

namespace itraj::generate {

using codes::CodeOptions;
using codes::VehicleCode;
using scene::Map;

namespace {

void check_codes(const codes::SceneCodes& c, const CodeOptions& o) {
  ITRAJ_CHECK(!c.vehicles.empty(), "baseline: the codes have no vehicle row (expected at least the ego, V1)");
  for (size_t i = 0; i < c.vehicles.size(); ++i) {
    const VehicleCode& v = c.vehicles[i];
    const int row = static_cast<int>(i) + 1;
    if (i > 0) {
      ITRAJ_CHECK(v.region >= 0 && v.region < o.num_regions, "baseline: V%d[0] (region) must be in [0, %d], found %d",
                  row, o.num_regions - 1, v.region);
      ITRAJ_CHECK(v.distance >= 0 && v.distance <= o.max_vehicle_distance_bin(),
                  "baseline: V%d[1] (distance bin) must be in [0, %d], found %d", row, o.max_vehicle_distance_bin(),
                  v.distance);
      ITRAJ_CHECK(v.direction >= 0 && v.direction < codes::kNumDirections,
                  "baseline: V%d[2] (direction) must be in [0, 3], found %d", row, v.direction);
    }
    for (int k = 0; k < codes::kNumSpeedSamples; ++k) {
      const int s = v.speed[static_cast<size_t>(k)];
      ITRAJ_CHECK(s == codes::kMissing || (s >= 0 && s <= o.max_speed_bin()),
                  "baseline: V%d[%d] (speed bin) must be in [0, %d] or %d (missing), found %d", row, 3 + k,
                  o.max_speed_bin(), codes::kMissing, s);
    }
    ITRAJ_CHECK(v.type >= 0 && v.type < codes::kNumTrajectoryTypes,
                "baseline: V%d[9] (trajectory type) must be in [0, 5], found %d", row, v.type);
  }
  for (size_t i = 1; i < c.interactions.size() && i < c.vehicles.size(); ++i) {
    const codes::InteractionCode& ic = c.interactions[i];
    const int row = static_cast<int>(i) + 1;
    for (int k = 0; k < codes::kNumSamples; ++k) {
      const int d = ic.distance[static_cast<size_t>(k)], p = ic.region[static_cast<size_t>(k)];
      ITRAJ_CHECK(d == codes::kMissing || (d >= 0 && d <= o.max_interaction_distance_bin()),
                  "baseline: I%d[%d] (interaction distance bin d%d) must be in [0, %d] or %d (missing), found %d", row,
                  k, k, o.max_interaction_distance_bin(), codes::kMissing, d);
      ITRAJ_CHECK(p == codes::kMissing || (p >= 0 && p < o.num_regions),
                  "baseline: I%d[%d] (interaction region p%d) must be in [0, %d] or %d (missing), found %d", row,
                  codes::kNumSamples + k, k, o.num_regions - 1, codes::kMissing, p);
    }
  }
}

}  // namespace

// ---- Options and report ----------------------------------------------------------------------------

void BaselineOptions::validate() const {
  auto positive = [](const char* name, double v) {
    ITRAJ_CHECK(std::isfinite(v) && v > 0, "baseline options: %s must be a finite value > 0, found %g", name, v);
  };
  auto non_negative = [](const char* name, double v) {
    ITRAJ_CHECK(std::isfinite(v) && v >= 0, "baseline options: %s must be a finite value >= 0, found %g", name, v);
  };
  positive("dt_s", dt_s);
  positive("window_s", window_s);
  positive("length_m", length_m);
  positive("width_m", width_m);
  non_negative("height_m", height_m);
  non_negative("max_snap_distance_m", max_snap_distance_m);
  non_negative("ego_max_lane_distance_m", ego_max_lane_distance_m);
  positive("slide_step_m", slide_step_m);
  ITRAJ_CHECK(max_candidate_lanes >= 1 && max_candidate_lanes <= 100,
              "baseline options: max_candidate_lanes must be in [1, 100], found %d", max_candidate_lanes);
  ITRAJ_CHECK(max_routes >= 1 && max_routes <= 100, "baseline options: max_routes must be in [1, 100], found %d",
              max_routes);
  ITRAJ_CHECK(std::isfinite(speed_fraction_spread) && speed_fraction_spread >= 0 && speed_fraction_spread <= 1,
              "baseline options: speed_fraction_spread must be in [0, 1], found %g", speed_fraction_spread);
  positive("cell_scan_step_m", cell_scan_step_m);
  non_negative("clearance_longitudinal_m", clearance_longitudinal_m);
  non_negative("clearance_lateral_m", clearance_lateral_m);
  non_negative("lane_change_start_s", lane_change_start_s);
  positive("lane_change_duration_s", lane_change_duration_s);
  non_negative("neighbor_min_offset_m", neighbor_min_offset_m);
  positive("neighbor_max_offset_m", neighbor_max_offset_m);
  ITRAJ_CHECK(speed_bin_fraction >= 0 && speed_bin_fraction <= 1,
              "baseline options: speed_bin_fraction must be in [0, 1], found %g", speed_bin_fraction);
  ITRAJ_CHECK(slide_steps >= 0 && slide_steps <= 100, "baseline options: slide_steps must be in [0, 100], found %d",
              slide_steps);
  ITRAJ_CHECK(num_steps >= 0, "baseline options: num_steps must be >= 0, found %d", num_steps);
  ITRAJ_CHECK(steps() >= 1 && steps() <= 100000,
              "baseline options: the window must have 1..100000 steps, found %d (window_s %g, dt_s %g)", steps(),
              window_s, dt_s);
}

int32_t BaselineOptions::steps() const {
  if (num_steps > 0) return num_steps;
  const double t = std::round(window_s / dt_s);
  return t > 0 && t < 1e6 ? static_cast<int32_t>(t) : 0;
}

const char* to_string(Placement p) { return p == Placement::kLane ? "lane" : "free"; }

int BaselineReport::num_free() const {
  return static_cast<int>(
      std::count_if(vehicles.begin(), vehicles.end(), [](const auto& v) { return v.placement == Placement::kFree; }));
}
int BaselineReport::num_turns_not_found() const {
  return static_cast<int>(
      std::count_if(vehicles.begin(), vehicles.end(), [](const auto& v) { return v.turn_requested && !v.turn_found; }));
}
int BaselineReport::num_missing_neighbors() const {
  return static_cast<int>(std::count_if(vehicles.begin(), vehicles.end(), [](const auto& v) {
    return v.lane_change_requested && !v.neighbor_lane_found;
  }));
}
int BaselineReport::num_overlapping_starts() const {
  return static_cast<int>(
      std::count_if(vehicles.begin(), vehicles.end(), [](const auto& v) { return v.overlaps_at_start; }));
}
int BaselineReport::num_types_not_reproduced() const {
  return static_cast<int>(
      std::count_if(vehicles.begin(), vehicles.end(), [](const auto& v) { return !v.type_reproduced; }));
}
int BaselineReport::num_overlapping_tracks() const {
  return static_cast<int>(
      std::count_if(vehicles.begin(), vehicles.end(), [](const auto& v) { return v.overlap_steps > 0; }));
}
int BaselineReport::num_interaction_samples() const {
  int n = 0;
  for (const auto& v : vehicles) n += v.interaction_samples;
  return n;
}
int BaselineReport::num_interaction_mismatches() const {
  int n = 0;
  for (const auto& v : vehicles) n += v.interaction_mismatches;
  return n;
}
int BaselineReport::num_bins_not_preserved() const {
  return static_cast<int>(
      std::count_if(vehicles.begin(), vehicles.end(), [](const auto& v) { return !v.bins_preserved; }));
}

// ---- The generator -----------------------------------------------------------------------------------

scene::Scene generate_baseline(const codes::SceneCodes& codes, const Map& map, const CodeOptions& o,
                               const BaselineOptions& bo, BaselineReport* report) {
  o.validate();
  bo.validate();
  check_codes(codes, o);
  const int32_t T = bo.steps();
  const double dt = bo.dt_s;
  const detail::LaneGraph graph(map);

  scene::Scene out;
  out.dt_s = dt;
  out.num_steps = T;
  out.frame = scene::FrameKind::kEgoAtWindowStart;
  out.ego_index = 0;
  out.current_time_index = 0;
  out.map = map;
  out.provenance.source = "generated";
  out.provenance.scenario_id = "baseline";
  out.timestamps_s.resize(static_cast<size_t>(T));
  for (int32_t t = 0; t < T; ++t) out.timestamps_s[static_cast<size_t>(t)] = t * dt;

  detail::GeneratorState state(map, graph, o, bo, T, dt);

  BaselineReport local_report;
  for (size_t row = 0; row < codes.vehicles.size(); ++row) {
    detail::RowPlacement placement(state, codes, row);
    out.agents.push_back(placement.place());
    local_report.vehicles.push_back(std::move(placement.report()));
  }
  if (report) *report = std::move(local_report);
  return out;
}

}  // namespace itraj::generate
