// Lane matching and lane-relative offsets shared by the map code and the trajectory types, and
// the spatial index they search (docs/codes.md, "Lane search"). Internal (not installed).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/extractor.h"
#include "interacttraj/geometry/bounds.h"
#include "interacttraj/geometry/polyline.h"
#include "interacttraj/scene/lane_table.h"
#include "interacttraj/scene/scene.h"

namespace itraj::codes::detail {

/// Flagged by the source as inside a junction (WOMD interpolating, SUMO/nuPlan internal).
[[nodiscard]] inline bool junction_flagged(const scene::Lane& l) { return l.interpolating || l.is_junction_internal; }

/// Points stored elsewhere (a coarse polyline of a LaneIndex), read like a const vector.
struct PointSpan {
  const geometry::Vec2* first = nullptr;
  size_t n = 0;
  [[nodiscard]] size_t size() const { return n; }
  [[nodiscard]] bool empty() const { return n == 0; }
  [[nodiscard]] const geometry::Vec2& operator[](size_t k) const { return first[k]; }
  [[nodiscard]] const geometry::Vec2* begin() const { return first; }
  [[nodiscard]] const geometry::Vec2* end() const { return first + n; }
};

/// The lanes of one map and everything Psi asks of them, built once per scene (the map must
/// outlive it). The per-lane tables (ids, lane and chunk boxes, arc lengths) are a
/// scene::LaneTable's, shared with the baseline's lane graph; what only Psi asks for (end
/// directions, coarse polylines, the junction flags, the grid) is kept here. Arc tables, end
/// directions, coarse polylines, the junction flags and the grid are computed on first use, so a
/// caller that needs one lane pays for one lane.
///
/// With LaneSearch::kIndexed, lookups go through a uniform grid of lanes (cells of
/// kGridCellM, each listing the lanes whose bounding box overlaps it) and the table's per-lane
/// chunks of kChunkSegments segments with their bounding boxes; with kScan, every lane and every
/// segment is examined, as before the index. Every lookup returns the same value, bit for bit, in
/// both modes (tests/codes/lane_index_test.cc).
class LaneIndex {
 public:
  static constexpr int kChunkSegments = scene::LaneTable::kChunkSegments;
  static constexpr double kGridCellM = 12.0;

  explicit LaneIndex(const scene::Map& map, LaneSearch search = LaneSearch::kIndexed);
  LaneIndex(const LaneIndex&) = delete;
  LaneIndex& operator=(const LaneIndex&) = delete;

  [[nodiscard]] const scene::Map& map() const { return table_.map(); }
  [[nodiscard]] LaneSearch search() const { return search_; }
  [[nodiscard]] const scene::Lane& lane(int i) const { return table_.lane(i); }
  [[nodiscard]] int size() const { return table_.size(); }
  /// Is every lane's every centreline point finite?
  [[nodiscard]] bool all_finite() const { return table_.all_finite(); }
  /// -1 when the id is not in the map (the first lane with the id otherwise).
  [[nodiscard]] int index_of(int64_t id) const { return table_.index_of(id); }
  /// geometry::polyline_length of lane i (the last entry of its arc table).
  [[nodiscard]] double length(int i) const { return table_.length(i); }
  /// The bounding box of lane i's centreline.
  [[nodiscard]] const geometry::Bounds& box(int i) const { return table_.box(i); }
  /// Distance from p to lane i's bounding box (a lower bound of the distance to the lane).
  [[nodiscard]] double box_distance(int i, geometry::Vec2 p) const { return box(i).distance_to(p); }

  /// Lanes with at least two points whose bounding box is within r of p (box_distance <= r),
  /// ascending, each as (its box's squared distance from p, Bounds::squared_distance_to; lane): the
  /// same list in both modes.
  void lanes_near(geometry::Vec2 p, double r, std::vector<std::pair<double, int>>* out) const;

  /// The fields of a projection besides its distance and segment, for project() and foot().
  enum Fields : unsigned { kLateral = 1u, kHeading = 2u, kArc = 4u };
  /// geometry::project_onto(lane(i).centerline, p), the same value bit for bit; the fields not in
  /// `fields` are NaN (and are not computed).
  [[nodiscard]] std::optional<geometry::PolylineProjection> project(int i, geometry::Vec2 p,
                                                                    unsigned fields = kLateral | kHeading | kArc) const;
  /// project(i, p) when its distance_m <= r; nullopt otherwise (and for fewer than 2 points).
  [[nodiscard]] std::optional<geometry::PolylineProjection> project_within(int i, geometry::Vec2 p, double r) const;
  /// project_within(i, p, r) with only the distance, the segment and the fields asked for (kLateral
  /// and/or kHeading); the others are NaN (the lane's arc table is not built for it, no atan2 or
  /// segment length is computed for a field not asked for). The same values as project_within.
  [[nodiscard]] std::optional<geometry::PolylineProjection> foot(int i, geometry::Vec2 p,
                                                                 double r = std::numeric_limits<double>::infinity(),
                                                                 unsigned fields = kLateral | kHeading) const;
  /// The arc_length_m that project(i, p) gives, for a foot(i, p, r) of the same point.
  [[nodiscard]] double arc_of(int i, const geometry::PolylineProjection& foot, geometry::Vec2 p) const;
  /// detail::end_direction of lane i's centreline (cached).
  bool end_direction(int i, bool front, geometry::Vec2* dir) const {
    const size_t k = static_cast<size_t>(i);
    if (!ends_known_[k]) fill_ends(i);
    if (!(ends_ok_[k] & (front ? 1 : 2))) return false;
    *dir = front ? front_dir_[k] : back_dir_[k];
    return true;
  }
  /// length(i), from the arc table (lane i needs >= 1 point).
  [[nodiscard]] double arc_length(int i) const { return table_.arc(i).back(); }
  /// The centreline point at arc length s (clamped to the lane); lane i needs >= 2 points.
  [[nodiscard]] geometry::Vec2 point_at(int i, double s) const;
  /// point_at(i, min(len, s0 + chord_m)) - point_at(i, s0) for s0 = arc_m - chord_m / 2 clamped to
  /// [0, max(0, len - chord_m)] (len = length(i), metres), the same vector bit for bit; the arc
  /// table is summed only as far as the chord reaches when the lane goes on past it.
  [[nodiscard]] geometry::Vec2 chord_around(int i, double arc_m, double chord_m) const;

