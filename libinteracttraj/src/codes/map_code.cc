// Psi for the map code (docs/codes.md, "Map code algorithm"). Everything is in the window's ego
// frame: the ego at the origin heading +x at step 0.
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/core/error.h"
#include "interacttraj/geometry/polyline.h"
#include "lane_match.h"
#include "rough_angle.h"

namespace itraj::codes {

using geometry::kPi;
using geometry::Vec2;
using scene::Lane;
using scene::Map;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// The cross-section keeps this far from either end of the reference lane (lane ends near
/// junctions are staggered across a road).
constexpr double kSectionEndMarginM = 5.0;
constexpr int kMaxGraphHops = 8;
constexpr int kMaxBfsLanes = 400;

Vec2 unit(double a) { return {std::cos(a), std::sin(a)}; }

using detail::end_direction;

using geometry::point_segment_distance;
using geometry::segment_distance;

using geometry::Bounds;

double polyline_distance(detail::PointSpan p, detail::PointSpan q) {
  double best = kInf;
  if (p.size() == 1 && q.size() == 1) return distance(p[0], q[0]);
  if (p.size() == 1) {
    for (size_t j = 0; j + 1 < q.size(); ++j) best = std::min(best, point_segment_distance(p[0], q[j], q[j + 1]));
    return best;
  }
  if (q.size() == 1) return polyline_distance(q, p);
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    for (size_t j = 0; j + 1 < q.size(); ++j) {
      best = std::min(best, segment_distance(p[i], p[i + 1], q[j], q[j + 1]));
      if (best == 0.0) return 0.0;
    }
  }
  return best;
}

// polyline_distance(p, q) <= m, the same answer with an early exit and with segment pairs whose
// boxes are certainly more than m apart skipped.
bool polylines_within(detail::PointSpan p, detail::PointSpan q, double m) {
  if (p.size() < 2 || q.size() < 2) return polyline_distance(p, q) <= m;
  const double lim = m + 1e-6;
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    const double px0 = std::min(p[i].x, p[i + 1].x) - lim, px1 = std::max(p[i].x, p[i + 1].x) + lim;
    const double py0 = std::min(p[i].y, p[i + 1].y) - lim, py1 = std::max(p[i].y, p[i + 1].y) + lim;
    for (size_t j = 0; j + 1 < q.size(); ++j) {
      if (std::max(q[j].x, q[j + 1].x) < px0 || std::min(q[j].x, q[j + 1].x) > px1 ||
          std::max(q[j].y, q[j + 1].y) < py0 || std::min(q[j].y, q[j + 1].y) > py1) {
        continue;
      }
      if (segment_distance(p[i], p[i + 1], q[j], q[j + 1]) <= m) return true;
    }
  }
  return false;
}

bool contains(const std::vector<int64_t>& v, int64_t id) { return std::find(v.begin(), v.end(), id) != v.end(); }

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(static_cast<size_t>(n)) {
    for (int i = 0; i < n; ++i) parent[static_cast<size_t>(i)] = i;
  }
  int find(int i) {
    while (parent[static_cast<size_t>(i)] != i) {
      parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
      i = parent[static_cast<size_t>(i)];
    }
    return i;
  }
  void unite(int a, int b) { parent[static_cast<size_t>(find(a))] = find(b); }
};

struct Crossing {
  int lane = -1;   // index into map.lanes; -1 = the ego itself (no lane matched)
  double s = 0.0;  // lateral position along the section's normal (left > 0)
};

class MapCoder {
 public:
  MapCoder(const CodeOptions& o, const detail::LaneIndex& index)
      : map_(index.map()), o_(o), index_(index), junction_(index.junction_flags()) {}

