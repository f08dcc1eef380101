// geometry::MeasuredPolyline and its tables (segment_headings, end_heading; the projection and
// poses the baseline reads its lanes with), geometry::arc_lengths (the one arc-length table, of
// scene::LaneTable) and geometry::Bounds (the lane boxes of scene::LaneTable).
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <vector>

#include "interacttraj/geometry/bounds.h"
#include "interacttraj/geometry/measured_polyline.h"
#include "interacttraj/geometry/polyline.h"

namespace itraj::geometry {
namespace {

const std::vector<Vec2> kL{{0, 0}, {10, 0}, {10, 5}, {10, 5}, {10, 10}};  // a repeated point

TEST(MeasuredPolyline, TablesHeadingsAndEndHeadings) {
  const std::vector<double> arc = arc_lengths(kL), heading = segment_headings(kL);
  ASSERT_EQ(arc.size(), 5u);
  EXPECT_EQ(arc[0], 0.0);
  EXPECT_EQ(arc[1], 10.0);
  EXPECT_EQ(arc[2], 15.0);
  EXPECT_EQ(arc[3], 15.0);
  EXPECT_EQ(arc[4], 20.0);
  EXPECT_EQ(MeasuredPolyline(kL, arc, heading).length(), polyline_length(kL));
  ASSERT_EQ(heading.size(), 4u);
  EXPECT_EQ(heading[0], 0.0);
  EXPECT_DOUBLE_EQ(heading[1], kPi / 2);
  EXPECT_EQ(heading[2], 0.0);  // atan2(0, 0) of the repeated point
  EXPECT_EQ(end_heading(kL, true), 0.0);
  EXPECT_DOUBLE_EQ(end_heading(kL, false), kPi / 2);
}

TEST(MeasuredPolyline, EndHeadingsSkipSegmentsShorterThanTheMinimum) {
  const std::vector<Vec2> pts{{0, 0}, {1e-7, 0}, {0, 5}, {5, 5}, {5, 5 + 1e-7}};
  EXPECT_DOUBLE_EQ(end_heading(pts, true), std::atan2(5.0, -1e-7));
  EXPECT_EQ(end_heading(pts, false), 0.0);
  // No segment is long enough (or there is none): 0.
  EXPECT_EQ(end_heading({{1, 1}, {1, 1 + 1e-7}}, true), 0.0);
  EXPECT_EQ(end_heading({{1, 1}}, false), 0.0);
  EXPECT_EQ(end_heading({}, true), 0.0);
}

TEST(MeasuredPolyline, ShortPolylines) {
  EXPECT_TRUE(segment_headings({}).empty());
  EXPECT_TRUE(segment_headings({{2, 3}}).empty());
  const std::vector<Vec2> none;
  const std::vector<double> empty;
  EXPECT_EQ(MeasuredPolyline(none, empty, empty).length(), 0.0);
  const std::vector<Vec2> one{{2, 3}};
  const std::vector<double> zero{0.0};
  EXPECT_EQ(MeasuredPolyline(one, zero, empty).length(), 0.0);
}

TEST(MeasuredPolyline, ProjectFindsTheSameFootAsProjectOnto) {
  const std::vector<double> arc = arc_lengths(kL), heading = segment_headings(kL);
  const MeasuredPolyline m(kL, arc, heading);
  for (const Vec2 p : {Vec2{5, 2}, Vec2{12, 7}, Vec2{8, -3}, Vec2{-4, 1}, Vec2{11, 12}, Vec2{10, 5}}) {
    const PolylineProjection a = m.project(p);
    const auto b = project_onto(kL, p);
    ASSERT_TRUE(b.has_value());
    EXPECT_EQ(a.segment, b->segment) << p.x << "," << p.y;
    EXPECT_NEAR(a.distance_m, b->distance_m, 1e-12);
    EXPECT_NEAR(a.arc_length_m, b->arc_length_m, 1e-12);
    EXPECT_NEAR(a.lateral_m, b->lateral_m, 1e-12);
    EXPECT_EQ(a.heading_rad, b->heading_rad);
  }
  // By hand: (5, 2) is 2 m left of the first segment, 5 m along.
  const PolylineProjection p = m.project({5, 2});
  EXPECT_EQ(p.distance_m, 2.0);
  EXPECT_EQ(p.arc_length_m, 5.0);
  EXPECT_EQ(p.lateral_m, 2.0);
  // (12, 7) is right of the northbound leg: lateral < 0.
  EXPECT_EQ(m.project({12, 7}).lateral_m, -2.0);
}

// One arc-length table: arc_lengths, polyline_length and project_onto's arc all sum
// the segment lengths as distance() (hypot) gives them, bit for bit. The polyline is a
// pseudo-random walk whose segments include some where sqrt(dx^2 + dy^2) and hypot(dx, dy)
// differ in the last bit (checked below), so a second convention anywhere would be caught.
TEST(ArcLengths, OneTableForLengthsMeasureAndProjection) {
  std::vector<Vec2> pts{{0.0, 0.0}};
  uint64_t x = 88172645463325252ull;
  auto next = [&x] {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    return static_cast<double>(x >> 11) / 9007199254740992.0;  // [0, 1)
  };
  for (int k = 0; k < 300; ++k) pts.push_back(pts.back() + Vec2{0.1 + 3.0 * next(), -1.5 + 3.0 * next()});
  int conventions_differ = 0;
  for (size_t k = 0; k + 1 < pts.size(); ++k) {
    const Vec2 d = pts[k + 1] - pts[k];
    if (std::sqrt(d.squared_norm()) != std::hypot(d.x, d.y)) ++conventions_differ;
  }
  ASSERT_GT(conventions_differ, 0) << "the walk must contain segments where the two conventions differ";

  const std::vector<double> arc = arc_lengths(pts);
  ASSERT_EQ(arc.size(), pts.size());
  EXPECT_EQ(arc.front(), 0.0);
  EXPECT_EQ(arc.back(), polyline_length(pts));
  EXPECT_EQ(MeasuredPolyline(pts, arc, segment_headings(pts)).length(), arc.back());
  // A point on vertex k projects at t = 1 of segment k - 1 (the first of the two equally near
  // segments): its arc length is the table's entry k.
  for (size_t k = 1; k < pts.size(); ++k) {
    const auto pr = project_onto(pts, pts[k]);
    ASSERT_TRUE(pr.has_value());
    EXPECT_EQ(pr->arc_length_m, arc[k]) << "vertex " << k;
  }
  EXPECT_TRUE(arc_lengths({}).empty());
  EXPECT_EQ(arc_lengths({{4, 2}}), std::vector<double>{0.0});
}

TEST(MeasuredPolyline, PoseAtClampsAndMatchesInterpolateAt) {
  const std::vector<double> arc = arc_lengths(kL), heading = segment_headings(kL);
  const MeasuredPolyline m(kL, arc, heading);
  for (const double s : {-3.0, 0.0, 4.0, 10.0, 12.5, 15.0, 17.0, 20.0, 26.0}) {
    const PolylinePose a = m.pose_at(s), b = interpolate_at(kL, s);
    EXPECT_NEAR(a.point.x, b.point.x, 1e-12) << s;
    EXPECT_NEAR(a.point.y, b.point.y, 1e-12) << s;
  }
  EXPECT_EQ(m.pose_at(12.5).point, Vec2(10, 2.5));
  EXPECT_DOUBLE_EQ(m.pose_at(12.5).heading_rad, kPi / 2);
  EXPECT_EQ(m.pose_at(-3.0).point, Vec2(0, 0));
  EXPECT_EQ(m.pose_at(26.0).point, Vec2(10, 10));
}

TEST(Bounds, DistancesToAPoint) {
  Bounds b;
  EXPECT_TRUE(b.empty());
  b.add(Vec2{0, 0});
  b.add(Vec2{4, 2});
  EXPECT_FALSE(b.empty());
  EXPECT_EQ(b.distance_to({2, 1}), 0.0);  // inside
  EXPECT_EQ(b.distance_to({7, 6}), 5.0);  // off a corner (3, 4)
  EXPECT_EQ(b.squared_distance_to({7, 6}), 25.0);
  EXPECT_EQ(b.distance_to({2, -3}), 3.0);  // below an edge
  EXPECT_EQ(b.farthest_distance_to({0, 0}), std::hypot(4.0, 2.0));
  EXPECT_EQ(b.farthest_distance_to({1, 1}), std::hypot(3.0, 1.0));
  EXPECT_EQ(b.center(), Vec2(2, 1));
  Bounds c;
  c.add(Vec2{5, 0});
  EXPECT_FALSE(b.near(c, 0.5));
  EXPECT_TRUE(b.near(c, 1.0));  // touching counts
  b.add(c);
  EXPECT_EQ(b.x1, 5.0);
}

// distance_to is std::hypot of the two axis gaps bit for bit, also where it skips the call (a
// gap of 0): points level with the box on either axis, inside, on its edges, off its corners, at
// -0, far away and at subnormal gaps.
TEST(Bounds, DistanceIsTheHypotOfTheGaps) {
  const Bounds b{-0.0, -2.5, 3.0, 1e-310};
  std::vector<double> xs = {-1e300, -7.25, -1e-310, -0.0, 0.0, 1.5, 3.0, 3.0 + 1e-12, 9.0, 1e300};
  std::vector<double> ys = {-1e300, -6.0, -2.5, -2.5 - 1e-300, -1.0, 0.0, 1e-310, 2e-310, 4.0, 1e300};
  int skipped = 0;
  for (const double x : xs) {
    for (const double y : ys) {
      const Vec2 p{x, y};
      const double dx = std::max({b.x0 - p.x, 0.0, p.x - b.x1}), dy = std::max({b.y0 - p.y, 0.0, p.y - b.y1});
      const double want = std::hypot(dx, dy), got = b.distance_to(p);
      EXPECT_EQ(std::signbit(got), std::signbit(want)) << x << ", " << y;
      EXPECT_EQ(got, want) << x << ", " << y;
      skipped += dx == 0 || dy == 0;
    }
  }
  EXPECT_GT(skipped, 20);  // the shortcut was taken
}

}  // namespace
}  // namespace itraj::geometry
