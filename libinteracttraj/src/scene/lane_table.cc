#include "interacttraj/scene/lane_table.h"

#include <algorithm>
#include <limits>

#include "interacttraj/geometry/polyline.h"

namespace itraj::scene {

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
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    chunk_begin_[i] = static_cast<int>(chunk_boxes_.size());
    const auto& cl = map.lanes[i].centerline;
    geometry::Bounds lane_box;
    for (size_t k0 = 0; k0 + 1 < cl.size(); k0 += kChunkSegments) {
      // Bounds::add of points k0 .. k1, on locals.
      double x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
      const size_t k1 = std::min(cl.size() - 1, k0 + kChunkSegments);
      for (size_t k = k0; k <= k1; ++k) {
        const double x = cl[k].x, y = cl[k].y;
        x0 = std::min(x0, x);
        y0 = std::min(y0, y);
        x1 = std::max(x1, x);
        y1 = std::max(y1, y);
      }
      const geometry::Bounds b{x0, y0, x1, y1};
      chunk_boxes_.push_back(b);
      lane_box.add(b);
    }
    if (cl.size() == 1) lane_box.add(cl[0]);
    boxes_[i] = lane_box;
  }
  chunk_begin_[n] = static_cast<int>(chunk_boxes_.size());
  known_.assign(n, 0);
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

void LaneTable::fill_arc(int i) const {
  const size_t k = static_cast<size_t>(i);
  arcs_[k] = geometry::arc_lengths(lane(i).centerline);
  known_[k] |= kArc;
}

void LaneTable::fill_headings(int i) const {
  const size_t k = static_cast<size_t>(i);
  if (headings_.empty()) headings_.resize(map_->lanes.size());  // only for readers that ask
  headings_[k] = geometry::segment_headings(lane(i).centerline);
  known_[k] |= kHeadings;
}

}  // namespace itraj::scene
