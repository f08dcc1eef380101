#include "lane_match.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "interacttraj/geometry/polyline.h"

namespace itraj::codes::detail {

using geometry::PolylineProjection;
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
/// Pruning slack (metres): a box or squared-distance test only skips what is farther than the
/// bound by more than this, far above the rounding of any distance computed here.
constexpr double kPruneSlackM = 1e-6;

/// Two lanes whose centrelines cross at this angle or more (up to 180 - it) cross in a junction.
constexpr double kMinCrossingAngleRad = 20.0 * geometry::kPi / 180.0;
/// Cell of the crossing test's grid.
constexpr double kCrossingCellM = 8.0;
/// The polyline with interior points dropped until consecutive points are >= kCoarseSpacingM
/// apart (ends kept). For the crossing and proximity tests only: at a 10 m curve radius the
/// coarse line is within 3^2 / (8 * 10) = 0.11 m of the original.
constexpr double kCoarseSpacingM = 3.0;

// The first i in [from, end) with (p[i] - l).squared_norm() >= m2 (end when there is none).
inline size_t first_at_least(const Vec2* p, size_t from, size_t end, Vec2 l, double m2) {
  for (size_t i = from; i < end; ++i) {
    const double dx = p[i].x - l.x, dy = p[i].y - l.y;
    if (dx * dx + dy * dy >= m2) return i;
  }
  return end;
}

// Appends the coarse polyline of pts to out.
void coarsen(const std::vector<Vec2>& pts, std::vector<Vec2>& out) {
  if (pts.size() <= 2) {
    out.insert(out.end(), pts.begin(), pts.end());
    return;
  }
  // distance(pts[i], last kept) >= kCoarseSpacingM, decided on the squared distance unless it is
  // within rounding of the spacing squared (then exactly as distance() computes it).
  const double m2 = kCoarseSpacingM * kCoarseSpacingM, above = m2 * (1 + 1e-9), below = m2 * (1 - 1e-9);
  out.push_back(pts.front());
  const Vec2* p = pts.data();
  const size_t end = pts.size() - 1;
  Vec2 last = p[0];
  // Points closer than `below` (most) are dropped without a decision.
  for (size_t i = first_at_least(p, 1, end, last, below); i < end; i = first_at_least(p, i + 1, end, last, below)) {
    if ((p[i] - last).squared_norm() > above || distance(p[i], last) >= kCoarseSpacingM) {
      last = p[i];
      out.push_back(last);
    }
  }
  out.push_back(pts.back());
}

// floor(v) as an integer, for |v| < 2^62 (std::floor is a library call on baseline x86-64).
inline int64_t floor_int(double v) {
  const int64_t i = static_cast<int64_t>(v);
  return static_cast<double>(i) > v ? i - 1 : i;
}

// Segment k of pts against p, with the arithmetic of geometry::project_onto.
struct SegmentFoot {
  Vec2 a, d;
  double len2 = 0.0, t = 0.0;
  Vec2 foot;
};
inline SegmentFoot segment_foot(const std::vector<Vec2>& pts, size_t k, Vec2 p) {
  SegmentFoot s;
  s.a = pts[k];
  s.d = pts[k + 1] - pts[k];
  s.len2 = s.d.squared_norm();
  s.t = s.len2 > 0 ? std::clamp(dot(p - s.a, s.d) / s.len2, 0.0, 1.0) : 0.0;
  s.foot = s.a + s.d * s.t;
  return s;
}

}  // namespace

// ---- LaneIndex ----------------------------------------------------------------------------------

LaneIndex::LaneIndex(const scene::Map& map, LaneSearch search) : table_(map), search_(search) {
  const size_t n = map.lanes.size();
  ends_known_.assign(n, 0);
  ends_ok_.assign(n, 0);
  front_dir_.resize(n);
  back_dir_.resize(n);
}

void LaneIndex::fill_ends(int i) const {
  const size_t k = static_cast<size_t>(i);
  const auto& cl = lane(i).centerline;
  int8_t ok = 0;
  if (detail::end_direction(cl, true, &front_dir_[k])) ok |= 1;
  if (detail::end_direction(cl, false, &back_dir_[k])) ok |= 2;
  ends_ok_[k] = ok;
  ends_known_[k] = 1;
}

void LaneIndex::build_grid() const {
  if (grid_built_) return;
  grid_built_ = true;
  const size_t n = static_cast<size_t>(size());
  stamp_.assign(n, -1);
  geometry::Bounds all;
  bool any = false;
  for (size_t i = 0; i < n; ++i) {
    if (lane(static_cast<int>(i)).centerline.size() < 2) continue;
    all.add(box(static_cast<int>(i)));
    any = true;
  }
  if (!any) return;
  // At most 256 cells a side (a source map much larger than a window gets coarser cells).
  const double extent = std::max(all.x1 - all.x0, all.y1 - all.y0);
  grid_cell_ = std::max(kGridCellM, extent / 256.0);
  grid_x0_ = all.x0;
  grid_y0_ = all.y0;
  const double inv = 1.0 / grid_cell_;
  grid_nx_ = static_cast<int>((all.x1 - all.x0) * inv) + 1;
  grid_ny_ = static_cast<int>((all.y1 - all.y0) * inv) + 1;
  const size_t cells = static_cast<size_t>(grid_nx_) * static_cast<size_t>(grid_ny_);
  // Each lane goes into the cells its bounding box overlaps (the boxes lie inside the grid).
  struct Range {
    int x0, x1, y0, y1;
  };
  std::vector<Range> ranges(n, Range{0, -1, 0, -1});
  cell_begin_.assign(cells + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    if (lane(static_cast<int>(i)).centerline.size() < 2) continue;
    const geometry::Bounds& b = box(static_cast<int>(i));
    Range& r = ranges[i];
    r = {static_cast<int>((b.x0 - grid_x0_) * inv), std::min(grid_nx_ - 1, static_cast<int>((b.x1 - grid_x0_) * inv)),
         static_cast<int>((b.y0 - grid_y0_) * inv), std::min(grid_ny_ - 1, static_cast<int>((b.y1 - grid_y0_) * inv))};
    for (int cy = r.y0; cy <= r.y1; ++cy) {
      for (int cx = r.x0; cx <= r.x1; ++cx)
        ++cell_begin_[static_cast<size_t>(cy) * static_cast<size_t>(grid_nx_) + static_cast<size_t>(cx) + 1];
    }
  }
  for (size_t c = 0; c < cells; ++c) cell_begin_[c + 1] += cell_begin_[c];
  cell_lanes_.assign(static_cast<size_t>(cell_begin_[cells]), -1);
  std::vector<int> fill(cell_begin_.begin(), cell_begin_.end() - 1);
  for (size_t i = 0; i < n; ++i) {
    const Range& r = ranges[i];
    for (int cy = r.y0; cy <= r.y1; ++cy) {
      for (int cx = r.x0; cx <= r.x1; ++cx) {
        cell_lanes_[static_cast<size_t>(
            fill[static_cast<size_t>(cy) * static_cast<size_t>(grid_nx_) + static_cast<size_t>(cx)]++)] =
            static_cast<int>(i);
      }
    }
  }
}

