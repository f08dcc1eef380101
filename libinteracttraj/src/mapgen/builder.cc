// The procedural map builder (docs/maps.md, "The builder"). Everything is first laid out in a
// local frame whose x origin is the crossing road's centre line; the junction's bounding-box
// centre is then measured exactly as Psi measures it and the whole map is shifted along x so
// that this centre lands at the requested distance ahead of the ego.
#include "interacttraj/mapgen/builder.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "interacttraj/core/error.h"

namespace itraj::mapgen {

using codes::CodeOptions;
using codes::MapCode;
using geometry::kPi;
using geometry::Vec2;
using scene::Lane;
using scene::Map;

const char* to_string(JunctionShape s) {
  switch (s) {
    case JunctionShape::kFourWay:
      return "four-way";
    case JunctionShape::kTeeLeft:
      return "tee-left";
    case JunctionShape::kTeeRight:
      return "tee-right";
    case JunctionShape::kTeeEnd:
      return "tee-end";
  }
  return "?";
}

JunctionShape junction_shape_from_string(const std::string& s) {
  for (JunctionShape j :
       {JunctionShape::kFourWay, JunctionShape::kTeeLeft, JunctionShape::kTeeRight, JunctionShape::kTeeEnd}) {
    if (s == to_string(j)) return j;
  }
  ITRAJ_FAIL("junction shape '%s' is unknown (expected four-way, tee-left, tee-right or tee-end)", s.c_str());
}

void BuildOptions::validate() const {
  auto positive = [](const char* name, double v) {
    ITRAJ_CHECK(std::isfinite(v) && v > 0, "build options: %s must be a finite value > 0, found %g", name, v);
  };
  positive("back_length_m", back_length_m);
  positive("ahead_length_m", ahead_length_m);
  positive("arm_length_m", arm_length_m);
  positive("junction_margin_m", junction_margin_m);
  positive("point_spacing_m", point_spacing_m);
  positive("speed_limit_mps", speed_limit_mps);
  positive("turn_speed_limit_mps", turn_speed_limit_mps);
  positive("crosswalk_width_m", crosswalk_width_m);
  ITRAJ_CHECK(back_length_m >= 10.0,
              "build options: back_length_m must be >= 10 m (Psi's cross-section "
              "keeps 5 m from a lane's start), found %g",
              back_length_m);
  const int shape = static_cast<int>(junction);
  ITRAJ_CHECK(shape >= 0 && shape <= 3, "build options: junction shape %d is not one of 0..3", shape);
  ITRAJ_CHECK(
      std::isnan(intersection_distance_m) || (std::isfinite(intersection_distance_m) && intersection_distance_m >= 0),
      "build options: intersection_distance_m must be NaN (the bin's centre) or a finite value "
      ">= 0, found %g",
      intersection_distance_m);
}

namespace {

/// The kTeeEnd approach ends at least this far ahead of the ego, so that the ego is on a road
/// lane (a T's stem has no straight connector for Psi to put it on).
constexpr double kMinTeeApproachM = 2.0;
/// Cubic Bezier handle length for a quarter turn, as a fraction of the corner leg (a circle's).
constexpr double kBezierHandle = 0.5523;

enum Group { kEIn, kEOut, kWIn, kWOut, kNIn, kNOut, kSIn, kSOut, kNumGroups };
constexpr int kGroupBase[kNumGroups] = {100, 200, 300, 400, 500, 600, 700, 800};

struct Connector {
  int64_t from = 0, to = 0;
  bool turn = false;
  std::vector<Vec2> pts;
};

std::vector<Vec2> sample_line(Vec2 a, Vec2 b, double spacing) {
  const double len = distance(a, b);
  const int n = std::max(1, static_cast<int>(std::ceil(len / spacing - 1e-9)));
  std::vector<Vec2> out;
  out.reserve(static_cast<size_t>(n) + 1);
  for (int i = 0; i < n; ++i) out.push_back(a + (b - a) * (static_cast<double>(i) / n));
  out.push_back(b);
  return out;
}

// Appends q to p, dropping q's first point when it repeats p's last.
void append(std::vector<Vec2>& p, const std::vector<Vec2>& q) {
  for (const Vec2& v : q) {
    if (p.empty() || p.back() != v) p.push_back(v);
  }
}

std::vector<Vec2> bezier(Vec2 p0, Vec2 c0, Vec2 c1, Vec2 p1, double spacing) {
  const double approx = distance(p0, c0) + distance(c0, c1) + distance(c1, p1);
  // Curves are sampled at most 1 m apart so that the last segment's heading stays close to the
  // exit lane's (a follower reads headings from segments).
  const int n = std::max(16, static_cast<int>(std::ceil(approx / std::min(spacing, 1.0))));
  std::vector<Vec2> out;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n, u = 1.0 - t;
    out.push_back(p0 * (u * u * u) + c0 * (3 * u * u * t) + c1 * (3 * u * t * t) + p1 * (t * t * t));
  }
  out.front() = p0;
  out.back() = p1;
  return out;
}

// A kerb corner: the quarter circle of radius r around K + (sx r, sy r) (inside the block at
// corner K) from K + (sx r, 0) (on the x-parallel kerb) to K + (0, sy r) (on the y-parallel one).
std::vector<Vec2> kerb_corner(Vec2 k, double sx, double sy, double r, double spacing) {
  const Vec2 c = k + Vec2{sx * r, sy * r};
  const double a0 = std::atan2(-sy, 0.0), a1 = std::atan2(0.0, -sx);
  const double sweep = geometry::wrap_angle(a1 - a0);
  const int n = std::max(4, static_cast<int>(std::ceil(std::fabs(sweep) * r / spacing)));
  std::vector<Vec2> out;
  for (int i = 0; i <= n; ++i) {
    const double a = a0 + sweep * static_cast<double>(i) / n;
    out.push_back(c + Vec2{r * std::cos(a), r * std::sin(a)});
  }
  out.front() = k + Vec2{sx * r, 0.0};
  out.back() = k + Vec2{0.0, sy * r};
  return out;
}

// The whole layout in the local frame (x = 0 on the crossing road's centre line), plus the shift.
class Planner {
 public:
  Planner(const MapCode& code, const CodeOptions& o, const BuildOptions& b) : c_(code), o_(o), b_(b) {}

