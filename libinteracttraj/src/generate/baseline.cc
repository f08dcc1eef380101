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
#include "interacttraj/geometry/polygon.h"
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

struct LaneGraph {
  const Map* map = nullptr;
  std::unordered_map<int64_t, size_t> by_id;  // usable lanes only (>= 2 distinct points)
  std::vector<double> length;                 // [lanes]
  std::vector<double> end_heading;            // [lanes] heading of the last non-degenerate segment
  std::vector<double> start_heading;

  explicit LaneGraph(const Map& m) : map(&m) {
    length.assign(m.lanes.size(), 0.0);
    end_heading.assign(m.lanes.size(), 0.0);
    start_heading.assign(m.lanes.size(), 0.0);
    for (size_t i = 0; i < m.lanes.size(); ++i) {
      const auto& c = m.lanes[i].centerline;
      length[i] = geometry::polyline_length(c);
      if (c.size() < 2 || !(length[i] > 1e-6)) continue;
      bool finite = true;
      for (const Vec2& p : c) finite = finite && std::isfinite(p.x) && std::isfinite(p.y);
      if (!finite) continue;
      for (size_t k = c.size() - 1; k > 0; --k) {
        const Vec2 d = c[k] - c[k - 1];
        if (d.norm() > 1e-6) {
          end_heading[i] = std::atan2(d.y, d.x);
          break;
        }
      }
      for (size_t k = 1; k < c.size(); ++k) {
        const Vec2 d = c[k] - c[k - 1];
        if (d.norm() > 1e-6) {
          start_heading[i] = std::atan2(d.y, d.x);
          break;
        }
      }
      by_id.emplace(m.lanes[i].id, i);  // first lane wins on duplicate ids
    }
  }
  [[nodiscard]] bool usable(size_t i) const {
    const auto it = by_id.find(map->lanes[i].id);
    return it != by_id.end() && it->second == i;
  }
  [[nodiscard]] const Lane& lane(size_t i) const { return map->lanes[i]; }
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
    return geometry::wrap_angle(end_heading[b] - end_heading[a]);
  }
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

struct Route {
  Path path;
  std::vector<size_t> lanes;       // route lanes in order
  std::vector<double> lane_start;  // arc length (on path) where each route lane starts
};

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

// The path of a lane sequence from arc s0 of its first lane.
Route make_route(const LaneGraph& g, const std::vector<size_t>& seq, double s0) {
  Route r;
  const auto& c0 = g.lane(seq.front()).centerline;
  const auto start = geometry::interpolate_at(c0, s0);
  r.path.add(start.point);
  double acc = 0.0;
  for (size_t k = 1; k < c0.size(); ++k) {
    acc += distance(c0[k - 1], c0[k]);
    if (acc > s0 + 1e-6) r.path.add(c0[k]);
  }
  r.lanes.push_back(seq.front());
  r.lane_start.push_back(-s0);
  double at = g.length[seq.front()] - s0;
  for (size_t i = 1; i < seq.size(); ++i) {
    r.lanes.push_back(seq[i]);
    r.lane_start.push_back(at);
    for (const Vec2& p : g.lane(seq[i]).centerline) r.path.add(p);
    at += g.length[seq[i]];
  }
  if (r.path.size() < 2) r.path.add(r.path.back() + unit(start.heading_rad));
  r.path.finish();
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

// ---- Placement -----------------------------------------------------------------------------------

double direction_heading(int direction) {
  switch (static_cast<Direction>(direction)) {
    case Direction::kParallelSame: return 0.0;
    case Direction::kParallelOpposite: return -kPi;
    case Direction::kPerpendicularUp: return kPi / 2;
    case Direction::kPerpendicularDown: return -kPi / 2;
  }
  return 0.0;
}

geometry::OrientedBox inflated_box(Vec2 c, double heading, const BaselineOptions& o) {
  return {c, heading, o.length_m + o.clearance_longitudinal_m, o.width_m + o.clearance_lateral_m};
}

bool clear_of(const std::vector<geometry::OrientedBox>& placed, const geometry::OrientedBox& b) {
  const double r = 0.5 * std::hypot(b.length_m, b.width_m);
  for (const auto& p : placed) {
    const double rp = 0.5 * std::hypot(p.length_m, p.width_m);
    if (distance(p.center, b.center) > r + rp) continue;
    if (geometry::box_iou(p, b) > 0) return false;
  }
  return true;
}

struct Pose {
  Vec2 p;
  double heading = 0.0;
};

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
};