void LaneIndex::lanes_near(Vec2 p, double r, std::vector<std::pair<double, int>>* out) const {
  out->clear();
  // box_distance(i, p) <= r, decided on the squared distance unless it is within rounding of r
  // (the square root of the squared distance and hypot differ by an ulp or so).
  const double hi2 = (r + kPruneSlackM) * (r + kPruneSlackM);
  const double lo2 = r > kPruneSlackM ? (r - kPruneSlackM) * (r - kPruneSlackM) : -1.0;
  auto consider = [&](int i) {
    const double d2 = box(i).squared_distance_to(p);
    if (d2 > hi2 || (d2 > lo2 && box_distance(i, p) > r) || lane(i).centerline.size() < 2) return;
    out->emplace_back(d2, i);
  };
  if (search_ == LaneSearch::kScan) {
    for (int i = 0; i < size(); ++i) consider(i);
    return;
  }
  build_grid();
  if (cell_lanes_.empty()) return;
  const double q = r + kPruneSlackM;
  // Cell of a coordinate, clamped to [-1, n] before the cast (far-away points stay in range).
  auto cell_at = [&](double v, double origin, int n) {
    return static_cast<int>(std::clamp(std::floor((v - origin) / grid_cell_), -1.0, static_cast<double>(n)));
  };
  const int cx0 = std::max(0, cell_at(p.x - q, grid_x0_, grid_nx_));
  const int cy0 = std::max(0, cell_at(p.y - q, grid_y0_, grid_ny_));
  const int cx1 = std::min(grid_nx_ - 1, cell_at(p.x + q, grid_x0_, grid_nx_));
  const int cy1 = std::min(grid_ny_ - 1, cell_at(p.y + q, grid_y0_, grid_ny_));
  ++query_;
  for (int cy = cy0; cy <= cy1; ++cy) {
    for (int cx = cx0; cx <= cx1; ++cx) {
      const size_t cell = static_cast<size_t>(cy) * static_cast<size_t>(grid_nx_) + static_cast<size_t>(cx);
      for (int k = cell_begin_[cell]; k < cell_begin_[cell + 1]; ++k) {
        const int i = cell_lanes_[static_cast<size_t>(k)];
        if (stamp_[static_cast<size_t>(i)] == query_) continue;
        stamp_[static_cast<size_t>(i)] = query_;
        consider(i);
      }
    }
  }
  std::sort(out->begin(), out->end(), [](const auto& u, const auto& v) { return u.second < v.second; });
}

// The nearest segment of lane i to p (the lowest index among equally near ones, as
// geometry::project_onto finds it) and its distance, when it is within r; segment -1 when none is
// (lane i needs >= 2 points). kIndexed skips chunks and segments that are certainly farther than
// the best so far (or r); kScan examines every segment.
LaneIndex::Nearest LaneIndex::nearest(int i, Vec2 p, double r) const {
  if (search_ == LaneSearch::kScan) return search_nearest(i, p, r);
  // The same point asked again (the trajectory rules project one state onto one lane several
  // times): the answer found before. A nearest segment within r is the one found with any larger
  // r (the pruning keeps every segment within rounding of it), so it answers every r; "none
  // within r" answers every r' <= r.
  if (memo_.empty()) memo_.resize(static_cast<size_t>(size()));
  Memo& m = memo_[static_cast<size_t>(i)];
  uint64_t px, py;
  std::memcpy(&px, &p.x, sizeof px);
  std::memcpy(&py, &p.y, sizeof py);
  if (m.r >= 0 && m.px == px && m.py == py) {
    if (m.answer.segment >= 0) return m.answer.distance <= r ? m.answer : Nearest{};
    if (r <= m.r) return {};
  }
  const Nearest n = search_nearest(i, p, r);
  m = {px, py, r, n};
  return n;
}

