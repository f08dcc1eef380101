// Where a baseline vehicle drives (internal to generate; docs/baseline.md, "Routes"): a path along
// a lane sequence (or a straight line), a start on it, lateral offsets, and the states sampled
// from it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "generate/detail_names.h"
#include "generate/lane_graph.h"
#include "generate/speed_profile.h"
#include "interacttraj/core/error.h"
#include "interacttraj/generate/baseline.h"
#include "interacttraj/scene/scene.h"

namespace itraj::generate::detail {

inline Vec2 unit(double heading_rad) { return {std::cos(heading_rad), std::sin(heading_rad)}; }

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

struct Route {
  Path path;
  std::vector<size_t> lanes;       // route lanes in order (empty: a straight free route)
  std::vector<double> lane_start;  // arc length (on path) where each route lane starts
  double origin = 0.0;             // arc from the start of the first lane to the path's start
};

// The path of a lane sequence over the arcs [from_m, to_m] from the start of its first lane: the
// centreline vertices there and two more on each side (so the vertex tangents, and with them the
// positions, are those of the whole sequence's path).
Route lane_route(const LaneGraph& g, const std::vector<size_t>& seq, double from_m, double to_m);

// A straight path from p along heading (free placement).
Route straight_route(Vec2 p, double heading, double length);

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
std::optional<double> neighbor_offset(const Plan& plan, const Motion& m, const LaneGraph& g, double sign, double dt,
                                      const BaselineOptions& bo);

// Position at step t: the route at the travelled arc plus the lateral offset (the ego starts at
// the origin). `tangent` (optional) receives the route tangent there (still_heading off lanes).
Vec2 position_at(const Plan& plan, const Motion& m, int32_t t, double dt, bool is_ego, double* tangent = nullptr);

// States of a plan: position_at every step, headings from central differences (the route
// tangent where the vehicle does not move). `buffer` is scratch space.
void sample(const Plan& plan, const Motion& m, bool is_ego, double dt, std::vector<scene::AgentState>* out,
            std::vector<std::pair<Vec2, double>>* buffer);

// Psi's trajectory type of the states; map nullptr: without lanes.
int classify(const std::vector<scene::AgentState>& states, double dt, const CodeOptions& o, const Map* map,
             scene::Agent* scratch);
}  // namespace itraj::generate::detail