  // Empty when buildable; lays out the junction (connectors and shift) as a side effect.
  std::string plan() {
    const MapCode& c = c_;
    const int cap = o_.max_lane_count;
    if (c.same_direction_lanes < 1 || c.same_direction_lanes > cap)
      return format("same_direction_lanes must be in 1..%d (max_lane_count), found %d", cap, c.same_direction_lanes);
    if (c.opposite_lanes < 0 || c.opposite_lanes > cap)
      return format("opposite_lanes must be in 0..%d, found %d", cap, c.opposite_lanes);
    if (c.perpendicular_up_lanes < 0 || c.perpendicular_up_lanes > cap)
      return format("perpendicular_up_lanes must be in 0..%d, found %d", cap, c.perpendicular_up_lanes);
    if (c.perpendicular_down_lanes < 0 || c.perpendicular_down_lanes > cap)
      return format("perpendicular_down_lanes must be in 0..%d, found %d", cap, c.perpendicular_down_lanes);
    if (c.ego_lane < 1 || c.ego_lane > c.same_direction_lanes)
      return format("ego_lane must be in 1..same_direction_lanes = 1..%d, found %d", c.same_direction_lanes,
                    c.ego_lane);
    const int max_bin = o_.max_intersection_distance_bin();
    if (c.intersection_distance != codes::kNoIntersection &&
        (c.intersection_distance < 0 || c.intersection_distance > max_bin))
      return format("intersection_distance must be -1 or a bin in 0..%d, found %d", max_bin, c.intersection_distance);
    const int perp = c.perpendicular_up_lanes + c.perpendicular_down_lanes;
    if (!c.has_intersection() && perp > 0)
      return format(
          "perpendicular lanes (%d up, %d down) need an intersection ahead (Psi counts a crossing "
          "road only at the intersection it reports), but intersection_distance is -1",
          c.perpendicular_up_lanes, c.perpendicular_down_lanes);
    if (c.has_intersection() && perp == 0)
      return format(
          "an intersection (distance bin %d) needs perpendicular lanes (Psi's intersection is a "
          "junction with a crossing road), but up = down = 0",
          c.intersection_distance);
    w_ = o_.lane_width_m;
    if (!(w_ > o_.lane_dedupe_m))
      return format("lane_width_m = %g must exceed lane_dedupe_m = %g (Psi would merge adjacent lanes)", w_,
                    o_.lane_dedupe_m);
    if (w_ > o_.max_lane_gap_m && c.opposite_lanes >= 2)
      return format("lane_width_m = %g exceeds max_lane_gap_m = %g: Psi would split the opposite road", w_,
                    o_.max_lane_gap_m);
    const int s = c.same_direction_lanes, k = c.ego_lane;
    const double right_reach = (k - 1) * w_, left_reach = (s + c.opposite_lanes - k) * w_;
    if (std::max(right_reach, left_reach) > o_.section_half_width_m - 1e-6)
      return format(
          "the ego road spans %g m right and %g m left of the ego, beyond Psi's cross-section "
          "half-width section_half_width_m = %g m",
          right_reach, left_reach, o_.section_half_width_m);
    // Cross-section: y_r / y_m / y_l are the right kerb, the median and the left kerb.
    y_r_ = -(k - 0.5) * w_;
    y_m_ = y_r_ + s * w_;
    y_l_ = y_m_ + c.opposite_lanes * w_;
    if (!c.has_intersection()) return {};

    const double r = b_.junction_margin_m;
    x_cw_ = -c.perpendicular_down_lanes * w_;
    x_ce_ = c.perpendicular_up_lanes * w_;
    x_w_ = x_cw_ - r;
    x_e_ = x_ce_ + r;
    y_s_ = y_r_ - r;
    y_n_ = y_l_ + r;
    const JunctionShape j = b_.junction;
    arm_[0] = true;                           // west (the ego's approach)
    arm_[1] = j != JunctionShape::kTeeEnd;    // east
    arm_[2] = j != JunctionShape::kTeeRight;  // north
    arm_[3] = j != JunctionShape::kTeeLeft;   // south
    make_connectors();
    double x0 = 1e300, x1 = -1e300;
    for (const Connector& cn : connectors_) {
      for (const Vec2& p : cn.pts) {
        x0 = std::min(x0, p.x);
        x1 = std::max(x1, p.x);
      }
    }
    const double centre = 0.5 * (x0 + x1);
    const double gap = o_.intersection_distance_gap_m;
    const double lo = c.intersection_distance * gap;
    const double hi = std::min((c.intersection_distance + 1) * gap, o_.distance_range_m);
    double target = 0.5 * (lo + hi);
    if (!std::isnan(b_.intersection_distance_m)) {
      target = b_.intersection_distance_m;
      const int bin = codes::distance_bin(target, gap, o_.distance_range_m);
      if (bin != c.intersection_distance || target >= o_.distance_range_m)
        return format(
            "intersection_distance_m = %g m is in bin %d (or beyond distance_range_m = %g m), not "
            "the requested bin %d",
            target, bin, o_.distance_range_m, c.intersection_distance);
    }
    dx_ = target - centre;
    if (j == JunctionShape::kTeeEnd && x_w_ + dx_ < kMinTeeApproachM) {
      dx_ = kMinTeeApproachM - x_w_;
      const double moved = centre + dx_;
      if (moved >= hi)
        return format(
            "a T-junction ending the ego road (tee-end) with %d + %d crossing lanes is %g m deep: its "
            "centre cannot be within bin %d ([%g, %g) m) while its entry stays %g m ahead of the ego",
            c.perpendicular_up_lanes, c.perpendicular_down_lanes, x1 - x0, c.intersection_distance, lo, hi,
            kMinTeeApproachM);
    }
    centre_ = {centre + dx_, 0.0};
    double y0 = 1e300, y1 = -1e300;
    for (const Connector& cn : connectors_) {
      for (const Vec2& p : cn.pts) {
        y0 = std::min(y0, p.y);
        y1 = std::max(y1, p.y);
      }
    }
    centre_.y = 0.5 * (y0 + y1);
    return {};
  }