LaneIndex::Nearest LaneIndex::search_nearest(int i, Vec2 p, double r) const {
  const auto& pts = lane(i).centerline;
  const size_t nseg = pts.size() - 1;
  double best = kInf;
  size_t best_k = 0;
  bool found = false;
  if (search_ == LaneSearch::kScan) {
    // Every segment, as geometry::project_onto examines them.
    for (size_t k = 0; k < nseg; ++k) {
      const double dist = distance(p, segment_foot(pts, k, p).foot);
      if (!found || dist < best) {
        best = dist;
        best_k = k;
        found = true;
      }
    }
  } else {
    // Squared distances first (no square roots): chunks whose box is farther than the nearest
    // segment so far, and segments farther than it, are dropped; the distances of the few
    // segments left (those within rounding of the nearest) decide, lowest index first among
    // equals, as project_onto's strict comparison in index order does. `bound` is
    // min(rr, best2 * (1 + 1e-9) + 1e-12), kept up to date as best2 falls.
    const int c0 = table_.chunk_begin(i), c1 = table_.chunk_begin(i + 1);
    const double rr = std::isinf(r) ? kInf : (r + kPruneSlackM) * (r + kPruneSlackM);
    double best2 = kInf, bound = rr;
    // The segments taken (at most every one: near[0 .. taken)) and the chunks' squared box
    // distances, in per-thread buffers grown to the longest lane seen.
    thread_local std::vector<std::pair<size_t, double>> near;
    thread_local std::vector<double> chunk_d2;
    if (near.size() < nseg) near.resize(nseg);
    if (chunk_d2.size() < static_cast<size_t>(c1 - c0)) chunk_d2.resize(static_cast<size_t>(c1 - c0));
    size_t taken = 0;
    int first = c0;
    double first_d2 = kInf;
    for (int c = c0; c < c1; ++c) {
      const double d2 = table_.chunk_box(c).squared_distance_to(p);
      chunk_d2[static_cast<size_t>(c - c0)] = d2;
      if (d2 < first_d2) {
        first_d2 = d2;
        first = c;
      }
    }
    auto take = [&](size_t k, double d2) {
      if (d2 > bound) return;
      near[taken++] = {k, d2};
      if (d2 < best2) {
        best2 = d2;
        bound = std::min(rr, best2 * (1 + 1e-9) + 1e-12);
      }
    };
#if defined(__SSE2__)
    static_assert(sizeof(Vec2) == 2 * sizeof(double) && offsetof(Vec2, y) == sizeof(double),
                  "a Vec2 is loaded as two adjacent doubles");
    const __m128d px = _mm_set1_pd(p.x), py = _mm_set1_pd(p.y);
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0);
#endif
    auto visit = [&](int c) {
      if (chunk_d2[static_cast<size_t>(c - c0)] > bound) return;
      const size_t k0 = static_cast<size_t>(c - c0) * kChunkSegments;
      const size_t k1 = std::min(nseg, k0 + kChunkSegments);
      size_t k = k0;
#if defined(__SSE2__)
      // Segments k and k + 1 at once, each with segment_foot's arithmetic in its own lane: len2 =
      // dx * dx + dy * dy, t = len2 > 0 ? clamp(dot(p - a, d) / len2, 0, 1) : 0 (clamp as
      // _mm_max_pd(0, v) then _mm_min_pd(1, v): v < 0 ? 0 : v, then 1 < v ? 1 : v), foot = a + d * t,
      // and the squared distance of p - foot. Both are looked at in order unless both are > bound.
      for (; k + 1 < k1; k += 2) {
        const __m128d q0 = _mm_loadu_pd(&pts[k].x), q1 = _mm_loadu_pd(&pts[k + 1].x);
        const __m128d q2 = _mm_loadu_pd(&pts[k + 2].x);
        const __m128d ax = _mm_unpacklo_pd(q0, q1), ay = _mm_unpackhi_pd(q0, q1);  // segment starts
        const __m128d dx = _mm_sub_pd(_mm_unpacklo_pd(q1, q2), ax), dy = _mm_sub_pd(_mm_unpackhi_pd(q1, q2), ay);
        const __m128d len2 = _mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy));
        const __m128d num = _mm_add_pd(_mm_mul_pd(_mm_sub_pd(px, ax), dx), _mm_mul_pd(_mm_sub_pd(py, ay), dy));
        const __m128d v = _mm_min_pd(one, _mm_max_pd(zero, _mm_div_pd(num, len2)));
        const __m128d t = _mm_and_pd(_mm_cmpgt_pd(len2, zero), v);
        const __m128d ex = _mm_sub_pd(px, _mm_add_pd(ax, _mm_mul_pd(dx, t)));
        const __m128d ey = _mm_sub_pd(py, _mm_add_pd(ay, _mm_mul_pd(dy, t)));
        const __m128d d2 = _mm_add_pd(_mm_mul_pd(ex, ex), _mm_mul_pd(ey, ey));
        if (_mm_movemask_pd(_mm_cmpgt_pd(d2, _mm_set1_pd(bound))) == 3) continue;
        double q[2];
        _mm_storeu_pd(q, d2);
        take(k, q[0]);
        take(k + 1, q[1]);
      }
#endif
      for (; k < k1; ++k) take(k, (p - segment_foot(pts, k, p).foot).squared_norm());
    };
    visit(first);
    for (int c = c0; c < c1; ++c) {
      if (c != first) visit(c);
    }
    for (size_t e = 0; e < taken; ++e) {
      const auto [k, d2] = near[e];
      if (d2 > bound) continue;
      const double dist = distance(p, segment_foot(pts, k, p).foot);
      if (!found || dist < best || (dist == best && k < best_k)) {
        best = dist;
        best_k = k;
        found = true;
      }
    }
  }
  if (!found || best > r) return {};
  return {static_cast<int>(best_k), best};
}

// The projection onto the nearest segment, its fields exactly as project_onto computes them for
// that segment; the fields not asked for are NaN (and cost nothing).
std::optional<PolylineProjection> LaneIndex::projection(int i, Vec2 p, double r, unsigned fields) const {
  const auto& pts = lane(i).centerline;
  if (pts.size() < 2) return std::nullopt;
  const Nearest n = nearest(i, p, r);
  if (n.segment < 0) return std::nullopt;
  const size_t k = static_cast<size_t>(n.segment);
  const SegmentFoot s = segment_foot(pts, k, p);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  PolylineProjection out;
  out.distance_m = n.distance;
  out.segment = n.segment;
  out.heading_rad = (fields & kHeading) ? std::atan2(s.d.y, s.d.x) : kNaN;
  out.arc_length_m = kNaN;
  out.lateral_m = kNaN;
  if (fields & (kLateral | kArc)) {
    // project_onto's side is cross / len (0 for len 0), its sign cross's unless the quotient
    // underflows to -0; only then, or for the arc, is len (a square root) computed.
    const double cr = cross(s.d, p - s.a);
    bool left = cr >= 0;
    double len = -1.0;
    if ((fields & kArc) || (!left && !(-cr >= 1e-200 * (std::fabs(s.d.x) + std::fabs(s.d.y))))) {
      len = s.d.norm();  // as project_onto and arc_lengths measure a segment
      left = (len > 0 ? cr / len : 0.0) >= 0;
    }
    out.lateral_m = left ? n.distance : -n.distance;
    if (fields & kArc) out.arc_length_m = table_.arc_prefix(i, k + 1)[k] + s.t * len;
  }
  return out;
}