// Where a row drives: a route (lane sequence or straight line), its start, lateral offsets.
struct Plan {
  bool on_lane = false;
  double offset0 = 0.0;    // constant lateral offset from the route (the ego)
  Route route;
  double lc_offset = 0.0;  // signed lateral offset reached by the lane change (> 0 left)
  bool neighbor_found = false;
  double still_heading = 0.0;  // heading when the vehicle never moves and has no route tangent
};

Motion motion_of(const VehicleCode& vc, int32_t T, double dt, const CodeOptions& o,
                 const BaselineOptions& bo) {
  Motion m;
  std::array<int32_t, codes::kNumSpeedSamples> steps{};
  for (int k = 0; k < codes::kNumSamples; ++k) steps[static_cast<size_t>(k)] = o.sample_step(k, dt);
  steps[codes::kNumSamples] = T - 1;
  std::vector<std::pair<double, double>> knots;
  for (int k = 0; k < codes::kNumSpeedSamples; ++k) {
    const int32_t step = steps[static_cast<size_t>(k)];
    const int bin = vc.speed[static_cast<size_t>(k)];
    if (bin == codes::kMissing || step < 0 || step >= T) continue;
    const double t = step * dt;
    const double v = (bin + bo.speed_bin_fraction) * o.speed_gap_mps;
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

// The signed offset (> 0 left) of the neighbour lane on side `sign` at the middle of the lane
// change: the route lane's listed neighbours first, then the nearest parallel lane on that side.
std::optional<double> neighbor_offset(const Plan& plan, const Motion& m, const LaneGraph& g,
                                      double sign, double dt, const BaselineOptions& bo) {
  const int32_t T = static_cast<int32_t>(m.s.size());
  const int32_t mid = std::clamp<int32_t>(
      static_cast<int32_t>(std::lround((m.lc_start + 0.5 * m.lc_duration) / dt)), 0, T - 1);
  const double arc = m.s[static_cast<size_t>(mid)];
  const double h = plan.route.path.tangent(arc);
  const Vec2 tan = unit(h);
  const Vec2 p = plan.route.path.point(arc) + Vec2{-tan.y, tan.x} * plan.offset0;
  const Map& map = *g.map;
  auto offset_to = [&](size_t i) -> std::optional<double> {
    const auto proj = geometry::project_onto(map.lanes[i].centerline, p);
    if (!proj || std::fabs(geometry::wrap_angle(proj->heading_rad - h)) > kPi / 6) return std::nullopt;
    const Vec2 d = geometry::interpolate_at(map.lanes[i].centerline, proj->arc_length_m).point - p;
    if (std::fabs(dot(d, tan)) > 2.0) return std::nullopt;  // p lies beyond that lane's end
    const double off = cross(tan, d);
    if (off * sign < bo.neighbor_min_offset_m || off * sign > bo.neighbor_max_offset_m) return std::nullopt;
    return off;
  };
  if (plan.on_lane) {
    size_t at = 0;
    for (size_t i = 0; i < plan.route.lanes.size(); ++i) {
      if (plan.route.lane_start[i] <= arc) at = i;
    }
    const Lane& l = map.lanes[plan.route.lanes[at]];
    for (const int64_t id : sign > 0 ? l.left_neighbors : l.right_neighbors) {
      const auto it = g.by_id.find(id);
      if (it == g.by_id.end()) continue;
      if (const auto off = offset_to(it->second)) return off;
    }
  }
  std::optional<double> best;
  for (size_t i = 0; i < map.lanes.size(); ++i) {
    if (!g.usable(i)) continue;
    if (std::find(plan.route.lanes.begin(), plan.route.lanes.end(), i) != plan.route.lanes.end()) continue;
    const auto off = offset_to(i);
    if (off && (!best || std::fabs(*off) < std::fabs(*best))) best = off;
  }
  return best;
}

// States of a plan: positions from the route at the travelled arc plus the lateral offset,
// headings from central differences (the route tangent where the vehicle does not move).
void sample(const Plan& plan, const Motion& m, bool is_ego, double dt, std::vector<scene::AgentState>* out) {
  const int32_t T = static_cast<int32_t>(m.s.size());
  std::vector<Vec2> pos(static_cast<size_t>(T));
  std::vector<double> tangent(static_cast<size_t>(T));
  for (int32_t t = 0; t < T; ++t) {
    const size_t i = static_cast<size_t>(t);
    double lateral = plan.offset0;
    if (plan.lc_offset != 0.0) lateral += plan.lc_offset * smooth_step5((t * dt - m.lc_start) / m.lc_duration);
    const double h = plan.route.path.tangent(m.s[i]);
    pos[i] = plan.route.path.point(m.s[i]) + Vec2{-std::sin(h), std::cos(h)} * lateral;
    tangent[i] = plan.on_lane ? h : plan.still_heading;
  }
  if (is_ego) pos[0] = {0.0, 0.0};
  out->assign(static_cast<size_t>(T), scene::AgentState{});
  for (int32_t t = 0; t < T; ++t) {
    const size_t i = static_cast<size_t>(t);
    if (!m.valid[i]) continue;
    const Vec2 d = pos[static_cast<size_t>(std::min(T - 1, t + 1))] - pos[static_cast<size_t>(std::max(0, t - 1))];
    double h = d.norm() > 1e-4 ? std::atan2(d.y, d.x) : tangent[i];
    if (is_ego && t == 0) h = 0.0;
    scene::AgentState& st = (*out)[i];
    st.x_m = pos[i].x;
    st.y_m = pos[i].y;
    st.heading_rad = geometry::wrap_angle(h);
    st.vx_mps = m.v[i] * std::cos(st.heading_rad);
    st.vy_mps = m.v[i] * std::sin(st.heading_rad);
    st.valid = true;
  }
}

int classify(const std::vector<scene::AgentState>& states, double dt, const CodeOptions& o, const Map& map,
             scene::Agent* scratch) {
  scratch->states = states;
  const codes::TrajectoryFeatures f = codes::trajectory_features(*scratch, dt, o, map.lanes.empty() ? nullptr : &map);
  return static_cast<int>(codes::classify_trajectory(f, o));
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
  constexpr size_t kMaxLaneOptions = 6;  // candidate placements whose routes are tried
  constexpr size_t kMaxRoutes = 8;       // routes tried per placement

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
  std::vector<geometry::OrientedBox> placed;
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

    const Motion motion = motion_of(vc, T, dt, o, bo);
    const double travel = motion.s.back();

    // ---- Target and candidate lanes.
    Vec2 target{0, 0};
    if (!is_ego) {
      target = unit(codes::region_center_rad(vc.region, o.num_regions)) * ((vc.distance + 0.5) * o.vehicle_distance_gap_m);
    }
    auto bins_ok = [&](Vec2 p, double heading) {
      if (is_ego) return true;
      return codes::region_of_offset(p, 0.0, o.num_regions) == vc.region &&
             codes::distance_bin(p.norm(), o.vehicle_distance_gap_m, o.distance_range_m) == vc.distance &&
             static_cast<int>(codes::direction_of(heading)) == vc.direction;
    };
    struct Candidate {
      size_t lane;
      double dist, s_foot, lateral;
    };
    std::vector<Candidate> cands;
    const double reach = is_ego ? bo.ego_max_lane_distance_m : bo.max_snap_distance_m;
    for (size_t i = 0; i < map.lanes.size(); ++i) {
      if (!graph.usable(i)) continue;
      const auto proj = geometry::project_onto(map.lanes[i].centerline, target);
      if (!proj || proj->distance_m > reach) continue;
      if (static_cast<int>(codes::direction_of(proj->heading_rad)) != direction) continue;
      cands.push_back({i, proj->distance_m, proj->arc_length_m, proj->lateral_m});
    }
    std::stable_sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) { return a.dist < b.dist; });

    // ---- Placements on lanes: per lane the first slide that keeps the bins and is clear of the
    // boxes placed so far; lanes where only overlapping slides keep the bins come after.
    struct LanePlacement {
      size_t lane;
      double s;
      double offset0;
      bool overlaps;
    };
    std::vector<LanePlacement> lane_options, overlapping;
    for (const Candidate& c : cands) {
      if (is_ego) {
        lane_options.push_back({c.lane, c.s_foot, c.lateral, false});
        continue;
      }
      const auto& cl = map.lanes[c.lane].centerline;
      std::optional<double> clear, any;
      for (int j = 0; j <= 2 * bo.slide_steps && !clear; ++j) {
        const int k = (j + 1) / 2 * (j % 2 == 1 ? 1 : -1);  // 0, +1, -1, +2, -2, ...
        const double sc = c.s_foot + k * bo.slide_step_m;
        if (sc < 0 || sc > graph.length[c.lane]) continue;
        const auto pose = geometry::interpolate_at(cl, sc);
        if (!bins_ok(pose.point, pose.heading_rad)) continue;
        if (!any) any = sc;
        if (clear_of(placed, inflated_box(pose.point, pose.heading_rad, bo))) clear = sc;
      }
      if (clear) {
        lane_options.push_back({c.lane, *clear, 0.0, false});
      } else if (any) {
        overlapping.push_back({c.lane, *any, 0.0, true});
      }
    }
    // Nothing near the target keeps the bins: the lane points inside the row's cell (its region,
    // distance bin and direction), per lane the one nearest the target, nearest lanes first.
    if (!is_ego && lane_options.empty() && overlapping.empty()) {
      struct CellHit {
        size_t lane;
        double s, dist;
        bool clear;
      };
      std::vector<CellHit> hits;
      for (size_t i = 0; i < map.lanes.size(); ++i) {
        if (!graph.usable(i)) continue;
        const auto& cl = map.lanes[i].centerline;
        std::optional<CellHit> best_clear, best_any;
        const int n = static_cast<int>(std::ceil(graph.length[i] / bo.cell_scan_step_m));
        for (int k = 0; k <= n; ++k) {
          const double sc = std::min(graph.length[i], k * bo.cell_scan_step_m);
          const auto pose = geometry::interpolate_at(cl, sc);
          if (!bins_ok(pose.point, pose.heading_rad)) continue;
          const double d = distance(pose.point, target);
          if (!best_any || d < best_any->dist) best_any = CellHit{i, sc, d, false};
          if ((!best_clear || d < best_clear->dist) &&
              clear_of(placed, inflated_box(pose.point, pose.heading_rad, bo))) {
            best_clear = CellHit{i, sc, d, true};
          }
        }
        if (best_clear) hits.push_back(*best_clear);
        else if (best_any) hits.push_back(*best_any);
      }
      std::stable_sort(hits.begin(), hits.end(), [](const CellHit& a, const CellHit& b) {
        return a.clear != b.clear ? a.clear : a.dist < b.dist;
      });
      for (const CellHit& h : hits) (h.clear ? lane_options : overlapping).push_back({h.lane, h.s, 0.0, !h.clear});
    }
    lane_options.insert(lane_options.end(), overlapping.begin(), overlapping.end());
    if (lane_options.empty() && !cands.empty()) {
      lane_options.push_back({cands.front().lane, cands.front().s_foot, 0.0, false});
      rep.bins_preserved = false;
      rep.note = "no position on a fitting lane keeps the code's region and distance bin";
    }
    if (lane_options.size() > kMaxLaneOptions) lane_options.resize(kMaxLaneOptions);

    // ---- Plans: for each placement its routes, preferred first. The first plan whose trajectory
    // Psi's rules classify as the code's type (and, for a lane change, that found a neighbour
    // lane) wins; else the first of the type; else the first plan.
    std::optional<Plan> chosen, first, typed;
    std::vector<scene::AgentState> states, first_states, typed_states;
    size_t chosen_option = 0, first_option = 0, typed_option = 0;
    for (size_t oi = 0; oi < lane_options.size() && !chosen; ++oi) {
      const LanePlacement& lp = lane_options[oi];
      const auto seqs = enumerate_routes(graph, lp.lane, graph.length[lp.lane] - lp.s, travel + 20.0, want,
                                         turn_threshold, is_stop ? 1 : kMaxRoutes);
      for (const auto& seq : seqs) {
        Plan plan;
        plan.on_lane = true;
        plan.offset0 = lp.offset0;
        plan.route = make_route(graph, seq, lp.s);
        if (lane_change && !is_stop) {
          const auto off = neighbor_offset(plan, motion, graph, lc_sign, dt, bo);
          plan.neighbor_found = off.has_value();
          plan.lc_offset = off ? *off : lc_sign * o.lane_width_m;
        }
        sample(plan, motion, is_ego, dt, &states);
        const bool of_type = is_stop || classify(states, dt, o, map, &scratch) == vc.type;
        if (!first) {
          first = plan;
          first_states = states;
          first_option = oi;
        }
        if (of_type && (!lane_change || plan.neighbor_found)) {
          chosen = std::move(plan);
          chosen_option = oi;
          break;
        }
        if (of_type && !typed) {
          typed = std::move(plan);
          typed_states = states;
          typed_option = oi;
        }
      }
    }
    if (!chosen && typed) {
      chosen = std::move(typed);
      states = std::move(typed_states);
      chosen_option = typed_option;
    }
    rep.type_reproduced = chosen.has_value();
    if (!chosen && first) {
      chosen = std::move(first);
      states = std::move(first_states);
      chosen_option = first_option;
    }

    if (chosen) {
      const LanePlacement& lp = lane_options[chosen_option];
      rep.placement = Placement::kLane;
      rep.lane_id = map.lanes[lp.lane].id;
      rep.overlaps_at_start = lp.overlaps;
    } else {
      // ---- Free placement: the target, the class heading, a straight line (slid clear if possible).
      Plan plan;
      plan.still_heading = is_ego ? 0.0 : direction_heading(direction);
      Vec2 p = target;
      for (int j = 1; j <= 2 * bo.slide_steps && !clear_of(placed, inflated_box(p, plan.still_heading, bo)); ++j) {
        const int k = (j + 1) / 2 * (j % 2 == 1 ? 1 : -1);
        const Vec2 q = target + unit(plan.still_heading) * (k * bo.slide_step_m);
        if (bins_ok(q, plan.still_heading) && clear_of(placed, inflated_box(q, plan.still_heading, bo))) p = q;
      }
      rep.overlaps_at_start = !clear_of(placed, inflated_box(p, plan.still_heading, bo));
      plan.route = straight_route(p, plan.still_heading, travel + 1.0);
      if (lane_change && !is_stop) {
        const auto off = neighbor_offset(plan, motion, graph, lc_sign, dt, bo);
        plan.neighbor_found = off.has_value();
        plan.lc_offset = off ? *off : lc_sign * o.lane_width_m;
      }
      sample(plan, motion, is_ego, dt, &states);
      rep.type_reproduced = is_stop || classify(states, dt, o, map, &scratch) == vc.type;
      rep.placement = Placement::kFree;
      if (rep.note.empty()) {
        rep.note = is_ego ? "no lane within ego_max_lane_distance_m fits the ego: straight along +x"
                          : "no lane within max_snap_distance_m fits the direction: free placement";
      }
      chosen = std::move(plan);
    }
    rep.turn_found = want != 0 && rep.type_reproduced;
    rep.neighbor_lane_found = chosen->neighbor_found;
    rep.lane_change_offset_m = chosen->lc_offset;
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
    out.agents.push_back(std::move(agent));
    local_report.vehicles.push_back(std::move(rep));
  }
  if (report) *report = std::move(local_report);
  return out;
}

}  // namespace itraj::generate
