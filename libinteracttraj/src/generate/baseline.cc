// The codes-only baseline (generate/baseline.h; docs/baseline.md).
#include "interacttraj/generate/baseline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/core/error.h"
#include "interacttraj/geometry/box_overlap.h"
#include "interacttraj/geometry/measured_polyline.h"
#include "interacttraj/geometry/polyline.h"

namespace itraj::generate {

using codes::CodeOptions;
using codes::Direction;
using codes::TrajectoryType;
using codes::VehicleCode;
using geometry::kPi;
using geometry::Vec2;
using scene::Lane;
using scene::Map;

namespace {

// Cost terms of a candidate (docs/baseline.md, "Choice"). An overlapping step outweighs every
// interaction mismatch a row can have (at most 5 samples x 2 fields x a few bins).
constexpr double kOverlapStepCost = 100.0;
constexpr double kMismatchCost = 1.0;        // a region or distance bin that differs ...
constexpr double kExtraBinCost = 0.5;        // ... plus this per further region / bin apart
constexpr double kNoNeighborCost = 5.0;      // lane change without a neighbour lane
constexpr double kStartClearanceCost = 0.5;  // inflated start box overlaps an earlier one
constexpr double kSpeedFractionCost = 0.25;  // speed off the bin centre (speed_bin_fraction)
constexpr double kSnapCostPerM = 0.01;       // target to start position
// Work limits per row (the candidates are scored lazily, cheapest lower bound first).
constexpr size_t kMaxCandidatesPerPass = 512;  // lower bounds, in enumeration order
constexpr int kMaxFullEvaluations = 64;       // tracks sampled and checked for overlaps
constexpr int kMaxClassifications = 12;       // Psi type checks

Vec2 unit(double heading_rad) { return {std::cos(heading_rad), std::sin(heading_rad)}; }

// ---- Path: a polyline sampled by arc length, extrapolated straight beyond both ends ------------

class Path {
 public:
  void add(Vec2 p) {
    if (!pts_.empty() && distance(pts_.back(), p) < 1e-6) return;
    pts_.push_back(p);
  }
  [[nodiscard]] bool empty() const { return pts_.empty(); }
  [[nodiscard]] size_t size() const { return pts_.size(); }
  [[nodiscard]] Vec2 back() const { return pts_.back(); }

  // Needs >= 2 distinct points (the caller adds a second one when the route has none).
  void finish() {
    ITRAJ_ASSERT(pts_.size() >= 2);
    cum_.assign(pts_.size(), 0.0);
    seg_heading_.assign(pts_.size() - 1, 0.0);
    for (size_t i = 0; i + 1 < pts_.size(); ++i) {
      const Vec2 d = pts_[i + 1] - pts_[i];
      cum_[i + 1] = cum_[i] + d.norm();
      seg_heading_[i] = std::atan2(d.y, d.x);
    }
    // Vertex tangents: the bisector of the two segments (the end segments' own headings at the
    // ends), so the tangent, and with it a lateral offset, is continuous along the path.
    vertex_heading_.assign(pts_.size(), 0.0);
    vertex_heading_.front() = seg_heading_.front();
    vertex_heading_.back() = seg_heading_.back();
    for (size_t i = 1; i + 1 < pts_.size(); ++i) {
      const double a = seg_heading_[i - 1];
      vertex_heading_[i] = a + 0.5 * geometry::wrap_angle(seg_heading_[i] - a);
    }
  }
  [[nodiscard]] double length() const { return cum_.back(); }

  [[nodiscard]] Vec2 point(double s) const {
    if (s <= 0) return pts_.front() + unit(seg_heading_.front()) * s;
    if (s >= length()) return pts_.back() + unit(seg_heading_.back()) * (s - length());
    const size_t i = segment(s);
    const double len = cum_[i + 1] - cum_[i];
    const double u = len > 0 ? (s - cum_[i]) / len : 0.0;
    return pts_[i] + (pts_[i + 1] - pts_[i]) * u;
  }

  // point(s) and tangent(s) with one search.
  void pose(double s, Vec2* p, double* heading) const {
    if (s <= 0 || s >= length()) {
      *p = point(s);
      *heading = tangent(s);
      return;
    }
    const size_t i = segment(s);
    const double len = cum_[i + 1] - cum_[i];
    const double u = len > 0 ? (s - cum_[i]) / len : 0.0;
    *p = pts_[i] + (pts_[i + 1] - pts_[i]) * u;
    const double a = vertex_heading_[i];
    *heading = geometry::wrap_angle(a + u * geometry::wrap_angle(vertex_heading_[i + 1] - a));
  }

  [[nodiscard]] double tangent(double s) const {
    if (s <= 0) return seg_heading_.front();
    if (s >= length()) return seg_heading_.back();
    const size_t i = segment(s);
    const double len = cum_[i + 1] - cum_[i];
    const double u = len > 0 ? (s - cum_[i]) / len : 0.0;
    const double a = vertex_heading_[i];
    return geometry::wrap_angle(a + u * geometry::wrap_angle(vertex_heading_[i + 1] - a));
  }

 private:
  [[nodiscard]] size_t segment(double s) const {
    const auto it = std::upper_bound(cum_.begin(), cum_.end(), s);
    size_t i = static_cast<size_t>(it - cum_.begin());
    i = i == 0 ? 0 : i - 1;
    return std::min(i, pts_.size() - 2);
  }
  std::vector<Vec2> pts_;
  std::vector<double> cum_, seg_heading_, vertex_heading_;
};

// ---- The lane graph of one map -------------------------------------------------------------------

using LanePose = geometry::PolylinePose;

struct LaneGraph {
  const Map* map = nullptr;
  std::unordered_map<int64_t, size_t> by_id;      // usable lanes only (>= 2 distinct points)
  std::vector<geometry::MeasuredPolyline> lanes;  // [lanes] arc lengths, headings, bounds
  std::vector<double> length;                     // [lanes]

