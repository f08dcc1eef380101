// The per-lane tables of one map, written once for every reader that searches lanes many times
// (Psi's lane index in codes, the baseline's lane graph in generate): lanes by id, each lane's
// bounding box and the boxes of its runs of kChunkSegments segments, its arc-length table and
// length, its segment headings. Metres and radians, the map's frame.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "interacttraj/geometry/bounds.h"
#include "interacttraj/geometry/measured_polyline.h"
#include "interacttraj/scene/scene.h"

namespace itraj::scene {

/// The tables of map.lanes, indexed as map.lanes (int i in [0, size())). The map is not copied:
/// it must outlive the table, unchanged.
///
/// The ids and the boxes are computed by the constructor (one pass over the points); a lane's
/// arc-length table and its segment headings on first use, per lane, so that a reader that needs
/// them for a few lanes pays for those only (and the arc table only as far along the lane as it
/// was asked for: arc_prefix, arc_until). References returned stay valid as long as the table.
/// The lazily computed tables are filled in by const calls: one table must not be used by two
/// threads at once (each reader builds its own, per map).
class LaneTable {
 public:
  /// A chunk: segments [kChunkSegments * c, kChunkSegments * (c + 1)) of a lane (the last one
  /// shorter), its box over their end points.
  static constexpr int kChunkSegments = 16;

  explicit LaneTable(const Map& map);
  LaneTable(const LaneTable&) = delete;
  LaneTable& operator=(const LaneTable&) = delete;

  [[nodiscard]] const Map& map() const { return *map_; }
  [[nodiscard]] int size() const { return static_cast<int>(map_->lanes.size()); }
  [[nodiscard]] const Lane& lane(int i) const { return map_->lanes[static_cast<size_t>(i)]; }

  /// The first lane with the id; -1 when no lane has it.
  [[nodiscard]] int index_of(int64_t id) const;
  /// The next lane after i with lane i's id (a map with duplicate ids); -1 when there is none.
  [[nodiscard]] int next_with_same_id(int i) const;

  /// Is every coordinate of every centreline point finite (geometry::all_finite of each lane)?
  [[nodiscard]] bool all_finite() const { return all_finite_; }

  /// The bounding box of lane i's centreline (empty for no points).
  [[nodiscard]] const geometry::Bounds& box(int i) const { return boxes_[static_cast<size_t>(i)]; }
  /// Lane i's chunks are [chunk_begin(i), chunk_begin(i + 1)) (none for fewer than 2 points);
  /// chunk_begin(size()) is the number of chunks of the map.
  [[nodiscard]] int chunk_begin(int i) const { return chunk_begin_[static_cast<size_t>(i)]; }
  /// The box of chunk c (a map-wide chunk number): the end points of its segments.
  [[nodiscard]] const geometry::Bounds& chunk_box(int c) const { return chunk_boxes_[static_cast<size_t>(c)]; }

  /// geometry::arc_lengths of lane i's centreline (computed on first use).
  [[nodiscard]] const std::vector<double>& arc(int i) const {
    const size_t k = static_cast<size_t>(i);
    if (arc_filled_[k] < lane(i).centerline.size()) fill_arc(i, kAll);
    return arcs_[k];
  }
  /// The first `count` entries of arc(i) (count <= the lane's points), the same values bit for
  /// bit; a table is summed along the lane only as far as it has been asked for. The pointer stays
  /// valid as long as the table.
  [[nodiscard]] const double* arc_prefix(int i, size_t count) const {
    const size_t k = static_cast<size_t>(i);
    if (arc_filled_[k] < count) fill_arc(i, count);
    return arcs_[k].data();
  }
  /// The number of entries of arc(i) summed so far, extended until the last of them is > s_m or
  /// the table is complete (then the last may be <= s_m). Its entries are read with arc_prefix.
  [[nodiscard]] size_t arc_until(int i, double s_m) const;
  /// arc(i).back() (== geometry::polyline_length bit for bit); 0 for no points.
  [[nodiscard]] double length(int i) const {
    const std::vector<double>& a = arc(i);
    return a.empty() ? 0.0 : a.back();
  }
  /// geometry::segment_headings of lane i's centreline (computed on first use).
  [[nodiscard]] const std::vector<double>& segment_headings(int i) const {
    const size_t k = static_cast<size_t>(i);
    if (!(known_[k] & kHeadings)) fill_headings(i);
    return headings_[k];
  }
  /// Lane i's centreline with its arc and heading tables, for projections and poses.
  [[nodiscard]] geometry::MeasuredPolyline measured(int i) const {
    return {lane(i).centerline, arc(i), segment_headings(i)};
  }

 private:
  static constexpr uint8_t kHeadings = 2;
  static constexpr size_t kAll = static_cast<size_t>(-1);
  void fill_arc(int i, size_t count) const;  // arc(i)'s first min(count, points) entries
  void fill_headings(int i) const;

  const Map* map_;
  bool all_finite_ = true;
  std::vector<std::pair<int64_t, int>> by_id_;  // [lanes] (id, lane), sorted: an id's lanes in map order
  std::vector<geometry::Bounds> boxes_;         // [lanes]
  std::vector<int> chunk_begin_;                // [lanes + 1] into chunk_boxes_
  std::vector<geometry::Bounds> chunk_boxes_;
  mutable std::vector<uint8_t> known_;      // [lanes] kHeadings once computed
  mutable std::vector<size_t> arc_filled_;  // [lanes] entries of arcs_[i] summed so far
  mutable std::vector<std::vector<double>> arcs_, headings_;
};

}  // namespace itraj::scene