std::optional<PolylineProjection> LaneIndex::project(int i, Vec2 p, unsigned fields) const {
  return projection(i, p, kInf, fields);
}

std::optional<PolylineProjection> LaneIndex::project_within(int i, Vec2 p, double r) const {
  return projection(i, p, r, kLateral | kHeading | kArc);
}

std::optional<PolylineProjection> LaneIndex::foot(int i, Vec2 p, double r, unsigned fields) const {
  return projection(i, p, r, fields & ~kArc);
}

double LaneIndex::arc_of(int i, const PolylineProjection& pr, Vec2 p) const {
  const SegmentFoot s = segment_foot(lane(i).centerline, static_cast<size_t>(pr.segment), p);
  const size_t k = static_cast<size_t>(pr.segment);
  return table_.arc_prefix(i, k + 1)[k] + s.t * s.d.norm();
}

PointSpan LaneIndex::coarse(int i) const {
  if (!coarse_built_) {
    coarse_built_ = true;
    size_t points = 0;
    for (int k = 0; k < size(); ++k) points += lane(k).centerline.size();
    coarse_.reserve(points);  // at most every point (one allocation for the map)
    coarse_begin_.assign(static_cast<size_t>(size()) + 1, 0);
    for (int k = 0; k < size(); ++k) {
      coarsen(lane(k).centerline, coarse_);
      coarse_begin_[static_cast<size_t>(k) + 1] = coarse_.size();
    }
  }
  const size_t b = coarse_begin_[static_cast<size_t>(i)];
  return {coarse_.data() + b, coarse_begin_[static_cast<size_t>(i) + 1] - b};
}

const std::vector<uint8_t>& LaneIndex::junction_flags() const {
  find_junction_lanes();
  return junction_;
}

const std::vector<std::pair<int, int>>& LaneIndex::crossing_pairs() const {
  find_junction_lanes();
  return crossing_pairs_;
}