  BuiltMap build() {
    BuiltMap out;
    out.code = c_;
    Map& m = out.map;
    const int s = c_.same_direction_lanes, opp = c_.opposite_lanes;
    const double sp = b_.point_spacing_m;
    if (!c_.has_intersection()) {
      const double xa = -b_.back_length_m, xb = b_.ahead_length_m;
      add_road_lanes(m, kEIn, s, [&](int i) { return std::make_pair(Vec2{xa, ey(i)}, Vec2{xb, ey(i)}); });
      add_road_lanes(m, kWOut, opp, [&](int i) { return std::make_pair(Vec2{xb, wy(i)}, Vec2{xa, wy(i)}); });
      ego_road_lines(m, xa, xb);
      add_edge(m, sample_line({xa, y_r_}, {xb, y_r_}, sp));
      add_edge(m, sample_line({xa, y_l_}, {xb, y_l_}, sp));
      out.ego_lane_id = kGroupBase[kEIn] + c_.ego_lane;
      for (int i = 1; i <= s; ++i) out.same_direction_lane_ids.push_back(kGroupBase[kEIn] + i);
      out.junction_entry_x_m = xb;
      return out;
    }
    // Local frame; the far ends are placed so that the shifted map starts back_length_m behind
    // the ego.
    const double xa = -b_.back_length_m - dx_, xb = x_e_ + b_.ahead_length_m;
    const double ya = y_s_ - b_.arm_length_m, yb = y_n_ + b_.arm_length_m;
    const int up = c_.perpendicular_up_lanes, down = c_.perpendicular_down_lanes;
    add_road_lanes(m, kEIn, s, [&](int i) { return std::make_pair(Vec2{xa, ey(i)}, Vec2{x_w_, ey(i)}); });
    add_road_lanes(m, kWOut, opp, [&](int i) { return std::make_pair(Vec2{x_w_, wy(i)}, Vec2{xa, wy(i)}); });
    if (arm_[1]) {
      add_road_lanes(m, kEOut, s, [&](int i) { return std::make_pair(Vec2{x_e_, ey(i)}, Vec2{xb, ey(i)}); });
      add_road_lanes(m, kWIn, opp, [&](int i) { return std::make_pair(Vec2{xb, wy(i)}, Vec2{x_e_, wy(i)}); });
    }
    if (arm_[3]) {  // south arm: up lanes arrive, down lanes leave
      add_road_lanes(m, kNIn, up, [&](int i) { return std::make_pair(Vec2{nx(i), ya}, Vec2{nx(i), y_s_}); });
      add_road_lanes(m, kSOut, down, [&](int i) { return std::make_pair(Vec2{sx(i), y_s_}, Vec2{sx(i), ya}); });
    }
    if (arm_[2]) {  // north arm: up lanes leave, down lanes arrive
      add_road_lanes(m, kNOut, up, [&](int i) { return std::make_pair(Vec2{nx(i), y_n_}, Vec2{nx(i), yb}); });
      add_road_lanes(m, kSIn, down, [&](int i) { return std::make_pair(Vec2{sx(i), yb}, Vec2{sx(i), y_n_}); });
    }
    // Connectors and their links.
    int64_t next_id = 1000;
    int64_t ego_straight = -1;
    for (const Connector& cn : connectors_) {
      Lane l;
      l.id = next_id++;
      l.type = b_.lane_type;
      l.speed_limit_mps = cn.turn ? std::min(b_.turn_speed_limit_mps, b_.speed_limit_mps) : b_.speed_limit_mps;
      l.interpolating = true;
      l.is_junction_internal = true;
      l.centerline = cn.pts;
      l.entry_lanes = {cn.from};
      l.exit_lanes = {cn.to};
      lane(m, cn.from).exit_lanes.push_back(l.id);
      lane(m, cn.to).entry_lanes.push_back(l.id);
      if (!cn.turn && cn.from == kGroupBase[kEIn] + c_.ego_lane) ego_straight = l.id;
      m.lanes.push_back(std::move(l));
    }
    // Road lines on every arm.
    ego_road_lines(m, xa, x_w_);
    if (arm_[1]) ego_road_lines(m, x_e_, xb);
    if (arm_[3]) cross_road_lines(m, ya, y_s_);
    if (arm_[2]) cross_road_lines(m, y_n_, yb);
    // Kerbs: one polyline per block corner, straight across where an arm is missing.
    const double r = b_.junction_margin_m;
    if (arm_[3]) {
      std::vector<Vec2> sw = sample_line({xa, y_r_}, {x_w_, y_r_}, sp);
      append(sw, kerb_corner({x_cw_, y_r_}, -1, -1, r, sp));
      append(sw, sample_line({x_cw_, y_s_}, {x_cw_, ya}, sp));
      add_edge(m, std::move(sw));
      if (arm_[1]) {
        std::vector<Vec2> se = sample_line({x_ce_, ya}, {x_ce_, y_s_}, sp);
        std::vector<Vec2> arc = kerb_corner({x_ce_, y_r_}, +1, -1, r, sp);
        std::reverse(arc.begin(), arc.end());
        append(se, arc);
        append(se, sample_line({x_e_, y_r_}, {xb, y_r_}, sp));
        add_edge(m, std::move(se));
      }
    } else {
      add_edge(m, sample_line({xa, y_r_}, {xb, y_r_}, sp));
    }
    if (arm_[2]) {
      std::vector<Vec2> nw = sample_line({xa, y_l_}, {x_w_, y_l_}, sp);
      append(nw, kerb_corner({x_cw_, y_l_}, -1, +1, r, sp));
      append(nw, sample_line({x_cw_, y_n_}, {x_cw_, yb}, sp));
      add_edge(m, std::move(nw));
      if (arm_[1]) {
        std::vector<Vec2> ne = sample_line({x_ce_, yb}, {x_ce_, y_n_}, sp);
        std::vector<Vec2> arc = kerb_corner({x_ce_, y_l_}, +1, +1, r, sp);
        std::reverse(arc.begin(), arc.end());
        append(ne, arc);
        append(ne, sample_line({x_e_, y_l_}, {xb, y_l_}, sp));
        add_edge(m, std::move(ne));
      }
    } else {
      add_edge(m, sample_line({xa, y_l_}, {xb, y_l_}, sp));
    }
    if (!arm_[1]) add_edge(m, sample_line({x_ce_, ya}, {x_ce_, yb}, sp));  // tee-end: the far kerb
    if (b_.crosswalks) {
      const double cw = b_.crosswalk_width_m;
      add_crosswalk(m, x_w_ - cw, y_r_, x_w_, y_l_);
      if (arm_[1]) add_crosswalk(m, x_e_, y_r_, x_e_ + cw, y_l_);
      if (arm_[2]) add_crosswalk(m, x_cw_, y_n_, x_ce_, y_n_ + cw);
      if (arm_[3]) add_crosswalk(m, x_cw_, y_s_ - cw, x_ce_, y_s_);
    }
    // Into the ego's frame.
    shift(m, dx_);
    out.has_intersection = true;
    out.intersection_center = centre_;
    out.junction_entry_x_m = x_w_ + dx_;
    for (int i = 1; i <= s; ++i) out.same_direction_lane_ids.push_back(kGroupBase[kEIn] + i);
    // The ego (origin) is on its approach lane unless that lane ends behind it.
    out.ego_lane_id =
        (out.junction_entry_x_m >= 0.0 || ego_straight < 0) ? kGroupBase[kEIn] + c_.ego_lane : ego_straight;
    return out;
  }