  MapCode run(MapAnalysis* an) {
    match_ego_lane();
    choose_section();
    an->ego_lane_id = ego_lane_ >= 0 ? lane(ego_lane_).id : -1;
    an->ego_in_junction = ego_lane_ >= 0 && junction(ego_lane_);
    an->reference_lane_id = ref_lane_ >= 0 ? lane(ref_lane_).id : -1;
    an->section_origin = P_;
    an->section_heading_rad = heading_;

    std::vector<Crossing> same, opposite;
    take_section(&same, &opposite);
    MapCode m;
    int ego_pos = 0;
    std::vector<Crossing> road = ego_road(same, &ego_pos);
    m.same_direction_lanes = static_cast<int>(road.size());
    m.ego_lane = ego_pos + 1;
    for (const Crossing& c : road) an->same_direction_lanes.push_back(c.lane >= 0 ? lane(c.lane).id : -1);
    const std::vector<Crossing> opp = opposite_road(opposite, road.front().s, road.back().s);
    m.opposite_lanes = static_cast<int>(opp.size());
    for (const Crossing& c : opp) an->opposite_lanes.push_back(lane(c.lane).id);

    build_junctions();
    const int j = intersection_ahead();
    if (j >= 0) {
      const Cluster& c = clusters_[static_cast<size_t>(j)];
      an->has_intersection = true;
      an->intersection_center = c.box.center();
      for (int l : c.lanes) an->intersection_lanes.push_back(lane(l).id);
      an->perpendicular_up = c.up;
      an->perpendicular_down = c.down;
      m.perpendicular_up_lanes = c.up;
      m.perpendicular_down_lanes = c.down;
      m.intersection_distance =
          distance_bin(std::max(0.0, c.box.center().x), o_.intersection_distance_gap_m, o_.distance_range_m);
    }
    const int cap = o_.max_lane_count;
    m.same_direction_lanes = std::min(m.same_direction_lanes, cap);
    m.opposite_lanes = std::min(m.opposite_lanes, cap);
    m.perpendicular_up_lanes = std::min(m.perpendicular_up_lanes, cap);
    m.perpendicular_down_lanes = std::min(m.perpendicular_down_lanes, cap);
    m.ego_lane = std::min(m.ego_lane, m.same_direction_lanes);
    return m;
  }

 private:
  struct Cluster {
    std::vector<int> lanes;
    Bounds box;
    int up = 0, down = 0;
  };

  const Lane& lane(int i) const { return map_.lanes[static_cast<size_t>(i)]; }
  bool junction(int i) const { return junction_[static_cast<size_t>(i)]; }

  int index_of(int64_t id) const { return index_.index_of(id); }

  // 1. The ego's lane: the centreline nearest to the ego at step 0 (within
  //    lane_match_max_distance_m, heading within lane_match_max_heading_rad, the ego not beyond
  //    either end), scored by distance + 2 m/rad * heading mismatch (+0.5 m for junction lanes).
  void match_ego_lane() {
    const detail::LaneMatch m = detail::match_lane(index_, Vec2{0, 0}, 0.0, o_, &junction_, /*with_arc=*/true);
    ego_lane_ = m.lane;
    ego_arc_ = m.arc_m;
  }

  // 2. The cross-section: on the ego's lane at the ego (kept 5 m from the lane's ends); for a
  //    junction lane, 5 m before the end of the non-junction lane that leads into it (or after
  //    the start of the one it leads to); with no lane, at the ego's own pose.
  void choose_section() {
    P_ = {0, 0};
    heading_ = 0.0;
    ref_lane_ = -1;
    if (ego_lane_ < 0) return;
    int ref = ego_lane_;
    double arc = ego_arc_;
    if (junction(ego_lane_)) {
      ref = walk_to_road(ego_lane_, /*backwards=*/true);
      if (ref >= 0) {
        arc = index_.length(ref);
      } else {
        ref = walk_to_road(ego_lane_, /*backwards=*/false);
        arc = 0.0;
      }
      if (ref < 0) return;
    }
    const double len = index_.length(ref);
    const double lo = std::min(kSectionEndMarginM, 0.5 * len);
    const double hi = std::max(len - kSectionEndMarginM, 0.5 * len);
    arc = std::clamp(arc, lo, hi);
    const auto pose = geometry::interpolate_at(lane(ref).centerline, arc);
    ref_lane_ = ref;
    P_ = pose.point;
    heading_ = pose.heading_rad;
  }