// Junction lanes: flagged by the source (WOMD interpolating, SUMO/nuPlan junction-internal), or
// crossing another lane's centreline (a proper crossing, not at an end point) at 20..160 degrees.
// Maps split lanes at junction boundaries (WOMD, SUMO and nuPlan do), so only lanes inside a
// junction cross others; WOMD leaves most of them unflagged.
//
// The test runs on the coarse polylines. A crossing counts when its point x lies in a cell of
// kCrossingCellM that both segments are placed in: a segment is cut into pieces of at most one
// cell length and placed in the cells its pieces' bounding boxes overlap (a grid that once
// bucketed the segments; the rule is kept so that the flags stay the same bit for bit). The
// candidates are found without the grid: lane pairs whose coarse boxes overlap (a sweep along
// x), then chunk pairs of kCrossingChunk coarse segments whose boxes overlap, then segment pairs
// whose boxes overlap. Within a pair the lower lane index is the first segment, as in the grid.
void LaneIndex::find_junction_lanes() const {
  if (junctions_built_) return;
  junctions_built_ = true;
  const scene::Map& map = table_.map();
  const size_t n = map.lanes.size();
  junction_.assign(n, 0);
  for (size_t i = 0; i < n; ++i) junction_[i] = junction_flagged(map.lanes[i]) ? 1 : 0;
  const double min_sin = std::sin(kMinCrossingAngleRad);
  struct Seg {
    Vec2 a, b;
    geometry::Bounds box;
  };
  constexpr int kCrossingChunk = 8;
  std::vector<Seg> segs;
  std::vector<int> seg_begin(n + 1, 0), chunk_begin(n + 1, 0);
  std::vector<geometry::Bounds> chunk_box, lane_box(n);
  size_t coarse_points = 0;
  for (size_t i = 0; i < n; ++i) coarse_points += coarse(static_cast<int>(i)).size();
  segs.reserve(coarse_points);
  chunk_box.reserve(coarse_points / kCrossingChunk + n);
  for (size_t i = 0; i < n; ++i) {
    seg_begin[i] = static_cast<int>(segs.size());
    chunk_begin[i] = static_cast<int>(chunk_box.size());
    const PointSpan cl = coarse(static_cast<int>(i));
    int in_chunk = 0;  // segments of the lane's last chunk
    for (size_t k = 0; k + 1 < cl.size(); ++k) {
      const Vec2 a = cl[k], b = cl[k + 1];
      if (a == b) continue;
      // The box Bounds::add gives a, then b.
      const Seg g{a, b, {std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x), std::max(a.y, b.y)}};
      if (in_chunk == kCrossingChunk || in_chunk == 0) {
        chunk_box.push_back(g.box);
        in_chunk = 1;
      } else {
        chunk_box.back().add(g.box);
        ++in_chunk;
      }
      segs.push_back(g);
    }
    // The union of the chunk boxes: the box of every segment's, added in order (min and max
    // keep the first of equal values either way).
    for (size_t c = static_cast<size_t>(chunk_begin[i]); c < chunk_box.size(); ++c) lane_box[i].add(chunk_box[c]);
  }
  seg_begin[n] = static_cast<int>(segs.size());
  chunk_begin[n] = static_cast<int>(chunk_box.size());
  auto overlap = [](const geometry::Bounds& u, const geometry::Bounds& v) {
    return !(u.x1 < v.x0 || v.x1 < u.x0 || u.y1 < v.y0 || v.y1 < u.y0);
  };
  auto cell_of = [](double v) { return floor_int(v / kCrossingCellM); };
  // Is cell (cx, cy) one that segment g is placed in?
  auto placed_in = [&](const Seg& g, int64_t cx, int64_t cy) {
    const int pieces = std::max(1, static_cast<int>(std::ceil(distance(g.a, g.b) / kCrossingCellM)));
    for (int p = 0; p < pieces; ++p) {
      const Vec2 pa = g.a + (g.b - g.a) * (static_cast<double>(p) / pieces);
      const Vec2 pb = p + 1 == pieces ? g.b : g.a + (g.b - g.a) * (static_cast<double>(p + 1) / pieces);
      if (cx >= cell_of(std::min(pa.x, pb.x)) && cx <= cell_of(std::max(pa.x, pb.x)) &&
          cy >= cell_of(std::min(pa.y, pb.y)) && cy <= cell_of(std::max(pa.y, pb.y)))
        return true;
    }
    return false;
  };
  // s1 of lane i1 < lane i2 of s2.
  auto test = [&](size_t i1, const Seg& s1, size_t i2, const Seg& s2) {
    if (!overlap(s1.box, s2.box)) return;
    if (!geometry::segments_cross(s1.a, s1.b, s2.a, s2.b)) return;
    const Vec2 d1 = s1.b - s1.a, d2 = s2.b - s2.a;
    const double sn = cross(d1, d2) / (d1.norm() * d2.norm());
    if (std::fabs(sn) < min_sin) return;
    const double t = cross(s2.a - s1.a, d2) / cross(d1, d2);
    const Vec2 x = s1.a + d1 * t;
    const int64_t cx = cell_of(x.x), cy = cell_of(x.y);
    if (!placed_in(s1, cx, cy) || !placed_in(s2, cx, cy)) return;
    if (!junction_[i1] || !junction_[i2]) crossing_pairs_.emplace_back(static_cast<int>(i1), static_cast<int>(i2));
    junction_[i1] = 1;
    junction_[i2] = 1;
  };
  std::vector<int> by_x;
  for (size_t i = 0; i < n; ++i) {
    if (seg_begin[i + 1] > seg_begin[i]) by_x.push_back(static_cast<int>(i));
  }
  std::sort(by_x.begin(), by_x.end(), [&](int u, int v) {
    const double xu = lane_box[static_cast<size_t>(u)].x0, xv = lane_box[static_cast<size_t>(v)].x0;
    return xu != xv ? xu < xv : u < v;
  });
  for (size_t a = 0; a < by_x.size(); ++a) {
    const size_t ia = static_cast<size_t>(by_x[a]);
    for (size_t b = a + 1; b < by_x.size(); ++b) {
      const size_t ib = static_cast<size_t>(by_x[b]);
      if (lane_box[ib].x0 > lane_box[ia].x1) break;  // every later box starts farther right still
      if (!overlap(lane_box[ia], lane_box[ib])) continue;
      const size_t i1 = std::min(ia, ib), i2 = std::max(ia, ib);
      if (junction_flagged(map.lanes[i1]) && junction_flagged(map.lanes[i2])) continue;  // flagged both
      if (junction_[i1] && junction_[i2]) continue;  // nothing to learn (see crossing_pairs)
      for (int c1 = chunk_begin[i1]; c1 < chunk_begin[i1 + 1]; ++c1) {
        const geometry::Bounds& b1 = chunk_box[static_cast<size_t>(c1)];
        if (!overlap(b1, lane_box[i2])) continue;
        for (int c2 = chunk_begin[i2]; c2 < chunk_begin[i2 + 1]; ++c2) {
          if (!overlap(b1, chunk_box[static_cast<size_t>(c2)])) continue;
          const int k1 = seg_begin[i1] + (c1 - chunk_begin[i1]) * kCrossingChunk;
          const int k1e = std::min(seg_begin[i1 + 1], k1 + kCrossingChunk);
          const int k2 = seg_begin[i2] + (c2 - chunk_begin[i2]) * kCrossingChunk;
          const int k2e = std::min(seg_begin[i2 + 1], k2 + kCrossingChunk);
          const geometry::Bounds& b2 = chunk_box[static_cast<size_t>(c2)];
          for (int u = k1; u < k1e; ++u) {
            const Seg& s1 = segs[static_cast<size_t>(u)];
            if (!overlap(s1.box, b2)) continue;  // then it overlaps none of the chunk's segments either
            for (int v = k2; v < k2e; ++v) test(i1, s1, i2, segs[static_cast<size_t>(v)]);
          }
        }
      }
    }
  }
}

// ---- Matching and offsets -----------------------------------------------------------------------

LaneMatch match_lane(const LaneIndex& index, Vec2 p, double heading_rad, const CodeOptions& o,
                     const std::vector<uint8_t>* junction, bool with_arc) {
  LaneMatch best;
  PolylineProjection best_foot;
  double best_score = kInf;
  const double r = o.lane_match_max_distance_m;
  thread_local std::vector<std::pair<double, int>> order;  // (squared box distance, lane)
  index.lanes_near(p, r, &order);
  const bool indexed = index.search() == LaneSearch::kIndexed;
  // kIndexed: nearest boxes first, and a lane whose box is farther than the best score so far
  // (by more than rounding) cannot score better (score >= distance >= box distance); ties go to
  // the lower index, as in the scan's index order.
  if (indexed) std::sort(order.begin(), order.end());
  for (const auto& [box_d2, i] : order) {
    if (indexed && box_d2 > (best_score + kPruneSlackM) * (best_score + kPruneSlackM)) break;
    const auto pr = index.foot(i, p, indexed ? std::min(r, best_score) : r, LaneIndex::kHeading);
    if (!pr) continue;
    const double dh = std::fabs(geometry::wrap_angle(pr->heading_rad - heading_rad));
    if (dh > o.lane_match_max_heading_rad) continue;
    const auto& cl = index.lane(i).centerline;
    Vec2 d0, d1;
    if (!index.end_direction(i, true, &d0) || !index.end_direction(i, false, &d1)) continue;
    if (dot(p - cl.front(), d0) < -kLaneEndOvershootM) continue;
    if (dot(p - cl.back(), d1) > kLaneEndOvershootM) continue;
    const bool j = junction ? (*junction)[static_cast<size_t>(i)] : junction_flagged(index.lane(i));
    const double score = pr->distance_m + kHeadingMatchWeight * dh + (j ? kJunctionMatchPenaltyM : 0.0);
    if (score < best_score || (score == best_score && i < best.lane)) {
      best_score = score;
      best.lane = i;
      best_foot = *pr;
    }
  }
  if (with_arc && best.lane >= 0) best.arc_m = index.arc_of(best.lane, best_foot, p);  // the winner's only
  return best;
}

