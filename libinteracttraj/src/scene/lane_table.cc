#include "interacttraj/scene/lane_table.h"

#include <algorithm>

#include "interacttraj/geometry/polyline.h"

namespace itraj::scene {

LaneTable::LaneTable(const Map& map) : map_(&map) {
  const size_t n = map.lanes.size();
  by_id_.reserve(n);
  bool repeated = false;
  for (size_t i = 0; i < n; ++i) repeated |= !by_id_.emplace(map.lanes[i].id, static_cast<int>(i)).second;
  if (repeated) {
    next_same_id_.assign(n, -1);
    std::unordered_map<int64_t, int> last;
    for (size_t i = 0; i < n; ++i) {
      const auto [it, first] = last.emplace(map.lanes[i].id, static_cast<int>(i));
      if (!first) {
        next_same_id_[static_cast<size_t>(it->second)] = static_cast<int>(i);
        it->second = static_cast<int>(i);
      }
    }
  }
  // The chunk boxes, and each lane's box as their union (the same box as adding every point:
  // min and max are exact).
  boxes_.resize(n);
  chunk_begin_.assign(n + 1, 0);
  size_t points = 0;
  for (const Lane& l : map.lanes) points += l.centerline.size();
  chunk_boxes_.reserve(points / kChunkSegments + n);
  for (size_t i = 0; i < n; ++i) {
    chunk_begin_[i] = static_cast<int>(chunk_boxes_.size());
    const auto& cl = map.lanes[i].centerline;
    geometry::Bounds lane_box;
    for (size_t k0 = 0; k0 + 1 < cl.size(); k0 += kChunkSegments) {
      geometry::Bounds b;
      const size_t k1 = std::min(cl.size() - 1, k0 + kChunkSegments);
      for (size_t k = k0; k <= k1; ++k) b.add(cl[k]);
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
  const auto it = by_id_.find(id);
  return it == by_id_.end() ? -1 : it->second;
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