  // Nearest non-junction lane through entry (backwards) or exit links, breadth first.
  int walk_to_road(int start, bool backwards) const {
    std::vector<int> frontier = {start};
    std::unordered_set<int> seen = {start};
    for (int hop = 0; hop < kMaxGraphHops && !frontier.empty(); ++hop) {
      std::vector<int> next;
      for (int i : frontier) {
        for (int64_t id : backwards ? lane(i).entry_lanes : lane(i).exit_lanes) {
          const int j = index_of(id);
          if (j < 0 || !seen.insert(j).second || lane(j).centerline.size() < 2) continue;
          if (!junction(j)) return j;
          next.push_back(j);
        }
      }
      frontier = std::move(next);
    }
    return -1;
  }

  // 3. Where each non-junction lane crosses the section line {P + s n, |s| <= half width}
  //    (n = left normal), classified by its heading there relative to the reference heading:
  //    same (< 45 deg) or opposite (> 135 deg); others are ignored. One crossing per lane (the
  //    one nearest to P); crossings closer than lane_dedupe_m are one lane.
  void take_section(std::vector<Crossing>* same, std::vector<Crossing>* opposite) const {
    const Vec2 u = unit(heading_), n = unit(heading_ + 0.5 * kPi);
    for (size_t i = 0; i < map_.lanes.size(); ++i) {
      const Lane& l = map_.lanes[i];
      if (junction(static_cast<int>(i)) || l.centerline.size() < 2) continue;
      if (index_.box(static_cast<int>(i)).distance_to(P_) > o_.section_half_width_m) continue;
      double best_s = kInf, best_h = 0.0;
      index_.for_segments_crossing(static_cast<int>(i), P_, u, o_.section_half_width_m, [&](int k) {
        const Vec2 a = l.centerline[static_cast<size_t>(k)], b = l.centerline[static_cast<size_t>(k) + 1];
        const double da = dot(a - P_, u), db = dot(b - P_, u);
        if (da == db) return;
        if ((da > 0 && db > 0) || (da < 0 && db < 0)) return;
        const double t = da / (da - db);
        const double s = dot(a + (b - a) * t - P_, n);
        if (std::fabs(s) > o_.section_half_width_m || std::fabs(s) >= std::fabs(best_s)) return;
        best_s = s;
        best_h = std::atan2(b.y - a.y, b.x - a.x);
      });
      if (best_s == kInf) continue;
      const double rel = std::fabs(geometry::wrap_angle(best_h - heading_));
      if (rel < 0.25 * kPi)
        same->push_back({static_cast<int>(i), best_s});
      else if (rel > 0.75 * kPi)
        opposite->push_back({static_cast<int>(i), best_s});
    }
    if (ref_lane_ < 0) same->push_back({-1, 0.0});  // the ego's own (unmapped) lane
    dedupe(same);
    dedupe(opposite);
  }

  void dedupe(std::vector<Crossing>* v) const {
    std::sort(v->begin(), v->end(),
              [](const Crossing& a, const Crossing& b) { return a.s != b.s ? a.s < b.s : a.lane < b.lane; });
    std::vector<Crossing> out;
    for (const Crossing& c : *v) {
      if (!out.empty() && c.s - out.back().s < o_.lane_dedupe_m) {
        // Keep the reference lane (or the ego marker) as the group's representative.
        if (c.lane == ref_lane_) out.back() = c;
        continue;
      }
      out.push_back(c);
    }
    *v = std::move(out);
  }