double lane_offset(const LaneIndex& index, int lane, Vec2 p) {
  const auto& cl = index.lane(lane).centerline;
  Vec2 d;
  if (index.end_direction(lane, false, &d) && dot(p - cl.back(), d) > 0) return cross(d, p - cl.back());
  if (index.end_direction(lane, true, &d) && dot(p - cl.front(), d) < 0) return cross(d, p - cl.front());
  const auto pr = index.foot(lane, p, kInf, LaneIndex::kLateral);
  return pr ? pr->lateral_m : 0.0;
}

bool beyond_end(const LaneIndex& index, int lane, Vec2 p) {
  Vec2 d;
  return index.end_direction(lane, false, &d) && dot(p - index.lane(lane).centerline.back(), d) > 0;
}

namespace {

/// A fork whose exits start within this many lane widths of each other (as seen from the agent
/// passing the lane's end) is decided by where the agent goes next.
constexpr double kForkTieLaneWidths = 0.5;
/// How far ahead a fork is decided: the agent's next kForkLookaheadS of valid states.
constexpr double kForkLookaheadS = 2.0;
/// The route's direction is measured on chords of this length around the agent's foot point
/// (polyline noise of real maps stays out of the bend).
constexpr double kBendChordM = 5.0;
constexpr int kMaxJunctionHops = 8;
/// With no lane at its last state, an agent this many lane widths or more from its route lane
/// has left the lanes.
constexpr double kOffLanesLaneWidths = 1.5;
constexpr int kMaxLinkHops = 2;

// Bit for bit the same value (== would also take -0 for +0).
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
inline bool same_bits(Vec2 a, Vec2 b) { return same_bits(a.x, b.x) && same_bits(a.y, b.y); }

struct Track {
  const std::vector<scene::AgentState>& st;
  int32_t first = -1, last = -1;
  [[nodiscard]] Vec2 p(int32_t t) const { return st[static_cast<size_t>(t)].position(); }
  [[nodiscard]] bool valid(int32_t t) const { return st[static_cast<size_t>(t)].valid; }
};

// The exit of `lane` nearest to p (by projection distance; the first of equals), -1 when none.
int nearest_exit(const LaneIndex& index, int lane, Vec2 p) {
  int next = -1;
  double best = kInf;
  for (int64_t id : index.lane(lane).exit_lanes) {
    const int j = index.index_of(id);
    if (j < 0 || index.lane(j).centerline.size() < 2) continue;
    const auto pr = index.foot(j, p, kInf, 0);
    if (pr && pr->distance_m < best) {
      best = pr->distance_m;
      next = j;
    }
  }
  return next;
}

// Mean |offset| of the agent's valid positions at four steps spread over (t, t + horizon] (step
// t when there are none) from the lanes reached from `lane` through nearest exits.
double follow_score(const LaneIndex& index, int lane, const Track& tr, int32_t t, int32_t horizon) {
  double sum = 0.0;
  int n = 0;
  const int32_t end = std::min(tr.last, t + horizon);
  const int32_t stride = std::max<int32_t>(1, horizon / 4);
  std::vector<int32_t> steps;
  for (int32_t u = t + stride; u <= end; u += stride) {
    if (tr.valid(u)) steps.push_back(u);
  }
  if (steps.empty()) steps.push_back(t);
  for (int32_t u : steps) {
    const Vec2 p = tr.p(u);
    for (int hop = 0; hop < kMaxRouteHops && beyond_end(index, lane, p); ++hop) {
      const int next = nearest_exit(index, lane, p);
      if (next < 0) break;
      lane = next;
    }
    sum += std::fabs(lane_offset(index, lane, p));
    ++n;
  }
  return n > 0 ? sum / n : kInf;
}

// The exit the route takes when the agent at step t has passed the end of `lane`: the nearest
// exit, unless others start about as near (a fork of lanes leaving together); then the one whose
// lanes the agent follows best over the lookahead. -1 when the lane has no exit in the map.
int route_exit(const LaneIndex& index, int lane, const Track& tr, int32_t t, const CodeOptions& o, int32_t horizon) {
  const Vec2 p = tr.p(t);
  // The exits' distances (as nearest_exit finds the nearest: the first of equals).
  std::vector<std::pair<int, double>> exits;
  int nearest = -1;
  double best = kInf;
  for (int64_t id : index.lane(lane).exit_lanes) {
    const int j = index.index_of(id);
    if (j < 0 || index.lane(j).centerline.size() < 2) continue;
    const auto pr = index.foot(j, p, kInf, 0);
    if (!pr) continue;
    exits.emplace_back(j, pr->distance_m);
    if (pr->distance_m < best) {
      best = pr->distance_m;
      nearest = j;
    }
  }
  if (nearest < 0) return -1;
  std::vector<int> tied;
  for (const auto& [j, d] : exits) {
    if (d <= best + kForkTieLaneWidths * o.lane_width_m && std::find(tied.begin(), tied.end(), j) == tied.end())
      tied.push_back(j);
  }
  if (tied.size() < 2) return nearest;
  int choice = nearest;
  double best_score = kInf;
  for (int j : tied) {
    const double score = follow_score(index, j, tr, t, horizon);
    if (score < best_score) {
      best_score = score;
      choice = j;
    }
  }
  return choice;
}

// lane_offset(index, lane, p) and the lane's direction (rad) around the foot point of p (a chord
// of kBendChordM; past either end, the end segment's direction), with one projection.
void offset_and_direction(const LaneIndex& index, int lane, Vec2 p, double* off, double* dir) {
  const auto& cl = index.lane(lane).centerline;
  Vec2 d;
  if (index.end_direction(lane, false, &d) && dot(p - cl.back(), d) > 0) {
    *off = cross(d, p - cl.back());
    *dir = std::atan2(d.y, d.x);
    return;
  }
  if (index.end_direction(lane, true, &d) && dot(p - cl.front(), d) < 0) {
    *off = cross(d, p - cl.front());
    *dir = std::atan2(d.y, d.x);
    return;
  }
  const auto pr = index.project(lane, p, LaneIndex::kLateral | LaneIndex::kArc);
  *off = pr ? pr->lateral_m : 0.0;
  *dir = 0.0;
  if (!pr) return;
  const Vec2 c = index.chord_around(lane, pr->arc_length_m, kBendChordM);
  if (c.squared_norm() > 0) {
    *dir = std::atan2(c.y, c.x);
  } else {  // the foot segment's heading, as the projection gives it
    const Vec2 d = cl[static_cast<size_t>(pr->segment) + 1] - cl[static_cast<size_t>(pr->segment)];
    *dir = std::atan2(d.y, d.x);
  }
}

double lane_direction(const LaneIndex& index, int lane, Vec2 p) {
  double off = 0.0, dir = 0.0;
  offset_and_direction(index, lane, p, &off, &dir);
  return dir;
}

bool linked(const LaneIndex& index, int from, int to, int hops) {
  if (from == to) return true;
  if (hops == 0) return false;
  for (int64_t id : index.lane(from).exit_lanes) {
    const int j = index.index_of(id);
    if (j >= 0 && linked(index, j, to, hops - 1)) return true;
  }
  return false;
}

// The junction movement the agent ends on and the direction in which it leaves the junction.
// j_lane: the junction lane it is on; entry: the last non-junction lane of its route (-1: none).
double junction_exit_heading(const LaneIndex& index, int j_lane, int entry, Vec2 p, double heading,
                             const CodeOptions& o, bool* ok) {
  const std::vector<uint8_t>& junction = index.junction_flags();
  int movement = j_lane;
  if (entry >= 0) {
    // The junction lanes reachable from the entry lane, the one that fits the last pose best.
    std::vector<int> frontier = {entry}, seen = {entry};
    double best = kInf;
    for (int hop = 0; hop < kMaxJunctionHops && !frontier.empty(); ++hop) {
      std::vector<int> next;
      for (int i : frontier) {
        for (int64_t id : index.lane(i).exit_lanes) {
          const int j = index.index_of(id);
          if (j < 0 || !junction[static_cast<size_t>(j)] || index.lane(j).centerline.size() < 2) continue;
          if (std::find(seen.begin(), seen.end(), j) != seen.end()) continue;
          seen.push_back(j);
          next.push_back(j);
          const auto pr = index.foot(j, p, o.lane_match_max_distance_m, LaneIndex::kHeading);
          if (!pr) continue;
          const double dh = std::fabs(geometry::wrap_angle(pr->heading_rad - heading));
          if (dh > o.lane_match_max_heading_rad) continue;
          const double score = pr->distance_m + kHeadingMatchWeight * dh;
          if (score < best) {
            best = score;
            movement = j;
          }
        }
      }
      frontier = std::move(next);
    }
  }
  // Along the movement to its last junction lane; the direction of the lane it leads to.
  for (int hop = 0; hop < kMaxJunctionHops; ++hop) {
    int next = -1;
    for (int64_t id : index.lane(movement).exit_lanes) {
      const int j = index.index_of(id);
      if (j >= 0 && junction[static_cast<size_t>(j)] && index.lane(j).centerline.size() >= 2) {
        next = j;
        break;
      }
    }
    if (next < 0) break;
    movement = next;
  }
  Vec2 d;
  for (int64_t id : index.lane(movement).exit_lanes) {
    const int j = index.index_of(id);
    if (j >= 0 && !junction[static_cast<size_t>(j)] && index.end_direction(j, true, &d)) {
      *ok = true;
      return std::atan2(d.y, d.x);
    }
  }
  *ok = index.end_direction(movement, false, &d);
  return *ok ? std::atan2(d.y, d.x) : 0.0;
}

}  // namespace