 private:
  // Lane centre of lane i (from the right, 1-based) of each direction.
  double ey(int i) const { return y_r_ + (i - 0.5) * w_; }
  double wy(int i) const { return y_l_ - (i - 0.5) * w_; }
  double nx(int i) const { return x_ce_ - (i - 0.5) * w_; }
  double sx(int i) const { return x_cw_ + (i - 0.5) * w_; }

  int count(Group g) const {
    switch (g) {
      case kEIn:
      case kEOut:
        return c_.same_direction_lanes;
      case kWIn:
      case kWOut:
        return c_.opposite_lanes;
      case kNIn:
      case kNOut:
        return c_.perpendicular_up_lanes;
      default:
        return c_.perpendicular_down_lanes;
    }
  }
  bool exists(Group g) const {
    switch (g) {
      case kEIn:
      case kWOut:
        return true;
      case kEOut:
      case kWIn:
        return arm_[1];
      case kNIn:
      case kSOut:
        return arm_[3];
      default:
        return arm_[2];
    }
  }
  // Junction-edge point of lane i of group g and the group's travel direction there.
  Vec2 edge_point(Group g, int i) const {
    switch (g) {
      case kEIn:
        return {x_w_, ey(i)};
      case kEOut:
        return {x_e_, ey(i)};
      case kWIn:
        return {x_e_, wy(i)};
      case kWOut:
        return {x_w_, wy(i)};
      case kNIn:
        return {nx(i), y_s_};
      case kNOut:
        return {nx(i), y_n_};
      case kSIn:
        return {sx(i), y_n_};
      default:
        return {sx(i), y_s_};
    }
  }
  static Vec2 direction(Group g) {
    switch (g) {
      case kEIn:
      case kEOut:
        return {1, 0};
      case kWIn:
      case kWOut:
        return {-1, 0};
      case kNIn:
      case kNOut:
        return {0, 1};
      default:
        return {0, -1};
    }
  }