  bool neighbours(int a, int b) const {
    if (a < 0 || b < 0) return false;
    const Lane& la = lane(a);
    const Lane& lb = lane(b);
    return contains(la.left_neighbors, lb.id) || contains(la.right_neighbors, lb.id) ||
           contains(lb.left_neighbors, la.id) || contains(lb.right_neighbors, la.id);
  }

  // 4. The ego road: from the ego's crossing outwards, same-direction crossings whose gap to the
  //    previous one is <= max_lane_gap_m or that are neighbour-linked to it. Right to left.
  std::vector<Crossing> ego_road(const std::vector<Crossing>& same, int* ego_pos) const {
    int e = -1;
    for (size_t i = 0; i < same.size(); ++i) {
      if (same[i].lane == ref_lane_) e = static_cast<int>(i);
    }
    std::vector<Crossing> v = same;
    if (e < 0) {  // defensive: the reference lane did not cross its own section
      v.push_back({ref_lane_, 0.0});
      std::sort(v.begin(), v.end(), [](const Crossing& a, const Crossing& b) { return a.s < b.s; });
      for (size_t i = 0; i < v.size(); ++i) {
        if (v[i].lane == ref_lane_ && v[i].s == 0.0) e = static_cast<int>(i);
      }
    }
    auto joined = [&](int a, int b) {
      return std::fabs(v[static_cast<size_t>(a)].s - v[static_cast<size_t>(b)].s) <= o_.max_lane_gap_m ||
             neighbours(v[static_cast<size_t>(a)].lane, v[static_cast<size_t>(b)].lane);
    };
    int lo = e, hi = e;
    while (lo - 1 >= 0 && joined(lo - 1, lo)) --lo;
    while (hi + 1 < static_cast<int>(v.size()) && joined(hi + 1, hi)) ++hi;
    *ego_pos = e - lo;
    return std::vector<Crossing>(v.begin() + lo, v.begin() + hi + 1);
  }

  // 5. Opposite lanes: the opposite crossing nearest to the ego road (within max_median_width_m
  //    of its edge, on either side), then outwards on that side while gaps <= max_lane_gap_m.
  std::vector<Crossing> opposite_road(const std::vector<Crossing>& opp, double s_lo, double s_hi) const {
    int seed = -1;
    double best = kInf;
    for (size_t i = 0; i < opp.size(); ++i) {
      const double s = opp[i].s;
      if (s >= s_lo && s <= s_hi) continue;  // inside the ego road's span: not an opposite road
      const double gap = s < s_lo ? s_lo - s : s - s_hi;
      if (gap <= o_.max_median_width_m && gap < best) {
        best = gap;
        seed = static_cast<int>(i);
      }
    }
    if (seed < 0) return {};
    const bool left = opp[static_cast<size_t>(seed)].s > s_hi;
    std::vector<Crossing> out = {opp[static_cast<size_t>(seed)]};
    if (left) {
      for (size_t i = static_cast<size_t>(seed) + 1; i < opp.size() && opp[i].s - opp[i - 1].s <= o_.max_lane_gap_m;
           ++i)
        out.push_back(opp[i]);
    } else {
      for (int i = seed - 1;
           i >= 0 && opp[static_cast<size_t>(i + 1)].s - opp[static_cast<size_t>(i)].s <= o_.max_lane_gap_m; --i)
        out.push_back(opp[static_cast<size_t>(i)]);
    }
    return out;
  }