  /// Calls f(k) for every segment k (in order) of lane i that may cross the line through `origin`
  /// perpendicular to the unit vector u at a point within `reach` of `origin`: every segment
  /// with kScan; with kIndexed, those of the chunks whose box straddles the line and comes within
  /// reach (the others have both ends strictly on one side, or are farther than reach).
  template <typename F>
  void for_segments_crossing(int i, geometry::Vec2 origin, geometry::Vec2 u, double reach, F&& f) const;

  /// Junction lanes (docs/codes.md, "Map code algorithm", step 0): flagged by the source, or
  /// crossing another lane's centreline at 20..160 degrees. Per lane.
  [[nodiscard]] const std::vector<uint8_t>& junction_flags() const;  // 1 for a junction lane
  [[nodiscard]] bool junction(int i) const { return junction_flags()[static_cast<size_t>(i)]; }
  /// The lane pairs found crossing (each pair once per grid cell it was found in).
  [[nodiscard]] const std::vector<std::pair<int, int>>& crossing_pairs() const;
  /// Lane i's centreline with interior points dropped to >= 3 m spacing (ends kept).
  [[nodiscard]] PointSpan coarse(int i) const;

 private:
  void build_grid() const;
  void fill_ends(int i) const;  // both end directions of lane i
  void find_junction_lanes() const;
  struct Nearest {
    int segment = -1;  ///< -1: none within r
    double distance = std::numeric_limits<double>::infinity();
  };
  [[nodiscard]] Nearest nearest(int i, geometry::Vec2 p, double r) const;
  [[nodiscard]] Nearest search_nearest(int i, geometry::Vec2 p, double r) const;
  [[nodiscard]] std::optional<geometry::PolylineProjection> projection(int i, geometry::Vec2 p, double r,
                                                                       unsigned fields) const;