  // Movements: straight lane i -> lane i; a turn connects the lane nearest the turn side (the
  // leftmost for a left turn, the rightmost for a right turn) to every destination lane and every
  // source lane to the destination lane nearest the turn side. Every lane at the junction thus
  // has a way through, and the connectors of one junction touch each other (one junction for Psi).
  void make_connectors() {
    struct Movement {
      Group from, to;
      int kind;  // 0 straight, 1 left, 2 right
    };
    const Movement moves[] = {
        {kEIn, kEOut, 0}, {kEIn, kNOut, 1}, {kEIn, kSOut, 2}, {kWIn, kWOut, 0}, {kWIn, kSOut, 1}, {kWIn, kNOut, 2},
        {kNIn, kNOut, 0}, {kNIn, kWOut, 1}, {kNIn, kEOut, 2}, {kSIn, kSOut, 0}, {kSIn, kEOut, 1}, {kSIn, kWOut, 2},
    };
    for (const Movement& mv : moves) {
      const int na = count(mv.from), nb = count(mv.to);
      if (!exists(mv.from) || !exists(mv.to) || na == 0 || nb == 0) continue;
      std::set<std::pair<int, int>> pairs;
      if (mv.kind == 0) {
        for (int i = 1; i <= std::min(na, nb); ++i) pairs.insert({i, i});
      } else {
        const int src_side = mv.kind == 1 ? na : 1, dst_side = mv.kind == 1 ? nb : 1;
        for (int jj = 1; jj <= nb; ++jj) pairs.insert({src_side, jj});
        for (int ii = 1; ii <= na; ++ii) pairs.insert({ii, dst_side});
      }
      for (const auto& [i, jj] : pairs) {
        Connector cn;
        cn.from = kGroupBase[mv.from] + i;
        cn.to = kGroupBase[mv.to] + jj;
        cn.turn = mv.kind != 0;
        const Vec2 p0 = edge_point(mv.from, i), p1 = edge_point(mv.to, jj);
        if (!cn.turn) {
          cn.pts = sample_line(p0, p1, b_.point_spacing_m);
        } else {
          const Vec2 d0 = direction(mv.from);
          // The corner: where the entry line meets the exit line (they are perpendicular).
          const Vec2 corner = d0.x != 0 ? Vec2{p1.x, p0.y} : Vec2{p0.x, p1.y};
          cn.pts = bezier(p0, p0 + (corner - p0) * kBezierHandle, p1 + (corner - p1) * kBezierHandle, p1,
                          b_.point_spacing_m);
        }
        connectors_.push_back(std::move(cn));
      }
    }
  }