  // 6. Junctions: junction lanes (interpolating or junction-internal) joined when linked in the
  //    lane graph or within junction_link_m of each other. A junction is an intersection when
  //    perpendicular lanes (45..135 deg to the reference heading) end or start at it (within
  //    arm_touch_m of its bounding box, or linked to its lanes); it has arms on both sides of
  //    the ego road, and each arm's up / down lanes are counted at distinct positions along the
  //    ego's direction. The counts are the maxima over the two arms.
  void build_junctions() {
    std::vector<int> jl;
    for (size_t i = 0; i < map_.lanes.size(); ++i) {
      if (junction(static_cast<int>(i)) && !map_.lanes[i].centerline.empty()) jl.push_back(static_cast<int>(i));
    }
    UnionFind uf(static_cast<int>(jl.size()));
    std::unordered_map<int, int> pos;
    for (size_t k = 0; k < jl.size(); ++k) pos.emplace(jl[k], static_cast<int>(k));
    for (const auto& [a, b] : index_.crossing_pairs()) uf.unite(pos.at(a), pos.at(b));
    for (size_t k = 0; k < jl.size(); ++k) {  // graph links (cheap)
      const Lane& l = lane(jl[k]);
      for (const auto* ids : {&l.exit_lanes, &l.entry_lanes}) {
        for (int64_t id : *ids) {
          const int j = index_of(id);
          auto it = pos.find(j);
          if (it != pos.end()) uf.unite(static_cast<int>(k), it->second);
        }
      }
    }
    if (index_.search() == LaneSearch::kScan) {
      for (size_t a = 0; a < jl.size(); ++a) {
        for (size_t b = a + 1; b < jl.size(); ++b) {
          if (uf.find(static_cast<int>(a)) == uf.find(static_cast<int>(b))) continue;
          if (!index_.box(jl[a]).near(index_.box(jl[b]), o_.junction_link_m)) continue;
          if (polyline_distance(index_.coarse(jl[a]), index_.coarse(jl[b])) <= o_.junction_link_m) {
            uf.unite(static_cast<int>(a), static_cast<int>(b));
          }
        }
      }
    } else {
      // The same pairs, found by a sweep over the boxes' x extents (pairs whose boxes are apart
      // fail the test above anyway), and the same decision with an early exit: the components
      // come out the same (only already joined pairs are skipped, in any order).
      std::vector<size_t> by_x(jl.size());
      for (size_t k = 0; k < jl.size(); ++k) by_x[k] = k;
      std::sort(by_x.begin(), by_x.end(), [&](size_t u, size_t v) {
        const double xu = index_.box(jl[u]).x0, xv = index_.box(jl[v]).x0;
        return xu != xv ? xu < xv : u < v;
      });
      const double m = o_.junction_link_m;
      for (size_t i = 0; i < by_x.size(); ++i) {
        const size_t a = by_x[i];
        const Bounds& ba = index_.box(jl[a]);
        for (size_t k = i + 1; k < by_x.size(); ++k) {
          const size_t b = by_x[k];
          const Bounds& bb = index_.box(jl[b]);
          if (bb.x0 - m > ba.x1) break;  // every later box starts farther right still
          if (!ba.near(bb, m)) continue;
          if (uf.find(static_cast<int>(a)) == uf.find(static_cast<int>(b))) continue;
          if (polylines_within(index_.coarse(jl[a]), index_.coarse(jl[b]), m)) {
            uf.unite(static_cast<int>(a), static_cast<int>(b));
          }
        }
      }
    }
    std::unordered_map<int, int> root_to_cluster;
    cluster_of_.assign(map_.lanes.size(), -1);
    for (size_t k = 0; k < jl.size(); ++k) {
      const int r = uf.find(static_cast<int>(k));
      auto it = root_to_cluster.find(r);
      if (it == root_to_cluster.end()) {
        it = root_to_cluster.emplace(r, static_cast<int>(clusters_.size())).first;
        clusters_.emplace_back();
      }
      Cluster& c = clusters_[static_cast<size_t>(it->second)];
      c.lanes.push_back(jl[k]);
      c.box.add(index_.box(jl[k]));
      cluster_of_[static_cast<size_t>(jl[k])] = it->second;
    }
    for (size_t ci = 0; ci < clusters_.size(); ++ci) count_arms(static_cast<int>(ci));
  }

