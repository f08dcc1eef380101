#include "lane_match.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "interacttraj/geometry/polyline.h"

namespace itraj::codes::detail {

using geometry::Vec2;

// Unit direction of the first or last non-degenerate segment.
bool end_direction(const std::vector<Vec2>& pts, bool front, Vec2* dir) {
  const size_t n = pts.size();
  for (size_t k = 0; k + 1 < n; ++k) {
    const size_t i = front ? k : n - 2 - k;
    const Vec2 d = pts[i + 1] - pts[i];
    const double len = d.norm();
    if (len > 1e-9) {
      *dir = d / len;
      return true;
    }
  }
  return false;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kLaneEndOvershootM = 0.5;
constexpr double kJunctionMatchPenaltyM = 0.5;
constexpr double kHeadingMatchWeight = 2.0;
constexpr int kMaxRouteHops = 10;


// Is p past the end of lane i (beyond the perpendicular through its last point)?
bool beyond_end(const scene::Lane& l, Vec2 p) {
  Vec2 d;
  return end_direction(l.centerline, false, &d) && dot(p - l.centerline.back(), d) > 0;
}

}  // namespace

LaneIndex::LaneIndex(const scene::Map& map) : map_(map) {
  for (size_t i = 0; i < map.lanes.size(); ++i) {
    by_id_.emplace(map.lanes[i].id, static_cast<int>(i));
    lengths_.push_back(geometry::polyline_length(map.lanes[i].centerline));
    double a = kInf, b = kInf, c = -kInf, d = -kInf;
    for (const Vec2& p : map.lanes[i].centerline) {
      a = std::min(a, p.x);
      b = std::min(b, p.y);
      c = std::max(c, p.x);
      d = std::max(d, p.y);
    }
    x0_.push_back(a);
    y0_.push_back(b);
    x1_.push_back(c);
    y1_.push_back(d);
  }
}

int LaneIndex::index_of(int64_t id) const {
  auto it = by_id_.find(id);
  return it == by_id_.end() ? -1 : it->second;
}

double LaneIndex::box_distance(int i, Vec2 p) const {
  const size_t k = static_cast<size_t>(i);
  const double dx = std::max({x0_[k] - p.x, 0.0, p.x - x1_[k]});
  const double dy = std::max({y0_[k] - p.y, 0.0, p.y - y1_[k]});
  return std::hypot(dx, dy);
}

LaneMatch match_lane(const LaneIndex& index, Vec2 p, double heading_rad, const CodeOptions& o,
                     const std::vector<bool>* junction) {
  LaneMatch best;
  double best_score = kInf;
  for (int i = 0; i < index.size(); ++i) {
    const auto& cl = index.lane(i).centerline;
    if (cl.size() < 2 || index.box_distance(i, p) > o.lane_match_max_distance_m) continue;
    const auto pr = geometry::project_onto(cl, p);
    if (!pr || pr->distance_m > o.lane_match_max_distance_m) continue;
    const double dh = std::fabs(geometry::wrap_angle(pr->heading_rad - heading_rad));
    if (dh > o.lane_match_max_heading_rad) continue;
    Vec2 d0, d1;
    if (!end_direction(cl, true, &d0) || !end_direction(cl, false, &d1)) continue;
    if (dot(p - cl.front(), d0) < -kLaneEndOvershootM) continue;
    if (dot(p - cl.back(), d1) > kLaneEndOvershootM) continue;
    const bool j = junction ? (*junction)[static_cast<size_t>(i)] : junction_flagged(index.lane(i));
    const double score = pr->distance_m + kHeadingMatchWeight * dh + (j ? kJunctionMatchPenaltyM : 0.0);
    if (score < best_score) {
      best_score = score;
      best.lane = i;
      best.arc_m = pr->arc_length_m;
    }
  }
  return best;
}

double lane_offset(const LaneIndex& index, int lane, Vec2 p) {
  const auto& cl = index.lane(lane).centerline;
  Vec2 d;
  if (end_direction(cl, false, &d) && dot(p - cl.back(), d) > 0) return cross(d, p - cl.back());
  if (end_direction(cl, true, &d) && dot(p - cl.front(), d) < 0) return cross(d, p - cl.front());
  const auto pr = geometry::project_onto(cl, p);
  return pr ? pr->lateral_m : 0.0;
}

double route_lateral_change(const LaneIndex& index, const scene::Agent& a, const CodeOptions& o) {
  const auto& st = a.states;
  int32_t first = -1, last = -1;
  for (int32_t t = 0; t < static_cast<int32_t>(st.size()); ++t) {
    if (!st[static_cast<size_t>(t)].valid) continue;
    if (first < 0) first = t;
    last = t;
  }
  if (first < 0) return std::nan("");
  const auto& s0 = st[static_cast<size_t>(first)];
  const LaneMatch m = match_lane(index, s0.position(), s0.heading_rad, o);
  if (m.lane < 0) return std::nan("");
  const double d0 = lane_offset(index, m.lane, s0.position());
  int cur = m.lane;
  for (int32_t t = first + 1; t <= last; ++t) {
    const auto& s = st[static_cast<size_t>(t)];
    if (!s.valid) continue;
    for (int hop = 0; hop < kMaxRouteHops && beyond_end(index.lane(cur), s.position()); ++hop) {
      int next = -1;
      double best = kInf;
      for (int64_t id : index.lane(cur).exit_lanes) {
        const int j = index.index_of(id);
        if (j < 0 || index.lane(j).centerline.size() < 2) continue;
        const auto pr = geometry::project_onto(index.lane(j).centerline, s.position());
        if (pr && pr->distance_m < best) {
          best = pr->distance_m;
          next = j;
        }
      }
      if (next < 0) break;  // the lane ends (or leaves the map): use its extension
      cur = next;
    }
  }
  return lane_offset(index, cur, st[static_cast<size_t>(last)].position()) - d0;
}

}  // namespace itraj::codes::detail