namespace {

// The point at arc length s of pts (s > 0, and below a[n - 1]: the first n entries of its arc table
// reach past s), as point_at computes it.
Vec2 point_within(const std::vector<Vec2>& pts, const double* a, size_t n, double s) {
  const size_t k = static_cast<size_t>(std::upper_bound(a, a + n, s) - a);  // 1..n-1
  const double seg = a[k] - a[k - 1];
  const double t = seg > 0 ? (s - a[k - 1]) / seg : 0.0;
  return pts[k - 1] + (pts[k] - pts[k - 1]) * t;
}

}  // namespace

Vec2 LaneIndex::point_at(int i, double s) const {
  const auto& pts = lane(i).centerline;
  const auto& a = table_.arc(i);
  if (s <= 0) return pts.front();
  if (s >= a.back()) return pts.back();
  return point_within(pts, a.data(), a.size(), s);
}

Vec2 LaneIndex::chord_around(int i, double arc_m, double chord_m) const {
  const auto& pts = lane(i).centerline;
  // s0 = v clamped to [0, len - chord_m] and s1 = s0 + chord_m: when the lane goes on past s1 (by
  // more than rounding), len - chord_m > v and s1 < len (so neither the clamp's upper end nor
  // min(len, .) decides), and the arc table is summed only as far as the first entry past s1.
  const double v = arc_m - 0.5 * chord_m;
  const double s0 = v < 0.0 ? 0.0 : v;
  const double s1 = s0 + chord_m;
  const double past = s1 * (1 + 1e-9) + 1e-9;
  const size_t n = table_.arc_until(i, past);
  const double* a = table_.arc_prefix(i, n);
  if (n >= 2 && a[n - 1] > past) {
    const Vec2 p0 = s0 <= 0 ? pts.front() : point_within(pts, a, n, s0);
    return point_within(pts, a, n, s1) - p0;
  }
  // The lane ends about s1 or before (the table is complete): with its length.
  const double len = arc_length(i);
  const double t0 = std::clamp(v, 0.0, std::max(0.0, len - chord_m));
  return point_at(i, std::min(len, t0 + chord_m)) - point_at(i, t0);
}