  void count_arms(int ci) {
    Cluster& c = clusters_[static_cast<size_t>(ci)];
    const Vec2 u = unit(heading_), n = unit(heading_ + 0.5 * kPi);
    const Vec2 centre = c.box.center();
    std::vector<double> buckets[2][2];  // [left arm][up]
    for (size_t i = 0; i < map_.lanes.size(); ++i) {
      const Lane& l = map_.lanes[i];
      if (junction(static_cast<int>(i)) || l.centerline.size() < 2) continue;
      // Which end touches the junction: a graph link decides, else the nearer end within reach.
      int end = -1;  // 0 = front (leaves the junction), 1 = back (enters it)
      if (index_.search() == LaneSearch::kScan) {
        for (int jlane : c.lanes) {
          const Lane& j = lane(jlane);
          if (contains(l.exit_lanes, j.id) || contains(j.entry_lanes, l.id)) end = 1;
          if (contains(l.entry_lanes, j.id) || contains(j.exit_lanes, l.id)) end = 0;
          if (end >= 0) break;
        }
      } else {
        end = linked_end(static_cast<int>(i), ci);
      }
      if (end < 0) {
        const double df = c.box.distance_to(l.centerline.front());
        const double db = c.box.distance_to(l.centerline.back());
        if (std::min(df, db) > o_.arm_touch_m) continue;
        end = df <= db ? 0 : 1;
      }
      Vec2 dir;
      if (!index_.end_direction(static_cast<int>(i), end == 0, &dir)) continue;  // cached end_direction
      // Perpendicular (45..135 degrees to the reference heading, exclusive) and on which side:
      // decided on a rough bearing unless it is near 45 or 135 degrees (then with atan2); between
      // them the rough and the exact angle have the same sign.
      int up = -1;  // -1: not perpendicular
      bool decided = false;
      if (dir.x != 0 && dir.y != 0) {
        const double rr = geometry::wrap_angle(detail::rough_atan2(dir.y, dir.x) - heading_), r = std::fabs(rr);
        const double m = detail::kRoughMarginRad;
        if (r < 0.25 * kPi - m || r > 0.75 * kPi + m) {
          decided = true;
        } else if (r > 0.25 * kPi + m && r < 0.75 * kPi - m) {
          up = rr > 0 ? 1 : 0;
          decided = true;
        }
      }
      if (!decided) {
        const double rel = geometry::wrap_angle(std::atan2(dir.y, dir.x) - heading_);
        const double a = std::fabs(rel);
        if (a > 0.25 * kPi && a < 0.75 * kPi) up = rel > 0 ? 1 : 0;
      }
      if (up < 0) continue;  // not perpendicular
      const Vec2 q = end == 0 ? l.centerline.front() : l.centerline.back();
      const int left_arm = dot(q - centre, n) > 0 ? 1 : 0;
      buckets[left_arm][up].push_back(dot(q - centre, u));
    }
    int count[2][2] = {{0, 0}, {0, 0}};
    for (int arm = 0; arm < 2; ++arm) {
      for (int up = 0; up < 2; ++up) {
        auto& v = buckets[arm][up];
        std::sort(v.begin(), v.end());
        for (size_t k = 0; k < v.size(); ++k) {
          if (k == 0 || v[k] - v[k - 1] >= o_.lane_dedupe_m) ++count[arm][up];
        }
      }
    }
    c.up = std::max(count[0][1], count[1][1]);
    c.down = std::max(count[0][0], count[1][0]);
  }