  template <typename Ends>
  void add_road_lanes(Map& m, Group g, int n, Ends ends) const {
    for (int i = 1; i <= n; ++i) {
      Lane l;
      l.id = kGroupBase[g] + i;
      l.type = b_.lane_type;
      l.speed_limit_mps = b_.speed_limit_mps;
      const auto [a, z] = ends(i);
      l.centerline = sample_line(a, z, b_.point_spacing_m);
      if (i > 1) l.right_neighbors.push_back(l.id - 1);
      if (i < n) l.left_neighbors.push_back(l.id + 1);
      m.lanes.push_back(std::move(l));
    }
  }

  static Lane& lane(Map& m, int64_t id) {
    for (Lane& l : m.lanes) {
      if (l.id == id) return l;
    }
    ITRAJ_ASSERT(false);
    return m.lanes.front();
  }

  void add_line(Map& m, scene::RoadLineType t, std::vector<Vec2> pts) {
    scene::RoadLine l;
    l.id = next_line_++;
    l.type = t;
    l.polyline = std::move(pts);
    m.road_lines.push_back(std::move(l));
  }
  void add_edge(Map& m, std::vector<Vec2> pts) {
    scene::RoadEdge e;
    e.id = next_edge_++;
    e.type = scene::RoadEdgeType::kBoundary;
    e.polyline = std::move(pts);
    m.road_edges.push_back(std::move(e));
  }
  void add_crosswalk(Map& m, double x0, double y0, double x1, double y1) {
    scene::Area a;
    a.id = next_area_++;
    a.type = scene::AreaType::kCrosswalk;
    a.polygon = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    m.areas.push_back(std::move(a));
  }

