#include "interacttraj/scene/lane_table.h"

#include <algorithm>
#include <cstddef>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "interacttraj/geometry/polyline.h"

namespace itraj::scene {

namespace {

// The bounds of the points first .. last (inclusive) as Bounds::add gives them (x0 = std::min(x0,
// x), that is x < x0 ? x : x0, and so on), and *z += the sum of their coordinates (NaN or
// infinite when one of them is; a sum of finite ones may overflow too, which the caller clears).
// With SSE2 both coordinates at once: _mm_min_pd(a, b) is a < b ? a : b in each lane and
// _mm_max_pd(a, b) is a > b ? a : b, the same choices.
geometry::Bounds bounds_of(const geometry::Vec2* first, const geometry::Vec2* last, double* z) {
#if defined(__SSE2__)
  static_assert(sizeof(geometry::Vec2) == 2 * sizeof(double) && offsetof(geometry::Vec2, y) == sizeof(double),
                "a Vec2 is loaded as two adjacent doubles");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  __m128d lo = _mm_set1_pd(kInf), hi = _mm_set1_pd(-kInf), zs = _mm_setzero_pd();
  const geometry::Vec2* p = first;
  for (; p < last; p += 2) {                                           // two points per pass, still in order
    const __m128d v = _mm_loadu_pd(&p->x), w = _mm_loadu_pd(&p[1].x);  // (x, y)
    lo = _mm_min_pd(w, _mm_min_pd(v, lo));
    hi = _mm_max_pd(w, _mm_max_pd(v, hi));
    zs = _mm_add_pd(zs, _mm_add_pd(v, w));
  }
  if (p == last) {
    const __m128d v = _mm_loadu_pd(&p->x);
    lo = _mm_min_pd(v, lo);
    hi = _mm_max_pd(v, hi);
    zs = _mm_add_pd(zs, v);
  }
  double l[2], h[2], zz[2];
  _mm_storeu_pd(l, lo);
  _mm_storeu_pd(h, hi);
  _mm_storeu_pd(zz, zs);
  *z += zz[0] + zz[1];
  return {l[0], l[1], h[0], h[1]};
#else
  geometry::Bounds b;
  for (const geometry::Vec2* p = first; p <= last; ++p) {
    b.add(*p);
    *z += p->x + p->y;
  }
  return b;
#endif
}

}  // namespace

LaneTable::LaneTable(const Map& map) : map_(&map) {
  const size_t n = map.lanes.size();
  by_id_.reserve(n);
  for (size_t i = 0; i < n; ++i) by_id_.emplace_back(map.lanes[i].id, static_cast<int>(i));
  std::sort(by_id_.begin(), by_id_.end());
  // The chunk boxes, and each lane's box as their union (the same box as adding every point:
  // min and max are exact).
  boxes_.resize(n);
  chunk_begin_.assign(n + 1, 0);
  size_t points = 0;
  for (const Lane& l : map.lanes) points += l.centerline.size();
  chunk_boxes_.reserve(points / kChunkSegments + n);
  double z = 0.0;  // finite when every coordinate is (see bounds_of)
  for (size_t i = 0; i < n; ++i) {
    chunk_begin_[i] = static_cast<int>(chunk_boxes_.size());
    const auto& cl = map.lanes[i].centerline;
    geometry::Bounds lane_box;
    for (size_t k0 = 0; k0 + 1 < cl.size(); k0 += kChunkSegments) {
      const size_t k1 = std::min(cl.size() - 1, k0 + kChunkSegments);
      const geometry::Bounds b = bounds_of(&cl[k0], &cl[k1], &z);
      chunk_boxes_.push_back(b);
      lane_box.add(b);
    }
    if (cl.size() == 1) {
      lane_box.add(cl[0]);
      z += cl[0].x + cl[0].y;
    }
    boxes_[i] = lane_box;
  }
  chunk_begin_[n] = static_cast<int>(chunk_boxes_.size());
  // z - z is 0 exactly when z is finite; otherwise a point is not, or a sum overflowed.
  all_finite_ = z - z == 0.0 || std::all_of(map.lanes.begin(), map.lanes.end(),
                                            [](const Lane& l) { return geometry::all_finite(l.centerline); });
  known_.assign(n, 0);
  arc_filled_.assign(n, 0);
  arcs_.resize(n);
}

int LaneTable::index_of(int64_t id) const {
  const auto it = std::lower_bound(by_id_.begin(), by_id_.end(), std::pair<int64_t, int>{id, -1});
  return it != by_id_.end() && it->first == id ? it->second : -1;
}

int LaneTable::next_with_same_id(int i) const {
  const std::pair<int64_t, int> key{lane(i).id, i};
  const auto it = std::lower_bound(by_id_.begin(), by_id_.end(), key);
  return it + 1 != by_id_.end() && (it + 1)->first == key.first ? (it + 1)->second : -1;
}

// The entries as geometry::arc_lengths sums them (arc[0] = 0, arc[j] = arc[j - 1] +
// distance(pts[j - 1], pts[j])), continued from where the last call stopped.
void LaneTable::fill_arc(int i, size_t count) const {
  const size_t k = static_cast<size_t>(i);
  const auto& pts = lane(i).centerline;
  std::vector<double>& a = arcs_[k];
  const size_t n = std::min(count, pts.size());
  if (a.size() != pts.size()) a.assign(pts.size(), 0.0);
  size_t j = arc_filled_[k];
  if (j == 0 && n > 0) j = 1;  // arc[0] = 0
  for (; j < n; ++j) a[j] = a[j - 1] + distance(pts[j - 1], pts[j]);
  arc_filled_[k] = std::max(arc_filled_[k], n);
}

size_t LaneTable::arc_until(int i, double s_m) const {
  const size_t k = static_cast<size_t>(i);
  const auto& pts = lane(i).centerline;
  std::vector<double>& a = arcs_[k];
  if (a.size() != pts.size()) a.assign(pts.size(), 0.0);
  size_t j = arc_filled_[k];
  if (j == 0) {
    if (pts.empty()) return 0;
    j = 1;  // arc[0] = 0
  }
  if (!(a[j - 1] > s_m)) {
    for (; j < pts.size(); ++j) {
      a[j] = a[j - 1] + distance(pts[j - 1], pts[j]);
      if (a[j] > s_m) {
        ++j;
        break;
      }
    }
  }
  arc_filled_[k] = j;
  return j;
}

void LaneTable::fill_headings(int i) const {
  const size_t k = static_cast<size_t>(i);
  if (headings_.empty()) headings_.resize(map_->lanes.size());  // only for readers that ask
  headings_[k] = geometry::segment_headings(lane(i).centerline);
  known_[k] |= kHeadings;
}

}  // namespace itraj::scene