  // The scan above without the scan: the lane graph's links between non-junction lanes and
  // junction lanes, collected once (both directions of each link, every lane holding a linked
  // id). For lane l and cluster ci: the first of the cluster's lanes (ascending index) linked to l
  // decides, 0 when l leaves it (l's entry / its exit), 1 when l enters it.
  struct Link {
    int junction_lane;
    int8_t enters;  // bit 0: l's exit or the junction lane's entry; bit 1: the other way round
  };
  int linked_end(int l, int ci) {
    if (!links_built_) build_links();
    int best = -1, end = -1;
    for (int e = link_begin_[static_cast<size_t>(l)]; e < link_begin_[static_cast<size_t>(l) + 1]; ++e) {
      const Link& k = links_[static_cast<size_t>(e)];
      if (cluster_of_[static_cast<size_t>(k.junction_lane)] != ci) continue;
      if (best >= 0 && k.junction_lane > best) continue;
      if (k.junction_lane != best) {
        best = k.junction_lane;
        end = -1;
      }
      if (k.enters & 1) end = std::max(end, 1);
      if (k.enters & 2) end = 0;
    }
    return end;
  }
  void build_links() {
    links_built_ = true;
    const size_t n = map_.lanes.size();
    // (lane, link) in the order found; then grouped by lane (in that order within a lane), one
    // link per junction lane with the bits of all its occurrences.
    struct Found {
      int l;
      Link k;
    };
    std::vector<Found> found;
    std::vector<std::pair<int64_t, int>> ids;  // every lane by id (ids may repeat)
    for (size_t i = 0; i < n; ++i) ids.emplace_back(map_.lanes[i].id, static_cast<int>(i));
    std::sort(ids.begin(), ids.end());
    auto for_id = [&](int64_t id, auto&& f) {
      auto it = std::lower_bound(ids.begin(), ids.end(), std::make_pair(id, std::numeric_limits<int>::min()));
      for (; it != ids.end() && it->first == id; ++it) f(it->second);
    };
    auto add = [&](int l, int j, int8_t bit) {
      if (junction(l) || !junction(j)) return;
      found.push_back({l, {j, bit}});
    };
    for (size_t i = 0; i < n; ++i) {
      const Lane& x = map_.lanes[i];
      const int xi = static_cast<int>(i);
      if (!junction(xi)) {
        for (int64_t id : x.exit_lanes) for_id(id, [&](int j) { add(xi, j, 1); });
        for (int64_t id : x.entry_lanes) for_id(id, [&](int j) { add(xi, j, 2); });
      } else {
        for (int64_t id : x.entry_lanes) for_id(id, [&](int l) { add(l, xi, 1); });
        for (int64_t id : x.exit_lanes) for_id(id, [&](int l) { add(l, xi, 2); });
      }
    }
    std::stable_sort(found.begin(), found.end(), [](const Found& u, const Found& v) { return u.l < v.l; });
    link_begin_.assign(n + 1, 0);
    links_.clear();
    links_.reserve(found.size());
    for (size_t f = 0; f < found.size();) {
      const int l = found[f].l;
      const size_t first = links_.size();
      for (; f < found.size() && found[f].l == l; ++f) {
        bool merged = false;
        for (size_t e = first; e < links_.size() && !merged; ++e) {
          if (links_[e].junction_lane == found[f].k.junction_lane) {
            links_[e].enters = static_cast<int8_t>(links_[e].enters | found[f].k.enters);
            merged = true;
          }
        }
        if (!merged) links_.push_back(found[f].k);
      }
      link_begin_[static_cast<size_t>(l) + 1] = static_cast<int>(links_.size() - first);
    }
    for (size_t i = 0; i < n; ++i) link_begin_[i + 1] += link_begin_[i];
  }

  bool is_intersection(int ci) const {
    const Cluster& c = clusters_[static_cast<size_t>(ci)];
    return c.up + c.down > 0;
  }