  // White broken lines between lanes of one direction, a double yellow between directions.
  void ego_road_lines(Map& m, double xa, double xb) {
    const double sp = b_.point_spacing_m;
    for (int i = 1; i < c_.same_direction_lanes; ++i) {
      const double y = y_r_ + i * w_;
      add_line(m, scene::RoadLineType::kBrokenSingleWhite, sample_line({xa, y}, {xb, y}, sp));
    }
    if (c_.opposite_lanes > 0)
      add_line(m, scene::RoadLineType::kSolidDoubleYellow, sample_line({xa, y_m_}, {xb, y_m_}, sp));
    for (int j = 1; j < c_.opposite_lanes; ++j) {
      const double y = y_m_ + j * w_;
      add_line(m, scene::RoadLineType::kBrokenSingleWhite, sample_line({xa, y}, {xb, y}, sp));
    }
  }
  void cross_road_lines(Map& m, double ya, double yb) {
    const double sp = b_.point_spacing_m;
    for (int j = 1; j < c_.perpendicular_down_lanes; ++j) {
      const double x = x_cw_ + j * w_;
      add_line(m, scene::RoadLineType::kBrokenSingleWhite, sample_line({x, ya}, {x, yb}, sp));
    }
    if (c_.perpendicular_up_lanes > 0 && c_.perpendicular_down_lanes > 0)
      add_line(m, scene::RoadLineType::kSolidDoubleYellow, sample_line({0.0, ya}, {0.0, yb}, sp));
    for (int j = 1; j < c_.perpendicular_up_lanes; ++j) {
      const double x = j * w_;
      add_line(m, scene::RoadLineType::kBrokenSingleWhite, sample_line({x, ya}, {x, yb}, sp));
    }
  }