  scene::LaneTable table_;  // ids, lane and chunk boxes, arc tables
  LaneSearch search_;
  // Lazily computed.
  mutable std::vector<int8_t> ends_known_;
  mutable std::vector<int8_t> ends_ok_;  // bit 0: front, bit 1: back
  mutable std::vector<geometry::Vec2> front_dir_, back_dir_;
  // kIndexed: each lane's last nearest() query (the point's bits, r) and its answer. Found within
  // r, it is the nearest segment for any r (within r or not); none within r, none for a smaller r.
  struct Memo {
    uint64_t px = 0, py = 0;
    double r = -1.0;  // < 0: no query yet
    Nearest answer;
  };
  mutable std::vector<Memo> memo_;
  mutable bool grid_built_ = false;
  mutable double grid_x0_ = 0.0, grid_y0_ = 0.0, grid_cell_ = kGridCellM;
  mutable int grid_nx_ = 0, grid_ny_ = 0;
  mutable std::vector<int> cell_begin_;  // CSR: lanes of cell c are cell_lanes_[cell_begin_[c] ..]
  mutable std::vector<int> cell_lanes_;
  mutable std::vector<int> stamp_;  // per lane: the query that last listed it
  mutable int query_ = 0;
  mutable bool junctions_built_ = false;
  mutable std::vector<uint8_t> junction_;
  mutable std::vector<std::pair<int, int>> crossing_pairs_;
  mutable bool coarse_built_ = false;
  mutable std::vector<geometry::Vec2> coarse_;  // every lane's coarse points, lane after lane
  mutable std::vector<size_t> coarse_begin_;    // [lanes + 1]: lane i's are [coarse_begin_[i], ..[i + 1])
};

template <typename F>
void LaneIndex::for_segments_crossing(int i, geometry::Vec2 origin, geometry::Vec2 u, double reach, F&& f) const {
  const auto& cl = lane(i).centerline;
  const int nseg = static_cast<int>(cl.size()) - 1;
  if (nseg < 1) return;
  if (search_ == LaneSearch::kScan) {
    for (int k = 0; k < nseg; ++k) f(k);
    return;
  }
  constexpr double kSlack = 1e-6;
  const int c0 = table_.chunk_begin(i), c1 = table_.chunk_begin(i + 1);
  for (int c = c0; c < c1; ++c) {
    const geometry::Bounds& b = table_.chunk_box(c);
    // Signed distances of the box corners from the line: a segment of the chunk can only cross
    // it when they are not all strictly on one side.
    const double ax = (b.x0 - origin.x) * u.x, bx = (b.x1 - origin.x) * u.x;
    const double ay = (b.y0 - origin.y) * u.y, by = (b.y1 - origin.y) * u.y;
    const double lo = std::min(ax, bx) + std::min(ay, by), hi = std::max(ax, bx) + std::max(ay, by);
    if (lo > kSlack || hi < -kSlack) continue;
    if (b.distance_to(origin) > reach + kSlack) continue;
    const int k0 = (c - c0) * kChunkSegments;
    const int k1 = std::min(nseg, k0 + kChunkSegments);
    for (int k = k0; k < k1; ++k) f(k);
  }
}

struct LaneMatch {
  int lane = -1;       ///< index into map.lanes, -1 when none fits
  double arc_m = 0.0;  ///< arc length of the foot point (match_lane with_arc; else 0)
};

/// The lane a vehicle at (p, heading) is on: the centreline nearest to p within
/// options.lane_match_max_distance_m whose direction there is within
/// options.lane_match_max_heading_rad of heading, p not more than 0.5 m beyond either end; score =
/// distance + 2 m/rad * heading mismatch + 0.5 m for junction lanes (`junction`, per lane;
/// nullptr: the source's flags). Ties: the lower lane index. `with_arc`: also the foot's arc length
/// (builds the lane's arc table).
[[nodiscard]] LaneMatch match_lane(const LaneIndex& index, geometry::Vec2 p, double heading_rad,
                                   const CodeOptions& options, const std::vector<uint8_t>* junction = nullptr,
                                   bool with_arc = false);

/// Signed perpendicular offset of p from lane i (> 0 to the left of its direction); beyond either
/// end, from the straight extension of the end segment.
[[nodiscard]] double lane_offset(const LaneIndex& index, int lane, geometry::Vec2 p);

/// Is p past the end of lane i (beyond the perpendicular through its last point)?
[[nodiscard]] bool beyond_end(const LaneIndex& index, int lane, geometry::Vec2 p);

/// What the lanes say about one agent's track (docs/codes.md, "Trajectory types"). Lane indices
/// into map.lanes, -1 for none.
struct LaneEvidence {
  /// The route: the lane matched to the first valid state, followed through exit links as the
  /// agent passes lane ends (at a fork of exits that start together, the one it follows over the
  /// next kForkLookaheadS; otherwise the nearest), past a lane without exits its extension.
  int start_lane = -1;
  int route_lane = -1;  ///< the route's lane at the last valid state
  int end_lane = -1;    ///< the lane matched to the last valid state on its own
  /// Offset of the last valid position from the route lane minus the starting offset (> 0 left);
  /// NaN without a start lane.
  double lateral_m = std::numeric_limits<double>::quiet_NaN();
  /// The same offset change at the start, middle and end of the last sample interval: their
  /// smallest magnitude with their common sign, 0 when the sign changes; NaN without a start lane.
  double held_m = std::numeric_limits<double>::quiet_NaN();
  /// max - min of the route's direction (5 m chords) at the start, middle and end of the last
  /// sample interval; NaN without a start lane.
  double bend_rad = std::numeric_limits<double>::quiet_NaN();
  /// No lane at the first valid state, or none at the last while that state is more than 1.5
  /// lane widths from its route lane (measured on its extension past a lane's end).
  bool off_lanes = false;
  /// The end lane is another lane beside the route lane (see docs/codes.md).
  bool lane_graph_change = false;
  /// Ends on a junction lane: the turn from the first valid heading to the direction in which the
  /// junction movement it is on leaves the junction (> 0 left); NaN otherwise or when not asked.
  double junction_turn_rad = std::numeric_limits<double>::quiet_NaN();
};

/// The lane evidence of an agent's valid states (none valid: everything empty) on a grid of dt_s;
/// first and last: its first and last valid steps (-1 when it has none).
/// `junction_turn`: also look for a junction movement (reads the index's junction flags).
[[nodiscard]] LaneEvidence lane_evidence(const LaneIndex& index, const scene::Agent& agent, const CodeOptions& options,
                                         double dt_s, bool junction_turn, int32_t first, int32_t last);

/// The map code with a prepared index (extract_codes_detailed shares one with the features).
/// The window must have its ego at the origin heading +x at step 0 (not checked here).
[[nodiscard]] MapCode map_code(const CodeOptions& options, const LaneIndex& index, MapAnalysis* analysis);

/// Unit direction of the first (front) or last non-degenerate segment of a polyline; false when
/// every segment is shorter than 1e-9 m.
bool end_direction(const std::vector<geometry::Vec2>& pts, bool front, geometry::Vec2* dir);

}  // namespace itraj::codes::detail