  explicit LaneGraph(const Map& m) : map(&m) {
    const size_t n = m.lanes.size();
    lanes.reserve(n);
    length.assign(n, 0.0);
    for (size_t i = 0; i < n; ++i) {
      const auto& c = m.lanes[i].centerline;
      lanes.push_back(geometry::measure(c));
      length[i] = lanes[i].length();
      if (c.size() < 2 || !(length[i] > 1e-6)) continue;
      bool finite = true;
      for (const Vec2& p : c) finite = finite && std::isfinite(p.x) && std::isfinite(p.y);
      if (!finite) continue;
      by_id.emplace(m.lanes[i].id, i);  // first lane wins on duplicate ids
    }
  }
  [[nodiscard]] bool usable(size_t i) const {
    const auto it = by_id.find(map->lanes[i].id);
    return it != by_id.end() && it->second == i;
  }
  [[nodiscard]] const Lane& lane(size_t i) const { return map->lanes[i]; }
  [[nodiscard]] const std::vector<double>& arc(size_t i) const { return lanes[i].arc; }
  [[nodiscard]] std::vector<size_t> successors(size_t i) const {
    std::vector<size_t> out;
    for (const int64_t id : lane(i).exit_lanes) {
      const auto it = by_id.find(id);
      if (it != by_id.end() && std::find(out.begin(), out.end(), it->second) == out.end()) {
        out.push_back(it->second);
      }
    }
    return out;
  }
  // Heading change from the end of lane a to the end of lane b (a successor of a).
  [[nodiscard]] double turn(size_t a, size_t b) const {
    return geometry::wrap_angle(lanes[b].end_heading_rad - lanes[a].end_heading_rad);
  }
  // Distance from p to lane i's bounding box (a lower bound of the distance to the lane).
  [[nodiscard]] double box_distance(size_t i, Vec2 p) const {
    return std::sqrt(lanes[i].bounds.squared_distance_to(p));
  }
  // Farthest distance from p to lane i's bounding box (an upper bound of the distance to any of
  // its points).
  [[nodiscard]] double box_far(size_t i, Vec2 p) const { return lanes[i].bounds.farthest_distance_to(p); }
  // The projection of p onto lane i when the lane may pass within `reach` of p. Usable lanes only.
  [[nodiscard]] std::optional<geometry::PolylineProjection> project(size_t i, Vec2 p, double reach) const {
    if (box_distance(i, p) > reach) return std::nullopt;
    return lanes[i].project(lane(i).centerline, p);
  }
  // The point at arc s of lane i (clamped to the lane) and the heading of its segment. Usable
  // lanes only.
  [[nodiscard]] LanePose pose_at(size_t i, double s) const { return lanes[i].pose_at(lane(i).centerline, s); }
};

// +1 left, -1 right, 0 straight (wanted or measured).
int turn_class(double dh, double threshold) {
  if (dh >= threshold) return 1;
  if (dh <= -threshold) return -1;
  return 0;
}

int wanted_turn(int type) {
  if (type == static_cast<int>(TrajectoryType::kLeftTurn)) return 1;
  if (type == static_cast<int>(TrajectoryType::kRightTurn)) return -1;
  return 0;
}

// Lane sequences from `start` that are at least `needed_m` long (or end where the graph ends),
// the preferred first: at each fork the successor whose turn class is `want` (nearest +-90 deg)
// while that turn has not been taken, else the smallest |heading change|. Depth-first, at most
// max_routes sequences, no lane twice in one sequence.
std::vector<std::vector<size_t>> enumerate_routes(const LaneGraph& g, size_t start, double first_len,
                                                  double needed_m, int want, double threshold,
                                                  size_t max_routes) {
  struct Node {
    std::vector<size_t> seq;
    double acc;
    bool turned;
  };
  std::vector<std::vector<size_t>> out;
  std::vector<Node> stack{{{start}, first_len, false}};
  int expansions = 0;
  while (!stack.empty() && out.size() < max_routes && expansions < 4096) {
    Node n = std::move(stack.back());
    stack.pop_back();
    ++expansions;
    const size_t cur = n.seq.back();
    std::vector<size_t> succ;
    for (const size_t s : g.successors(cur)) {
      if (std::find(n.seq.begin(), n.seq.end(), s) == n.seq.end()) succ.push_back(s);
    }
    if (n.acc >= needed_m || succ.empty() || n.seq.size() >= 400) {
      out.push_back(std::move(n.seq));
      continue;
    }
    auto score = [&](size_t s) {
      const double dh = g.turn(cur, s);
      if (want != 0 && !n.turned && turn_class(dh, threshold) == want) {
        return std::fabs(dh - want * kPi / 2) - 10.0;  // the wanted turn before anything else
      }
      return std::fabs(dh);
    };
    std::stable_sort(succ.begin(), succ.end(), [&](size_t a, size_t b) { return score(a) < score(b); });
    for (auto it = succ.rbegin(); it != succ.rend(); ++it) {  // the preferred one on top
      Node next{n.seq, n.acc + g.length[*it],
                n.turned || (want != 0 && turn_class(g.turn(cur, *it), threshold) == want)};
      next.seq.push_back(*it);
      stack.push_back(std::move(next));
    }
  }
  return out;
}

// ---- Speeds --------------------------------------------------------------------------------------

// Monotone cubic Hermite interpolation (Fritsch-Carlson) of (t, v) knots, held constant outside.
std::vector<double> speed_profile(const std::vector<std::pair<double, double>>& knots, int32_t T,
                                  double dt) {
  std::vector<double> v(static_cast<size_t>(T), 0.0);
  if (knots.empty()) return v;
  const size_t n = knots.size();
  if (n == 1) {
    std::fill(v.begin(), v.end(), knots[0].second);
    return v;
  }
  std::vector<double> delta(n - 1), m(n, 0.0);
  for (size_t i = 0; i + 1 < n; ++i) {
    delta[i] = (knots[i + 1].second - knots[i].second) / (knots[i + 1].first - knots[i].first);
  }
  m[0] = delta[0];
  m[n - 1] = delta[n - 2];
  for (size_t i = 1; i + 1 < n; ++i) {
    if (delta[i - 1] * delta[i] <= 0) {
      m[i] = 0.0;
    } else {
      // Weighted harmonic mean (Fritsch-Butland): keeps each piece monotone.
      const double h0 = knots[i].first - knots[i - 1].first, h1 = knots[i + 1].first - knots[i].first;
      const double w1 = 2 * h1 + h0, w2 = h1 + 2 * h0;
      m[i] = (w1 + w2) / (w1 / delta[i - 1] + w2 / delta[i]);
    }
  }
  for (size_t i = 0; i + 1 < n; ++i) {  // end slopes must not overshoot either
    if (delta[i] == 0) {
      m[i] = m[i + 1] = 0.0;
      continue;
    }
    const double a = m[i] / delta[i], b = m[i + 1] / delta[i];
    const double s = a * a + b * b;
    if (s > 9) {
      const double tau = 3 / std::sqrt(s);
      m[i] = tau * a * delta[i];
      m[i + 1] = tau * b * delta[i];
    }
  }
  for (int32_t t = 0; t < T; ++t) {
    const double x = t * dt;
    double value;
    if (x <= knots.front().first) {
      value = knots.front().second;
    } else if (x >= knots.back().first) {
      value = knots.back().second;
    } else {
      size_t i = 0;
      while (i + 2 < n && x > knots[i + 1].first) ++i;
      const double h = knots[i + 1].first - knots[i].first;
      const double u = (x - knots[i].first) / h;
      const double u2 = u * u, u3 = u2 * u;
      value = (2 * u3 - 3 * u2 + 1) * knots[i].second + (u3 - 2 * u2 + u) * h * m[i] +
              (-2 * u3 + 3 * u2) * knots[i + 1].second + (u3 - u2) * h * m[i + 1];
    }
    v[static_cast<size_t>(t)] = std::max(0.0, value);
  }
  return v;
}

double smooth_step5(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10 + u * (-15 + 6 * u));
}

void check_codes(const codes::SceneCodes& c, const CodeOptions& o) {
  ITRAJ_CHECK(!c.vehicles.empty(), "baseline: the codes have no vehicle row (expected at least the ego, V1)");
  for (size_t i = 0; i < c.vehicles.size(); ++i) {
    const VehicleCode& v = c.vehicles[i];
    const int row = static_cast<int>(i) + 1;
    if (i > 0) {
      ITRAJ_CHECK(v.region >= 0 && v.region < o.num_regions,
                  "baseline: V%d[0] (region) must be in [0, %d], found %d", row, o.num_regions - 1, v.region);
      ITRAJ_CHECK(v.distance >= 0 && v.distance <= o.max_vehicle_distance_bin(),
                  "baseline: V%d[1] (distance bin) must be in [0, %d], found %d", row,
                  o.max_vehicle_distance_bin(), v.distance);
      ITRAJ_CHECK(v.direction >= 0 && v.direction < codes::kNumDirections,
                  "baseline: V%d[2] (direction) must be in [0, 3], found %d", row, v.direction);
    }
    for (int k = 0; k < codes::kNumSpeedSamples; ++k) {
      const int s = v.speed[static_cast<size_t>(k)];
      ITRAJ_CHECK(s == codes::kMissing || (s >= 0 && s <= o.max_speed_bin()),
                  "baseline: V%d[%d] (speed bin) must be in [0, %d] or %d (missing), found %d", row,
                  3 + k, o.max_speed_bin(), codes::kMissing, s);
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
                  "baseline: I%d[%d] (interaction distance bin d%d) must be in [0, %d] or %d (missing), found %d",
                  row, k, k, o.max_interaction_distance_bin(), codes::kMissing, d);
      ITRAJ_CHECK(p == codes::kMissing || (p >= 0 && p < o.num_regions),
                  "baseline: I%d[%d] (interaction region p%d) must be in [0, %d] or %d (missing), found %d",
                  row, codes::kNumSamples + k, k, o.num_regions - 1, codes::kMissing, p);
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
  ITRAJ_CHECK(max_routes >= 1 && max_routes <= 100,
              "baseline options: max_routes must be in [1, 100], found %d", max_routes);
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
  ITRAJ_CHECK(slide_steps >= 0 && slide_steps <= 100,
              "baseline options: slide_steps must be in [0, 100], found %d", slide_steps);
  ITRAJ_CHECK(num_steps >= 0, "baseline options: num_steps must be >= 0, found %d", num_steps);
  ITRAJ_CHECK(steps() >= 1 && steps() <= 100000,
              "baseline options: the window must have 1..100000 steps, found %d (window_s %g, dt_s %g)",
              steps(), window_s, dt_s);
}

int32_t BaselineOptions::steps() const {
  if (num_steps > 0) return num_steps;
  const double t = std::round(window_s / dt_s);
  return t > 0 && t < 1e6 ? static_cast<int32_t>(t) : 0;
}

const char* to_string(Placement p) { return p == Placement::kLane ? "lane" : "free"; }

int BaselineReport::num_free() const {
  return static_cast<int>(std::count_if(vehicles.begin(), vehicles.end(),
                                        [](const auto& v) { return v.placement == Placement::kFree; }));
}
int BaselineReport::num_turns_not_found() const {
  return static_cast<int>(std::count_if(vehicles.begin(), vehicles.end(),
                                        [](const auto& v) { return v.turn_requested && !v.turn_found; }));
}
int BaselineReport::num_missing_neighbors() const {
  return static_cast<int>(std::count_if(vehicles.begin(), vehicles.end(), [](const auto& v) {
    return v.lane_change_requested && !v.neighbor_lane_found;
  }));
}
int BaselineReport::num_overlapping_starts() const {
  return static_cast<int>(std::count_if(vehicles.begin(), vehicles.end(),
                                        [](const auto& v) { return v.overlaps_at_start; }));
}
int BaselineReport::num_types_not_reproduced() const {
  return static_cast<int>(std::count_if(vehicles.begin(), vehicles.end(),
                                        [](const auto& v) { return !v.type_reproduced; }));
}
int BaselineReport::num_overlapping_tracks() const {
  return static_cast<int>(std::count_if(vehicles.begin(), vehicles.end(),
                                        [](const auto& v) { return v.overlap_steps > 0; }));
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
  return static_cast<int>(std::count_if(vehicles.begin(), vehicles.end(),
                                        [](const auto& v) { return !v.bins_preserved; }));
}


// ---- The generator -----------------------------------------------------------------------------------

namespace {

// A row's time profile: speed, travelled arc length and validity per step; lane-change timing.
struct Motion {
  std::vector<double> v, s;
  std::vector<uint8_t> valid;
  double lc_start = 0.0, lc_duration = 1.0;
  double fraction = 0.5;
};

Motion motion_of(const VehicleCode& vc, int32_t T, double dt, const CodeOptions& o,
                 const BaselineOptions& bo, double fraction) {
  Motion m;
  m.fraction = fraction;
  std::array<int32_t, codes::kNumSpeedSamples> steps{};
  for (int k = 0; k < codes::kNumSamples; ++k) steps[static_cast<size_t>(k)] = o.sample_step(k, dt);
  steps[codes::kNumSamples] = T - 1;
  std::vector<std::pair<double, double>> knots;
  for (int k = 0; k < codes::kNumSpeedSamples; ++k) {
    const int32_t step = steps[static_cast<size_t>(k)];
    const int bin = vc.speed[static_cast<size_t>(k)];
    if (bin == codes::kMissing || step < 0 || step >= T) continue;
    const double t = step * dt;
    const double v = (bin + fraction) * o.speed_gap_mps;
    if (!knots.empty() && std::fabs(knots.back().first - t) < 1e-9) {
      knots.back().second = v;  // sample 4 and the last step coincide in a short window
    } else if (knots.empty() || t > knots.back().first) {
      knots.push_back({t, v});
    }
  }
  const bool stop = vc.type == static_cast<int>(TrajectoryType::kStop);
  m.v = stop ? std::vector<double>(static_cast<size_t>(T), 0.0) : speed_profile(knots, T, dt);
  m.s.assign(static_cast<size_t>(T), 0.0);
  for (int32_t t = 1; t < T; ++t) {
    const size_t i = static_cast<size_t>(t);
    m.s[i] = m.s[i - 1] + 0.5 * (m.v[i - 1] + m.v[i]) * dt;
  }
  // Validity: a trailing run of kMissing samples ends the track at its first sample step; an
  // interior kMissing sample is a one-step gap (the codes only say there was no state there).
  m.valid.assign(static_cast<size_t>(T), 1);
  if (bo.invalid_missing_tail && vc.speed[0] != codes::kMissing) {
    int last_known = 0;
    for (int k = 0; k < codes::kNumSpeedSamples; ++k) {
      if (vc.speed[static_cast<size_t>(k)] != codes::kMissing) last_known = k;
    }
    for (int k = 1; k < codes::kNumSpeedSamples; ++k) {
      if (vc.speed[static_cast<size_t>(k)] != codes::kMissing) continue;
      const int32_t step = steps[static_cast<size_t>(k)];
      if (step <= 0 || step >= T) continue;
      if (k > last_known) {
        for (int32_t t = step; t < T; ++t) m.valid[static_cast<size_t>(t)] = 0;
        break;
      }
      m.valid[static_cast<size_t>(step)] = 0;
    }
  }
  const double window_end = (T - 1) * dt;
  m.lc_duration = std::min(bo.lane_change_duration_s, std::max(window_end, dt));
  m.lc_start = std::clamp(bo.lane_change_start_s, 0.0, std::max(0.0, window_end - m.lc_duration));
  return m;
}

struct Route {
  Path path;
  std::vector<size_t> lanes;       // route lanes in order (empty: a straight free route)
  std::vector<double> lane_start;  // arc length (on path) where each route lane starts
  double origin = 0.0;             // arc from the start of the first lane to the path's start
};

// The path of a lane sequence over the arcs [from_m, to_m] from the start of its first lane: the
// centreline vertices there and two more on each side (so the vertex tangents, and with them the
// positions, are those of the whole sequence's path).
Route lane_route(const LaneGraph& g, const std::vector<size_t>& seq, double from_m, double to_m) {
  Route r;
  std::vector<std::pair<double, Vec2>> pts;  // arc from the first lane's start, point
  double at = 0.0;
  for (const size_t l : seq) {
    r.lanes.push_back(l);
    r.lane_start.push_back(at);
    const auto& c = g.lane(l).centerline;
    for (size_t k = 0; k < c.size(); ++k) pts.emplace_back(at + g.arc(l)[k], c[k]);
    at += g.length[l];
  }
  size_t lo = 0, hi = pts.size();
  while (lo + 1 < pts.size() && pts[lo + 1].first <= from_m) ++lo;  // last vertex at or before from
  for (size_t k = lo; k < pts.size(); ++k) {
    if (pts[k].first >= to_m) {
      hi = k + 1;
      break;
    }
  }
  lo = lo >= 2 ? lo - 2 : 0;
  hi = std::min(pts.size(), hi + 2);
  for (size_t k = lo; k < hi; ++k) r.path.add(pts[k].second);
  if (r.path.size() < 2) {  // a window inside a run of repeated points: the whole sequence
    r.path = Path();
    lo = 0;
    for (const auto& q : pts) r.path.add(q.second);
  }
  ITRAJ_ASSERT(r.path.size() >= 2);  // the first lane is usable: >= 2 distinct points
  r.path.finish();
  r.origin = pts[lo].first;
  for (double& x : r.lane_start) x -= r.origin;
  return r;
}

// A straight path from p along heading (free placement).
Route straight_route(Vec2 p, double heading, double length) {
  Route r;
  r.path.add(p);
  r.path.add(p + unit(heading) * std::max(1.0, length));
  r.path.finish();
  return r;
}

// Where a row drives: a route (lane sequence or straight line), its start, lateral offsets.
struct Plan {
  const Route* route = nullptr;
  bool on_lane = false;
  double s0 = 0.0;         // arc of the start on route->path
  double offset0 = 0.0;    // constant lateral offset from the route (the ego)
  double lc_offset = 0.0;  // signed lateral offset reached by the lane change (> 0 left)
  bool neighbor_found = false;
  double still_heading = 0.0;  // heading when the vehicle never moves and has no route tangent
};

// The signed offset (> 0 left) of the neighbour lane on side `sign` at the middle of the lane
// change: the route lane's listed neighbours first, then the nearest parallel lane on that side.
std::optional<double> neighbor_offset(const Plan& plan, const Motion& m, const LaneGraph& g,
                                      double sign, double dt, const BaselineOptions& bo) {
  const int32_t T = static_cast<int32_t>(m.s.size());
  const int32_t mid = std::clamp<int32_t>(
      static_cast<int32_t>(std::lround((m.lc_start + 0.5 * m.lc_duration) / dt)), 0, T - 1);
  const double arc = plan.s0 + m.s[static_cast<size_t>(mid)];
  const Path& path = plan.route->path;
  const double h = path.tangent(arc);
  const Vec2 tan = unit(h);
  const Vec2 p = path.point(arc) + Vec2{-tan.y, tan.x} * plan.offset0;
  const Map& map = *g.map;
  // A qualifying foot lies within 2 m along and neighbor_max_offset_m across: the lane passes
  // within hypot(2, max offset) of p.
  const double reach = std::hypot(2.0, bo.neighbor_max_offset_m);
  auto offset_to = [&](size_t i) -> std::optional<double> {
    const auto proj = g.project(i, p, reach);
    if (!proj || std::fabs(geometry::wrap_angle(proj->heading_rad - h)) > kPi / 6) return std::nullopt;
    const Vec2 d = g.pose_at(i, proj->arc_length_m).point - p;
    if (std::fabs(dot(d, tan)) > 2.0) return std::nullopt;  // p lies beyond that lane's end
    const double off = cross(tan, d);
    if (off * sign < bo.neighbor_min_offset_m || off * sign > bo.neighbor_max_offset_m) return std::nullopt;
    return off;
  };
  if (plan.on_lane) {
    size_t at = 0;
    for (size_t i = 0; i < plan.route->lanes.size(); ++i) {
      if (plan.route->lane_start[i] <= arc) at = i;
    }
    const Lane& l = map.lanes[plan.route->lanes[at]];
    for (const int64_t id : sign > 0 ? l.left_neighbors : l.right_neighbors) {
      const auto it = g.by_id.find(id);
      if (it == g.by_id.end()) continue;
      if (const auto off = offset_to(it->second)) return off;
    }
  }
  std::optional<double> best;
  for (size_t i = 0; i < map.lanes.size(); ++i) {
    if (!g.usable(i)) continue;
    const auto& rl = plan.route->lanes;
    if (std::find(rl.begin(), rl.end(), i) != rl.end()) continue;
    const auto off = offset_to(i);
    if (off && (!best || std::fabs(*off) < std::fabs(*best))) best = off;
  }
  return best;
}

// Position at step t: the route at the travelled arc plus the lateral offset (the ego starts at
// the origin). `tangent` (optional) receives the route tangent there (still_heading off lanes).
Vec2 position_at(const Plan& plan, const Motion& m, int32_t t, double dt, bool is_ego,
                 double* tangent = nullptr) {
  const size_t i = static_cast<size_t>(t);
  double lateral = plan.offset0;
  if (plan.lc_offset != 0.0) lateral += plan.lc_offset * smooth_step5((t * dt - m.lc_start) / m.lc_duration);
  Vec2 p;
  double h;
  plan.route->path.pose(plan.s0 + m.s[i], &p, &h);
  if (lateral != 0.0) p = p + Vec2{-std::sin(h), std::cos(h)} * lateral;
  if (tangent) *tangent = plan.on_lane ? h : plan.still_heading;
  if (is_ego && t == 0) p = {0.0, 0.0};
  return p;
}

// States of a plan: position_at every step, headings from central differences (the route
// tangent where the vehicle does not move). `buffer` is scratch space.
void sample(const Plan& plan, const Motion& m, bool is_ego, double dt, std::vector<scene::AgentState>* out,
            std::vector<std::pair<Vec2, double>>* buffer) {
  const int32_t T = static_cast<int32_t>(m.s.size());
  auto& pt = *buffer;  // position, route tangent
  pt.resize(static_cast<size_t>(T));
  for (int32_t t = 0; t < T; ++t) {
    auto& e = pt[static_cast<size_t>(t)];
    e.first = position_at(plan, m, t, dt, is_ego, &e.second);
  }
  out->assign(static_cast<size_t>(T), scene::AgentState{});
  for (int32_t t = 0; t < T; ++t) {
    const size_t i = static_cast<size_t>(t);
    if (!m.valid[i]) continue;
    const Vec2 d = pt[static_cast<size_t>(std::min(T - 1, t + 1))].first - pt[static_cast<size_t>(std::max(0, t - 1))].first;
    double h = d.norm() > 1e-4 ? std::atan2(d.y, d.x) : pt[i].second;
    if (is_ego && t == 0) h = 0.0;
    scene::AgentState& st = (*out)[i];
    st.x_m = pt[i].first.x;
    st.y_m = pt[i].first.y;
    st.heading_rad = geometry::wrap_angle(h);
    st.vx_mps = m.v[i] * std::cos(st.heading_rad);
    st.vy_mps = m.v[i] * std::sin(st.heading_rad);
    st.valid = true;
  }
}

// Psi's trajectory type of the states; map nullptr: without lanes.
int classify(const std::vector<scene::AgentState>& states, double dt, const CodeOptions& o, const Map* map,
             scene::Agent* scratch) {
  scratch->states = states;
  const codes::TrajectoryFeatures f =
      codes::trajectory_features(*scratch, dt, o, map && !map->lanes.empty() ? map : nullptr);
  return static_cast<int>(codes::classify_trajectory(f, o));
}

// ---- Boxes -------------------------------------------------------------------------------------------

using geometry::BoxAxes;

// Boxes whose interiors overlap by at most this much do not overlap (touching ones have IoU 0).
constexpr double kOverlapToleranceM = 1e-9;

bool overlap(const BoxAxes& a, const BoxAxes& b) { return geometry::interiors_overlap(a, b, kOverlapToleranceM); }

BoxAxes inflated_box(Vec2 c, double heading, const BaselineOptions& o) {
  return geometry::box_axes(c, heading, o.length_m + o.clearance_longitudinal_m, o.width_m + o.clearance_lateral_m);
}

bool clear_of(const std::vector<BoxAxes>& placed, const BoxAxes& b) {
  for (const BoxAxes& p : placed) {
    if (overlap(p, b)) return false;
  }
  return true;
}

// A generated track: the boxes at every step (valid steps only) and their bounding box.
struct Track {
  std::vector<BoxAxes> box;
  std::vector<double> heading;  // the states' headings (what Psi measures regions from)
  std::vector<uint8_t> valid;
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
};

void fill_track(const std::vector<scene::AgentState>& states, const BaselineOptions& o, Track* out) {
  Track& tr = *out;
  tr.box.resize(states.size());
  tr.heading.assign(states.size(), 0.0);
  tr.valid.assign(states.size(), 0);
  tr.x0 = tr.y0 = std::numeric_limits<double>::infinity();
  tr.x1 = tr.y1 = -tr.x0;
  for (size_t t = 0; t < states.size(); ++t) {
    const scene::AgentState& s = states[t];
    if (!s.valid) continue;
    tr.valid[t] = 1;
    tr.box[t] = geometry::box_axes(s.position(), s.heading_rad, o.length_m, o.width_m);
    tr.heading[t] = s.heading_rad;
    tr.x0 = std::min(tr.x0, s.x_m);
    tr.y0 = std::min(tr.y0, s.y_m);
    tr.x1 = std::max(tr.x1, s.x_m);
    tr.y1 = std::max(tr.y1, s.y_m);
  }
}

// Steps at which `cand` overlaps any of `tracks`.
int overlap_steps(const Track& cand, const std::vector<Track>& tracks, const BaselineOptions& o) {
  const double reach = std::hypot(o.length_m, o.width_m);  // two half diagonals
  std::vector<const Track*> near;
  for (const Track& tr : tracks) {
    if (tr.x0 > cand.x1 + reach || cand.x0 > tr.x1 + reach || tr.y0 > cand.y1 + reach ||
        cand.y0 > tr.y1 + reach) {
      continue;
    }
    near.push_back(&tr);
  }
  if (near.empty()) return 0;
  int n = 0;
  for (size_t t = 0; t < cand.box.size(); ++t) {
    if (!cand.valid[t]) continue;
    for (const Track* tr : near) {
      if (t < tr->valid.size() && tr->valid[t] && overlap(cand.box[t], tr->box[t])) {
        ++n;
        break;
      }
    }
  }
  return n;
}

// ---- Candidates -------------------------------------------------------------------------------------

double direction_heading(int direction) {
  switch (static_cast<Direction>(direction)) {
    case Direction::kParallelSame: return 0.0;
    case Direction::kParallelOpposite: return -kPi;
    case Direction::kPerpendicularUp: return kPi / 2;
    case Direction::kPerpendicularDown: return -kPi / 2;
  }
  return 0.0;
}

// A start position: on a lane (lane >= 0, arc s) or free (lane = -1, point p).
struct Start {
  int64_t lane = -1;     // index into map.lanes, -1 free
  double s = 0.0;        // arc on the lane from its first point
  double offset0 = 0.0;  // lateral offset kept while driving (the ego: its offset from the lane)
  Vec2 p;                // free start
};

// One candidate: a start, a route from it, a speed fraction; scored lazily.
struct Candidate {
  size_t start = 0, route = 0, motion = 0;
  Plan plan;
  double lb = 0.0;  // cost without the overlap term
  double interaction_cost = 0.0;
  double snap_m = 0.0;
  bool start_clear = true;
  int samples = 0, mismatches = 0;
};

// What a row must match at the interaction samples (kMissing: nothing).
struct InteractionTarget {
  std::array<int32_t, codes::kNumSamples> step{};
  std::array<int, codes::kNumSamples> distance{}, region{};
  bool any = false;
};

int region_difference(int a, int b, int n) {
  const int d = std::abs(a - b) % n;
  return std::min(d, n - d);
}

double mismatch_cost(int difference) {
  return difference == 0 ? 0.0 : kMismatchCost + kExtraBinCost * (difference - 1);
}

}  // namespace

scene::Scene generate_baseline(const codes::SceneCodes& codes, const Map& map, const CodeOptions& o,
                               const BaselineOptions& bo, BaselineReport* report) {
  o.validate();
  bo.validate();
  check_codes(codes, o);
  const int32_t T = bo.steps();
  const double dt = bo.dt_s;
  const LaneGraph graph(map);
  const double turn_threshold = o.turn_min_heading_change_rad;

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

  BaselineReport local_report;
  std::vector<std::pair<Vec2, double>> sample_buffer;
  std::vector<BoxAxes> placed;  // inflated start boxes of the rows so far
  std::vector<Track> tracks;  // their tracks (the ego's first)
  scene::Agent scratch;
  scratch.type = scene::AgentType::kVehicle;
  scratch.length_m = bo.length_m;
  scratch.width_m = bo.width_m;

  for (size_t row = 0; row < codes.vehicles.size(); ++row) {
    const VehicleCode& vc = codes.vehicles[row];
    const bool is_ego = row == 0;
    const int direction = is_ego ? 0 : vc.direction;
    const bool is_stop = vc.type == static_cast<int>(TrajectoryType::kStop);
    const int want = wanted_turn(vc.type);
    const bool lane_change = vc.type == static_cast<int>(TrajectoryType::kLeftLaneChange) ||
                             vc.type == static_cast<int>(TrajectoryType::kRightLaneChange);
    const double lc_sign = vc.type == static_cast<int>(TrajectoryType::kLeftLaneChange) ? 1.0 : -1.0;
    BaselineVehicleReport rep;
    rep.row = static_cast<int>(row);
    rep.turn_requested = want != 0;
    rep.lane_change_requested = lane_change;

    // ---- What the interaction code asks for, relative to the ego's generated track.
    InteractionTarget it;
    if (!is_ego && bo.use_interaction_codes && row < codes.interactions.size()) {
      const auto& ic = codes.interactions[row];
      for (int k = 0; k < codes::kNumSamples; ++k) {
        const size_t kk = static_cast<size_t>(k);
        it.step[kk] = o.sample_step(k, dt);
        const bool in_window = it.step[kk] >= 0 && it.step[kk] < T;
        it.distance[kk] = in_window ? ic.distance[kk] : codes::kMissing;
        it.region[kk] = in_window ? ic.region[kk] : codes::kMissing;
        it.any = it.any || it.distance[kk] != codes::kMissing || it.region[kk] != codes::kMissing;
      }
    }

    // ---- Speed profiles: the bin centre first, then the alternatives (interaction rows only).
    std::vector<Motion> motions{motion_of(vc, T, dt, o, bo, bo.speed_bin_fraction)};
    if (it.any && !is_stop && bo.speed_fraction_spread > 0) {
      for (const double f : {bo.speed_bin_fraction - bo.speed_fraction_spread,
                             bo.speed_bin_fraction + bo.speed_fraction_spread}) {
        const double fc = std::clamp(f, 0.05, 0.95);
        if (std::fabs(fc - bo.speed_bin_fraction) > 1e-9 &&
            std::none_of(motions.begin(), motions.end(), [&](const Motion& m) { return m.fraction == fc; })) {
          motions.push_back(motion_of(vc, T, dt, o, bo, fc));
        }
      }
    }
    double travel = 0.0;
    for (const Motion& m : motions) travel = std::max(travel, m.s.back());

    // ---- Target and candidate lanes.
    Vec2 target{0, 0};
    if (!is_ego) {
      target = unit(codes::region_center_rad(vc.region, o.num_regions)) * ((vc.distance + 0.5) * o.vehicle_distance_gap_m);
    }
    // Cheap rejections first: direction, then the distance annulus with a margin, then the exact
    // bins.
    const double ring_lo = std::max(0.0, vc.distance * o.vehicle_distance_gap_m - 0.01);
    const double ring_hi = vc.distance >= o.max_vehicle_distance_bin()
                               ? std::numeric_limits<double>::infinity()
                               : (vc.distance + 1) * o.vehicle_distance_gap_m + 0.01;
    auto bins_ok = [&](Vec2 p, double heading) {
      if (is_ego) return true;
      if (static_cast<int>(codes::direction_of(heading)) != vc.direction) return false;
      const double d2 = p.squared_norm();
      if (d2 < ring_lo * ring_lo || d2 > ring_hi * ring_hi) return false;
      return codes::region_of_offset(p, 0.0, o.num_regions) == vc.region &&
             codes::distance_bin(p.norm(), o.vehicle_distance_gap_m, o.distance_range_m) == vc.distance &&
             static_cast<int>(codes::direction_of(heading)) == vc.direction;
    };
    struct LaneCand {
      size_t lane;
      double dist, s_foot, lateral;
    };
    std::vector<LaneCand> cands;
    const double reach = is_ego ? bo.ego_max_lane_distance_m : bo.max_snap_distance_m;
    auto add_cand = [&](size_t i, double max_dist) {
      const auto proj = graph.project(i, target, max_dist);
      if (!proj || proj->distance_m > max_dist) return;
      if (static_cast<int>(codes::direction_of(proj->heading_rad)) != direction) return;
      cands.push_back({i, proj->distance_m, proj->arc_length_m, proj->lateral_m});
    };
    for (size_t i = 0; i < map.lanes.size(); ++i) {
      if (graph.usable(i)) add_cand(i, reach);
    }
    auto by_distance = [](const LaneCand& a, const LaneCand& b) { return a.dist < b.dist; };
    std::stable_sort(cands.begin(), cands.end(), by_distance);
    if (!is_ego) {
      // The listed neighbours of the two nearest lanes, a little farther than the snap reach.
      const size_t n = std::min<size_t>(2, cands.size());
      for (size_t c = 0; c < n; ++c) {
        const Lane& l = map.lanes[cands[c].lane];
        for (const auto* ids : {&l.left_neighbors, &l.right_neighbors}) {
          for (const int64_t id : *ids) {
            const auto f = graph.by_id.find(id);
            if (f == graph.by_id.end()) continue;
            if (std::any_of(cands.begin(), cands.end(), [&](const LaneCand& x) { return x.lane == f->second; })) continue;
            add_cand(f->second, reach + bo.neighbor_max_offset_m);
          }
        }
      }
      std::stable_sort(cands.begin(), cands.end(), by_distance);
    }
    if (cands.size() > static_cast<size_t>(bo.max_candidate_lanes)) cands.resize(static_cast<size_t>(bo.max_candidate_lanes));

    // ---- Starts: every slide on the candidate lanes that keeps the bins; else the cell scan;
    // else the nearest foot; no lane: free starts along the class heading.
    std::vector<Start> starts;
    for (const LaneCand& c : cands) {
      if (is_ego) {
        starts.push_back({static_cast<int64_t>(c.lane), c.s_foot, c.lateral, {}});
        continue;
      }
      for (int j = 0; j <= 2 * bo.slide_steps; ++j) {
        const int k = (j + 1) / 2 * (j % 2 == 1 ? 1 : -1);  // 0, +1, -1, +2, -2, ...
        const double sc = c.s_foot + k * bo.slide_step_m;
        if (sc < 0 || sc > graph.length[c.lane]) continue;
        const LanePose pose = graph.pose_at(c.lane, sc);
        if (bins_ok(pose.point, pose.heading_rad)) starts.push_back({static_cast<int64_t>(c.lane), sc, 0.0, {}});
      }
    }
    if (!is_ego && starts.empty()) {
      // Nothing near the target keeps the bins: the lane points inside the row's cell (its region,
      // distance bin and direction), per lane the one nearest the target and the nearest clear
      // one, clear ones and nearest lanes first.
      struct CellHit {
        size_t lane;
        double s, dist;
        bool clear;
      };
      std::vector<CellHit> hits;
      const double r_lo = vc.distance * o.vehicle_distance_gap_m;
      const double r_hi = vc.distance >= o.max_vehicle_distance_bin() ? std::numeric_limits<double>::infinity()
                                                                      : (vc.distance + 1) * o.vehicle_distance_gap_m;
      for (size_t i = 0; i < map.lanes.size(); ++i) {
        if (!graph.usable(i)) continue;
        if (graph.box_distance(i, {0, 0}) > r_hi + 1e-6 || graph.box_far(i, {0, 0}) < r_lo - 1e-6) continue;
        std::optional<CellHit> best_clear, best_any;
        const int n = static_cast<int>(std::ceil(graph.length[i] / bo.cell_scan_step_m));
        for (int k = 0; k <= n; ++k) {
          const double sc = std::min(graph.length[i], k * bo.cell_scan_step_m);
          const LanePose pose = graph.pose_at(i, sc);
          if (!bins_ok(pose.point, pose.heading_rad)) continue;
          const double d = distance(pose.point, target);
          if (!best_any || d < best_any->dist) best_any = CellHit{i, sc, d, false};
          if ((!best_clear || d < best_clear->dist) && clear_of(placed, inflated_box(pose.point, pose.heading_rad, bo))) {
            best_clear = CellHit{i, sc, d, true};
          }
        }
        if (best_clear) hits.push_back(*best_clear);
        if (best_any && (!best_clear || best_any->s != best_clear->s)) hits.push_back(*best_any);
      }
      std::stable_sort(hits.begin(), hits.end(), [](const CellHit& a, const CellHit& b) {
        return a.clear != b.clear ? a.clear : a.dist < b.dist;
      });
      if (hits.size() > 2 * static_cast<size_t>(bo.max_candidate_lanes)) hits.resize(2 * static_cast<size_t>(bo.max_candidate_lanes));
      for (const CellHit& h : hits) starts.push_back({static_cast<int64_t>(h.lane), h.s, 0.0, {}});
    }
    if (starts.empty() && !cands.empty()) {
      starts.push_back({static_cast<int64_t>(cands.front().lane), cands.front().s_foot, 0.0, {}});
      rep.bins_preserved = false;
      rep.note = "no position on a fitting lane keeps the code's region and distance bin";
    }
    const bool free = starts.empty();
    const double free_heading = is_ego ? 0.0 : direction_heading(direction);
    if (free) {
      for (int j = 0; j <= (is_ego ? 0 : 2 * bo.slide_steps); ++j) {
        const int k = (j + 1) / 2 * (j % 2 == 1 ? 1 : -1);
        const Vec2 q = target + unit(free_heading) * (k * bo.slide_step_m);
        if (j == 0 || bins_ok(q, free_heading)) starts.push_back({-1, 0.0, 0.0, q});
      }
    }

    // ---- Routes per start lane (one list per lane, from the lane's start); routes that agree
    // over the distance driven are one.
    std::vector<Route> routes;
    std::vector<std::vector<size_t>> routes_of(starts.size());
    {
      std::vector<std::pair<int64_t, std::vector<size_t>>> lane_routes;  // lane -> route indices
      for (size_t si = 0; si < starts.size(); ++si) {
        const Start& st = starts[si];
        if (st.lane < 0) {
          routes_of[si].push_back(routes.size());
          routes.push_back(straight_route(st.p, free_heading, travel + 1.0));
          continue;
        }
        auto found = std::find_if(lane_routes.begin(), lane_routes.end(),
                                  [&](const auto& lr) { return lr.first == st.lane; });
        if (found == lane_routes.end()) {
          const size_t lane = static_cast<size_t>(st.lane);
          double s_min = graph.length[lane], s_max = 0.0;
          for (const Start& o2 : starts) {
            if (o2.lane != st.lane) continue;
            s_min = std::min(s_min, o2.s);
            s_max = std::max(s_max, o2.s);
          }
          const auto seqs = enumerate_routes(graph, lane, graph.length[lane] - s_max, travel + 20.0, want,
                                             turn_threshold, is_stop ? 1 : static_cast<size_t>(bo.max_routes));
          std::vector<std::vector<size_t>> prefixes;
          std::vector<size_t> ids;
          for (const auto& seq : seqs) {
            std::vector<size_t> prefix;
            double at = 0.0;
            for (const size_t l : seq) {
              if (at > s_max + travel + 1.0) break;
              prefix.push_back(l);
              at += graph.length[l];
            }
            if (std::find(prefixes.begin(), prefixes.end(), prefix) != prefixes.end()) continue;
            // The lanes driven on and one more (the tangent at the end of the last one).
            const std::vector<size_t> used(seq.begin(), seq.begin() + static_cast<std::ptrdiff_t>(
                                                                 std::min(seq.size(), prefix.size() + 1)));
            prefixes.push_back(std::move(prefix));
            ids.push_back(routes.size());
            routes.push_back(lane_route(graph, used, s_min, s_max + travel));
          }
          lane_routes.emplace_back(st.lane, std::move(ids));
          found = lane_routes.end() - 1;
        }
        routes_of[si] = found->second;
      }
    }

    // ---- Candidates and their lower bounds (everything but the overlap term).
    const Track* ego_track = tracks.empty() ? nullptr : &tracks.front();
    auto score_lb = [&](Candidate& c) {
      const Start& st = starts[c.start];
      const Motion& m = motions[c.motion];
      Plan& plan = c.plan;
      plan.route = &routes[c.route];
      plan.on_lane = st.lane >= 0;
      plan.s0 = st.s - plan.route->origin;
      plan.offset0 = st.offset0;
      plan.still_heading = plan.on_lane ? 0.0 : free_heading;
      if (lane_change && !is_stop) {
        const auto off = neighbor_offset(plan, m, graph, lc_sign, dt, bo);
        plan.neighbor_found = off.has_value();
        plan.lc_offset = off ? *off : lc_sign * o.lane_width_m;
      }
      double h0 = 0.0;
      const Vec2 p0 = position_at(plan, m, 0, dt, is_ego, &h0);
      c.snap_m = is_ego ? std::fabs(st.offset0) : distance(p0, target);
      c.start_clear = is_ego || clear_of(placed, inflated_box(p0, h0, bo));
      double cost = kSnapCostPerM * c.snap_m + (c.start_clear ? 0.0 : kStartClearanceCost);
      if (lane_change && !is_stop && !plan.neighbor_found) cost += kNoNeighborCost;
      if (c.motion != 0) cost += kSpeedFractionCost;
      if (it.any && ego_track) {
        for (size_t k = 0; k < static_cast<size_t>(codes::kNumSamples); ++k) {
          const int32_t t = it.step[k];
          if (it.distance[k] == codes::kMissing && it.region[k] == codes::kMissing) continue;
          if (!m.valid[static_cast<size_t>(t)] || !ego_track->valid[static_cast<size_t>(t)]) continue;
          const Vec2 rel = (t == 0 ? p0 : position_at(plan, m, t, dt, is_ego)) - ego_track->box[static_cast<size_t>(t)].center;
          ++c.samples;
          if (it.distance[k] != codes::kMissing) {
            const int d = codes::distance_bin(rel.norm(), o.interaction_distance_gap_m, o.distance_range_m);
            const int diff = std::abs(d - it.distance[k]);
            c.mismatches += diff != 0;
            c.interaction_cost += mismatch_cost(diff);
          }
          if (it.region[k] != codes::kMissing) {
            const int r = codes::region_of_offset(rel, ego_track->heading[static_cast<size_t>(t)], o.num_regions);
            const int diff = region_difference(r, it.region[k], o.num_regions);
            c.mismatches += diff != 0;
            c.interaction_cost += mismatch_cost(diff);
          }
        }
      }
      c.lb = cost + c.interaction_cost;
    };

    // Lazy choice: cheapest lower bound first; full cost = lb + overlap term; the first
    // candidate of the code's type at each cost level wins.
    struct Best {
      std::optional<Candidate> c;
      double cost = std::numeric_limits<double>::infinity();
      int overlap_steps = 0;
    };
    Best typed, any;
    int full_evaluations = 0, classifications = 0;
    std::vector<scene::AgentState> states;
    Track cand_track;
    auto run_pass = [&](size_t motion_begin, size_t motion_end) {
      std::vector<Candidate> cs;
      for (size_t mi = motion_begin; mi < motion_end; ++mi) {
        for (size_t si = 0; si < starts.size(); ++si) {
          for (const size_t ri : routes_of[si]) {
            if (cs.size() >= kMaxCandidatesPerPass) break;
            Candidate c;
            c.start = si;
            c.route = ri;
            c.motion = mi;
            score_lb(c);
            cs.push_back(c);
          }
        }
      }
      rep.candidates += static_cast<int>(cs.size());
      std::stable_sort(cs.begin(), cs.end(), [](const Candidate& a, const Candidate& b) { return a.lb < b.lb; });
      for (const Candidate& c : cs) {
        if (c.lb >= typed.cost) break;
        if (full_evaluations >= kMaxFullEvaluations) break;
        // Past the type-check limit only an untyped best can still improve.
        if (classifications >= kMaxClassifications && (typed.c || c.lb >= any.cost)) break;
        ++full_evaluations;
        sample(c.plan, motions[c.motion], is_ego, dt, &states, &sample_buffer);
        int ov = 0;
        if (!tracks.empty()) {
          fill_track(states, bo, &cand_track);
          ov = overlap_steps(cand_track, tracks, bo);
        }
        const double cost = c.lb + kOverlapStepCost * ov;
        if (cost >= typed.cost) continue;
        bool of_type = is_stop;
        if (!of_type && classifications < kMaxClassifications) {
          ++classifications;
          // A turn is decided without the lanes (Psi's turn rule does not read them).
          of_type = classify(states, dt, o, want != 0 ? nullptr : &map, &scratch) == vc.type;
        }
        if (of_type) {
          typed = {c, cost, ov};
        } else if (cost < any.cost) {
          any = {c, cost, ov};
        }
      }
    };
    run_pass(0, 1);
    if (motions.size() > 1) {
      const Best& so_far = typed.c ? typed : any;
      if (!so_far.c || so_far.c->interaction_cost > 0) run_pass(1, motions.size());
    }
    rep.type_reproduced = typed.c.has_value();
    const Best& best = typed.c ? typed : any;
    ITRAJ_ASSERT(best.c.has_value());
    const Candidate& chosen = *best.c;
    const Start& st = starts[chosen.start];
    sample(chosen.plan, motions[chosen.motion], is_ego, dt, &states, &sample_buffer);

    if (!free) {
      rep.placement = Placement::kLane;
      rep.lane_id = map.lanes[static_cast<size_t>(st.lane)].id;
      rep.overlaps_at_start = !chosen.start_clear;
    } else {
      rep.placement = Placement::kFree;
      rep.overlaps_at_start = !chosen.start_clear;
      if (rep.note.empty()) {
        rep.note = is_ego ? "no lane within ego_max_lane_distance_m fits the ego: straight along +x"
                          : "no lane within max_snap_distance_m fits the direction: free placement";
      }
    }
    rep.turn_found = want != 0 && rep.type_reproduced;
    rep.neighbor_lane_found = chosen.plan.neighbor_found;
    rep.lane_change_offset_m = chosen.plan.lc_offset;
    rep.speed_fraction = motions[chosen.motion].fraction;
    rep.interaction_samples = chosen.samples;
    rep.interaction_mismatches = chosen.mismatches;
    rep.overlap_steps = best.overlap_steps;
    rep.cost = best.cost;
    if (rep.note.empty() && !rep.type_reproduced) {
      rep.note = want != 0 ? "the lane graph offers no route with the wanted turn"
                           : "no route gives the code's trajectory type";
    }
    if (rep.note.empty() && lane_change && !rep.neighbor_lane_found) {
      rep.note = "no neighbour lane on that side: offset by one lane width";
    }

    scene::Agent agent;
    agent.id = static_cast<int64_t>(row);
    agent.name = "V" + std::to_string(row + 1);
    agent.type = scene::AgentType::kVehicle;
    agent.length_m = bo.length_m;
    agent.width_m = bo.width_m;
    agent.height_m = bo.height_m;
    agent.states = std::move(states);
    const scene::AgentState& s0 = agent.states[0];
    rep.snap_distance_m = distance(s0.position(), target);
    if (!is_ego && rep.bins_preserved) rep.bins_preserved = bins_ok(s0.position(), s0.heading_rad);
    placed.push_back(inflated_box(s0.position(), s0.heading_rad, bo));
    tracks.emplace_back();
    fill_track(agent.states, bo, &tracks.back());
    out.agents.push_back(std::move(agent));
    local_report.vehicles.push_back(std::move(rep));
  }
  if (report) *report = std::move(local_report);
  return out;
}

}  // namespace itraj::generate
