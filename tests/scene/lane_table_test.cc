// scene::LaneTable: the per-lane tables of a map that Psi's lane index and the baseline's lane
// graph share (ids, lane and chunk boxes, arc lengths, segment headings).
#include "interacttraj/scene/lane_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "interacttraj/geometry/measured_polyline.h"
#include "interacttraj/geometry/polyline.h"

namespace itraj::scene {
namespace {

using geometry::Bounds;
using geometry::Vec2;

Lane lane(int64_t id, std::vector<Vec2> centerline) {
  Lane l;
  l.id = id;
  l.centerline = std::move(centerline);
  return l;
}

// A zigzag of n + 1 points, one metre apart in x; y = k mod 3 (0, 1, 2, 0, ...).
std::vector<Vec2> zigzag(int n, double x0 = 0.0) {
  std::vector<Vec2> pts;
  for (int k = 0; k <= n; ++k) pts.push_back({x0 + k, static_cast<double>(k % 3)});
  return pts;
}

void expect_box(const Bounds& b, double x0, double y0, double x1, double y1) {
  EXPECT_EQ(b.x0, x0);
  EXPECT_EQ(b.y0, y0);
  EXPECT_EQ(b.x1, x1);
  EXPECT_EQ(b.y1, y1);
}

TEST(LaneTable, IdsGiveTheFirstLaneAndChainRepeats) {
  Map m;
  for (const int64_t id : {7, 3, 7, 9, 7}) m.lanes.push_back(lane(id, {{0, 0}, {1, 0}}));
  const LaneTable t(m);
  EXPECT_EQ(t.size(), 5);
  EXPECT_EQ(&t.map(), &m);
  EXPECT_EQ(&t.lane(3), &m.lanes[3]);
  EXPECT_EQ(t.index_of(7), 0);
  EXPECT_EQ(t.index_of(3), 1);
  EXPECT_EQ(t.index_of(9), 3);
  EXPECT_EQ(t.index_of(4), -1);
  // The lanes sharing id 7, in map order.
  EXPECT_EQ(t.next_with_same_id(0), 2);
  EXPECT_EQ(t.next_with_same_id(2), 4);
  EXPECT_EQ(t.next_with_same_id(4), -1);
  EXPECT_EQ(t.next_with_same_id(1), -1);
  EXPECT_EQ(t.next_with_same_id(3), -1);

  Map unique;
  for (const int64_t id : {1, 2, 3}) unique.lanes.push_back(lane(id, {{0, 0}, {1, 0}}));
  const LaneTable u(unique);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(u.index_of(i + 1), i);
    EXPECT_EQ(u.next_with_same_id(i), -1);
  }
}

TEST(LaneTable, LaneBoxesAndChunksOfSixteenSegments) {
  Map m;
  m.lanes.push_back(lane(1, zigzag(40)));         // 40 segments: chunks of 16, 16 and 8
  m.lanes.push_back(lane(2, {{5, -2}}));          // one point: a box, no chunk
  m.lanes.push_back(lane(3, {}));                 // no point: an empty box, no chunk
  m.lanes.push_back(lane(4, {{3, 4}, {-1, 9}}));  // one segment: one chunk
  m.lanes.push_back(lane(5, zigzag(16, 100)));    // exactly 16 segments: one chunk
  const LaneTable t(m);
  ASSERT_EQ(LaneTable::kChunkSegments, 16);
  EXPECT_EQ(t.chunk_begin(0), 0);
  EXPECT_EQ(t.chunk_begin(1), 3);
  EXPECT_EQ(t.chunk_begin(2), 3);
  EXPECT_EQ(t.chunk_begin(3), 3);
  EXPECT_EQ(t.chunk_begin(4), 4);
  EXPECT_EQ(t.chunk_begin(5), 5);
  // Chunk c covers points 16c .. 16c + 16: x in [0, 16], [16, 32], [32, 40].
  expect_box(t.chunk_box(0), 0, 0, 16, 2);
  expect_box(t.chunk_box(1), 16, 0, 32, 2);
  expect_box(t.chunk_box(2), 32, 0, 40, 2);
  expect_box(t.chunk_box(3), -1, 4, 3, 9);
  expect_box(t.chunk_box(4), 100, 0, 116, 2);
  expect_box(t.box(0), 0, 0, 40, 2);
  expect_box(t.box(1), 5, -2, 5, -2);
  EXPECT_TRUE(t.box(2).empty());
  expect_box(t.box(3), -1, 4, 3, 9);
  // Every lane's box is the one of all its points.
  for (int i = 0; i < t.size(); ++i) {
    Bounds all;
    for (const Vec2& p : m.lanes[static_cast<size_t>(i)].centerline) all.add(p);
    expect_box(t.box(i), all.x0, all.y0, all.x1, all.y1);
  }
}

TEST(LaneTable, ArcsAndHeadingsAreTheGeometryTables) {
  Map m;
  m.lanes.push_back(lane(1, {{0, 0}, {0.1, 0.3}, {2.7, 1.9}, {2.7, 1.9}, {-4.2, 8.05}}));
  m.lanes.push_back(lane(2, {{5, -2}}));
  m.lanes.push_back(lane(3, {}));
  const LaneTable t(m);
  const auto& c = m.lanes[0].centerline;
  EXPECT_EQ(t.arc(0), geometry::arc_lengths(c));
  EXPECT_EQ(t.length(0), geometry::polyline_length(c));
  EXPECT_EQ(t.segment_headings(0), geometry::segment_headings(c));
  EXPECT_EQ(t.arc(1), std::vector<double>{0.0});
  EXPECT_EQ(t.length(1), 0.0);
  EXPECT_TRUE(t.segment_headings(1).empty());
  EXPECT_TRUE(t.arc(2).empty());
  EXPECT_EQ(t.length(2), 0.0);
  // measured() reads the same tables: its projection is the one of a MeasuredPolyline built on
  // them, and its length the table's.
  const std::vector<double> arc = geometry::arc_lengths(c), heading = geometry::segment_headings(c);
  const geometry::MeasuredPolyline own(c, arc, heading);
  for (const Vec2 p : {Vec2{1, 1}, Vec2{-3, 9}, Vec2{2.7, 1.9}, Vec2{-10, -10}}) {
    const auto a = t.measured(0).project(p), b = own.project(p);
    EXPECT_EQ(a.segment, b.segment);
    EXPECT_EQ(a.distance_m, b.distance_m);
    EXPECT_EQ(a.arc_length_m, b.arc_length_m);
    EXPECT_EQ(a.heading_rad, b.heading_rad);
    EXPECT_EQ(t.measured(0).pose_at(a.arc_length_m).point, own.pose_at(a.arc_length_m).point);
  }
  EXPECT_EQ(t.measured(0).length(), t.length(0));
}

TEST(LaneTable, TablesComputedLaterLeaveEarlierOnesInPlace) {
  Map m;
  for (int k = 0; k < 4; ++k) m.lanes.push_back(lane(k, zigzag(5 + k, 10.0 * k)));
  const LaneTable t(m);
  const std::vector<double>* a0 = &t.arc(0);
  const std::vector<double> copy = *a0;
  const std::vector<double>* h2 = &t.segment_headings(2);
  for (int i = 3; i >= 0; --i) {
    (void)t.arc(i);
    (void)t.segment_headings(i);
  }
  EXPECT_EQ(&t.arc(0), a0);
  EXPECT_EQ(*a0, copy);
  EXPECT_EQ(&t.segment_headings(2), h2);
  EXPECT_EQ(t.arc(3).size(), 9u);
  EXPECT_EQ(t.segment_headings(3).size(), 8u);
}

}  // namespace
}  // namespace itraj::scene