  static void shift(Map& m, double dx) {
    auto mv = [dx](std::vector<Vec2>& pts) {
      for (Vec2& p : pts) p.x += dx;
    };
    for (Lane& l : m.lanes) mv(l.centerline);
    for (auto& l : m.road_lines) mv(l.polyline);
    for (auto& e : m.road_edges) mv(e.polyline);
    for (auto& a : m.areas) mv(a.polygon);
  }

  const MapCode c_;
  const CodeOptions o_;
  const BuildOptions b_;
  double w_ = 3.5;
  double y_r_ = 0, y_m_ = 0, y_l_ = 0;
  double x_cw_ = 0, x_ce_ = 0, x_w_ = 0, x_e_ = 0, y_s_ = 0, y_n_ = 0;
  bool arm_[4] = {true, true, true, true};  // west, east, north, south
  double dx_ = 0.0;
  Vec2 centre_;
  std::vector<Connector> connectors_;
  int64_t next_line_ = 5000, next_edge_ = 6000, next_area_ = 7000;
};

std::string code_string(const MapCode& c) {
  const auto a = c.to_array();
  return format("[%d, %d, %d, %d, %d, %d]", a[0], a[1], a[2], a[3], a[4], a[5]);
}

}  // namespace

std::string why_not_buildable(const MapCode& code, const CodeOptions& options, const BuildOptions& b) {
  options.validate();
  b.validate();
  Planner p(code, options, b);
  return p.plan();
}

BuiltMap build_map_detailed(const MapCode& code, const CodeOptions& options, const BuildOptions& b) {
  options.validate();
  b.validate();
  Planner p(code, options, b);
  const std::string why = p.plan();
  ITRAJ_CHECK(why.empty(), "map code %s cannot be built (%s junction): %s", code_string(code).c_str(),
              to_string(b.junction), why.c_str());
  return p.build();
}

Map build_map(const MapCode& code, const CodeOptions& options, const BuildOptions& b) {
  return build_map_detailed(code, options, b).map;
}

scene::Scene map_scene(Map map, int32_t num_steps, double dt_s) {
  ITRAJ_CHECK(num_steps >= 1, "map_scene: num_steps must be >= 1, found %d", num_steps);
  ITRAJ_CHECK(std::isfinite(dt_s) && dt_s > 0, "map_scene: dt_s must be > 0, found %g", dt_s);
  scene::Scene s;
  s.dt_s = dt_s;
  s.num_steps = num_steps;
  scene::Agent ego;
  ego.id = 0;
  ego.name = "ego";
  ego.type = scene::AgentType::kVehicle;
  ego.length_m = 4.5;
  ego.width_m = 2.0;
  ego.height_m = 1.5;
  scene::AgentState st;
  st.valid = true;
  ego.states.assign(static_cast<size_t>(num_steps), st);
  s.agents.push_back(std::move(ego));
  s.ego_index = 0;
  s.map = std::move(map);
  s.frame = scene::FrameKind::kEgoAtWindowStart;
  s.provenance.source = "generated";
  s.provenance.scenario_id = "mapgen";
  return s;
}

}  // namespace itraj::mapgen