  // 7. The intersection ahead: the ego's own junction when it is in one; else the first one
  //    reached along exit links from the ego's lane within distance_range_m of travel; else
  //    (no link leads to one) the one with the smallest centre x among those whose box overlaps
  //    the corridor 0 <= x <= distance_range_m, |y| <= corridor_half_width_m.
  int intersection_ahead() const {
    if (ego_lane_ >= 0) {
      const int own = cluster_of_[static_cast<size_t>(ego_lane_)];
      if (own >= 0 && is_intersection(own)) return own;
      struct Item {
        int lane;
        double end_dist;  // travel from the ego to the end of this lane
      };
      std::vector<Item> queue = {{ego_lane_, index_.length(ego_lane_) - ego_arc_}};
      std::unordered_set<int> seen = {ego_lane_};
      int best = -1;
      double best_d = kInf;
      for (size_t qi = 0; qi < queue.size() && qi < static_cast<size_t>(kMaxBfsLanes); ++qi) {
        const Item it = queue[qi];
        if (it.end_dist > o_.distance_range_m) continue;
        for (int64_t id : lane(it.lane).exit_lanes) {
          const int j = index_of(id);
          if (j < 0 || !seen.insert(j).second) continue;
          const int cj = cluster_of_[static_cast<size_t>(j)];
          if (cj >= 0 && is_intersection(cj)) {
            if (it.end_dist < best_d) {
              best_d = it.end_dist;
              best = cj;
            }
            continue;
          }
          queue.push_back({j, it.end_dist + index_.length(j)});
        }
      }
      if (best >= 0) return best;
    }
    int best = -1;
    double best_x = kInf;
    Bounds corridor;
    corridor.add(Vec2{0.0, -o_.corridor_half_width_m});
    corridor.add(Vec2{o_.distance_range_m, o_.corridor_half_width_m});
    for (size_t ci = 0; ci < clusters_.size(); ++ci) {
      if (!is_intersection(static_cast<int>(ci))) continue;
      const Bounds& b = clusters_[ci].box;
      if (!b.near(corridor, 0.0)) continue;
      const double x = b.center().x;
      if (x < best_x) {
        best_x = x;
        best = static_cast<int>(ci);
      }
    }
    return best;
  }

  const Map& map_;
  const CodeOptions& o_;
  const detail::LaneIndex& index_;
  const std::vector<uint8_t>& junction_;  // per lane: 1 for a junction lane
  int ego_lane_ = -1;
  double ego_arc_ = 0.0;
  int ref_lane_ = -1;
  Vec2 P_;
  double heading_ = 0.0;
  std::vector<Cluster> clusters_;
  std::vector<int> cluster_of_;
  std::vector<Link> links_;      // lane l's (non-junction lanes only): [link_begin_[l], link_begin_[l + 1])
  std::vector<int> link_begin_;  // [lanes + 1]
  bool links_built_ = false;
};

}  // namespace

MapCode extract_map_code(const scene::Scene& w, const CodeOptions& options, MapAnalysis* analysis, LaneSearch search) {
  options.validate();
  ITRAJ_CHECK(w.ego_index >= 0 && w.ego_index < static_cast<int32_t>(w.agents.size()) && !w.ego().states.empty() &&
                  w.ego().states[0].valid,
              "scenario '%s': the map code needs an ego valid at step 0", w.provenance.scenario_id.c_str());
  const auto& e0 = w.ego().states[0];
  ITRAJ_CHECK(e0.x_m == 0.0 && e0.y_m == 0.0 && e0.heading_rad == 0.0,
              "scenario '%s': the map code needs the ego at the origin heading +x at step 0 (a "
              "window); found (%g, %g) heading %g rad",
              w.provenance.scenario_id.c_str(), e0.x_m, e0.y_m, e0.heading_rad);
  const detail::LaneIndex index(w.map, search);
  return detail::map_code(options, index, analysis);
}

MapCode extract_map_code(const scene::Scene& w, const CodeOptions& options, MapAnalysis* analysis) {
  return extract_map_code(w, options, analysis, LaneSearch::kIndexed);
}

namespace detail {

MapCode map_code(const CodeOptions& options, const LaneIndex& index, MapAnalysis* analysis) {
  MapAnalysis local;
  MapAnalysis* an = analysis ? analysis : &local;
  *an = MapAnalysis{};
  MapCoder coder(options, index);
  return coder.run(an);
}

}  // namespace detail

}  // namespace itraj::codes