LaneEvidence lane_evidence(const LaneIndex& index, const scene::Agent& a, const CodeOptions& o, double dt_s,
                           bool junction_turn, int32_t first, int32_t last) {
  LaneEvidence ev;
  Track tr{a.states, first, last};
  if (tr.first < 0) return ev;
  const auto& s0 = a.states[static_cast<size_t>(tr.first)];
  const auto& s1 = a.states[static_cast<size_t>(tr.last)];
  const LaneMatch m = match_lane(index, s0.position(), s0.heading_rad, o);
  if (m.lane < 0) {
    ev.off_lanes = true;
    return ev;
  }
  ev.start_lane = m.lane;
  const int32_t gap = std::max<int32_t>(1, o.sample_step(1, dt_s));
  const int32_t horizon = std::max<int32_t>(1, static_cast<int32_t>(std::lround(kForkLookaheadS / dt_s)));
  const double d0 = lane_offset(index, m.lane, s0.position());
  thread_local std::vector<int> visited;  // the route's lanes in order (kept for its capacity)
  visited.assign(1, m.lane);
  int cur = m.lane;
  // beyond_end(index, cur, p), with the route lane's last point and end direction looked up once
  // per lane.
  Vec2 end_point, end_dir;
  bool has_end = false;
  auto enter = [&](int lane) {
    cur = lane;
    has_end = index.end_direction(cur, false, &end_dir);
    end_point = index.lane(cur).centerline.back();
  };
  enter(m.lane);
  // The offset change and the route's direction at the start, middle and end of the last
  // sample interval (one projection each; the last is the final offset).
  const int32_t probe[3] = {std::max(tr.first, tr.last - gap), std::max(tr.first, tr.last - gap / 2), tr.last};
  double held = kInf, dir0 = 0.0, dir_lo = 0.0, dir_hi = 0.0, off_route = 0.0;
  int held_sign = 0, probes = 0;
  bool held_mixed = false;
  int probe_lane = -1;  // the last probe's lane, point and answer
  Vec2 probe_p;
  double probe_off = 0.0, probe_dir = 0.0;
  for (int32_t t = tr.first; t <= tr.last; ++t) {
    const scene::AgentState& st = a.states[static_cast<size_t>(t)];
    if (!st.valid) continue;
    const Vec2 p = st.position();
    if (t > tr.first) {
      for (int hop = 0; hop < kMaxRouteHops && has_end && dot(p - end_point, end_dir) > 0; ++hop) {
        const int next = route_exit(index, cur, tr, t, o, horizon);
        if (next < 0) break;  // the lane ends (or leaves the map): use its extension
        enter(next);
        visited.push_back(cur);
      }
    }
    if (t < probe[0] || (t != probe[0] && t != probe[1] && t != probe[2])) continue;  // probe[0] is the first
    double off = 0.0, dir = 0.0;
    if (probes > 0 && cur == probe_lane && same_bits(p, probe_p)) {  // a standing agent: the same answer
      off = probe_off;
      dir = probe_dir;
    } else {
      offset_and_direction(index, cur, p, &off, &dir);
      probe_lane = cur;
      probe_p = p;
      probe_off = off;
      probe_dir = dir;
    }
    off_route = off;
    off -= d0;
    const int sign = off > 0 ? 1 : (off < 0 ? -1 : 0);
    if (probes == 0) {
      held_sign = sign;
      dir0 = dir;
    }
    ++probes;
    if (sign != held_sign || sign == 0) held_mixed = true;
    held = std::min(held, std::fabs(off));
    const double rel = geometry::wrap_angle(dir - dir0);
    dir_lo = std::min(dir_lo, rel);
    dir_hi = std::max(dir_hi, rel);
  }
  const Vec2 p1 = s1.position();
  ev.route_lane = cur;
  ev.lateral_m = off_route - d0;
  ev.held_m = held_mixed ? 0.0 : held_sign * held;
  ev.bend_rad = dir_hi - dir_lo;
  // The same pose as at the first valid state (a standing agent): the same lane.
  const LaneMatch e = same_bits(p1, s0.position()) && same_bits(s1.heading_rad, s0.heading_rad)
                          ? m
                          : match_lane(index, p1, s1.heading_rad, o);
  ev.end_lane = e.lane;
  if (e.lane < 0) {
    // No lane here: off the lanes when it is also far from its route lane (else a lane of the
    // road that the map lacks or was cropped away, or the extension of a lane leaving the map).
    if (std::fabs(off_route) > kOffLanesLaneWidths * o.lane_width_m) ev.off_lanes = true;
  } else if (e.lane != cur && std::find(visited.begin(), visited.end(), e.lane) == visited.end() &&
             !linked(index, cur, e.lane, kMaxLinkHops) && !linked(index, e.lane, cur, 1)) {
    // Beside the route lane: parallel to it there (not a movement crossing or leaving it), half
    // a lane or more from it, and nearer to the agent.
    const double off_end = lane_offset(index, e.lane, p1);
    const double angle = geometry::wrap_angle(lane_direction(index, e.lane, p1) - lane_direction(index, cur, p1));
    ev.lane_graph_change = std::fabs(angle) < o.lane_change_max_heading_change_rad &&
                           std::fabs(off_end) < std::fabs(off_route) &&
                           std::fabs(off_route - off_end) >= o.lane_change_min_lateral_lane_widths * o.lane_width_m;
  }
  if (junction_turn) {
    const std::vector<uint8_t>& junction = index.junction_flags();
    int j_lane = -1;
    if (junction[static_cast<size_t>(cur)] && !beyond_end(index, cur, p1))
      j_lane = cur;
    else if (e.lane >= 0 && junction[static_cast<size_t>(e.lane)])
      j_lane = e.lane;
    if (j_lane >= 0) {
      int entry = -1;
      for (size_t k = visited.size(); k-- > 0;) {
        if (!junction[static_cast<size_t>(visited[k])]) {
          entry = visited[k];
          break;
        }
      }
      bool ok = false;
      const double h = junction_exit_heading(index, j_lane, entry, p1, s1.heading_rad, o, &ok);
      if (ok) ev.junction_turn_rad = geometry::wrap_angle(h - s0.heading_rad);
    }
  }
  return ev;
}

}  // namespace itraj::codes::detail
