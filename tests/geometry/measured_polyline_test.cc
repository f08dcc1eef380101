// geometry::measure / MeasuredPolyline (the baseline's lane tables), geometry::arc_lengths (the one
// arc-length table, also the codes' lane index's) and geometry::Bounds (the lane boxes of the
// baseline and of the codes' lane index).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "interacttraj/geometry/bounds.h"
#include "interacttraj/geometry/measured_polyline.h"
#include "interacttraj/geometry/polyline.h"

namespace itraj::geometry {
namespace {

const std::vector<Vec2> kL{{0, 0}, {10, 0}, {10, 5}, {10, 5}, {10, 10}};  // a repeated point

TEST(MeasurePolyline, ArcsHeadingsBoundsAndEndHeadings) {
  const MeasuredPolyline m = measure(kL);
  ASSERT_EQ(m.arc.size(), 5u);
  EXPECT_EQ(m.arc[0], 0.0);
  EXPECT_EQ(m.arc[1], 10.0);
  EXPECT_EQ(m.arc[2], 15.0);
  EXPECT_EQ(m.arc[3], 15.0);
  EXPECT_EQ(m.arc[4], 20.0);
  EXPECT_EQ(m.length(), polyline_length(kL));
  ASSERT_EQ(m.segment_heading.size(), 4u);
  EXPECT_EQ(m.segment_heading[0], 0.0);
  EXPECT_DOUBLE_EQ(m.segment_heading[1], kPi / 2);
  EXPECT_EQ(m.segment_heading[2], 0.0);  // atan2(0, 0) of the repeated point
  EXPECT_EQ(m.start_heading_rad, 0.0);
  EXPECT_DOUBLE_EQ(m.end_heading_rad, kPi / 2);
  EXPECT_EQ(m.bounds.x0, 0.0);
  EXPECT_EQ(m.bounds.y0, 0.0);
  EXPECT_EQ(m.bounds.x1, 10.0);
  EXPECT_EQ(m.bounds.y1, 10.0);
}

TEST(MeasurePolyline, EndHeadingsSkipSegmentsShorterThanTheMinimum) {
  const MeasuredPolyline m = measure({{0, 0}, {1e-7, 0}, {0, 5}, {5, 5}, {5, 5 + 1e-7}});
  EXPECT_DOUBLE_EQ(m.start_heading_rad, std::atan2(5.0, -1e-7));
  EXPECT_EQ(m.end_heading_rad, 0.0);
}

TEST(MeasurePolyline, ShortPolylines) {
  EXPECT_TRUE(measure({}).arc.empty());
  EXPECT_TRUE(measure({}).bounds.empty());
  EXPECT_EQ(measure({}).length(), 0.0);
  const MeasuredPolyline one = measure({{2, 3}});
  EXPECT_EQ(one.arc.size(), 1u);
  EXPECT_TRUE(one.segment_heading.empty());
  EXPECT_FALSE(one.bounds.empty());
}

TEST(MeasuredPolyline, ProjectFindsTheSameFootAsProjectOnto) {
  const MeasuredPolyline m = measure(kL);
  for (const Vec2 p : {Vec2{5, 2}, Vec2{12, 7}, Vec2{8, -3}, Vec2{-4, 1}, Vec2{11, 12}, Vec2{10, 5}}) {
    const PolylineProjection a = m.project(kL, p);
    const auto b = project_onto(kL, p);
    ASSERT_TRUE(b.has_value());
    EXPECT_EQ(a.segment, b->segment) << p.x << "," << p.y;
    EXPECT_NEAR(a.distance_m, b->distance_m, 1e-12);
    EXPECT_NEAR(a.arc_length_m, b->arc_length_m, 1e-12);
    EXPECT_NEAR(a.lateral_m, b->lateral_m, 1e-12);
    EXPECT_EQ(a.heading_rad, b->heading_rad);
  }
  // By hand: (5, 2) is 2 m left of the first segment, 5 m along.
  const PolylineProjection p = m.project(kL, {5, 2});
  EXPECT_EQ(p.distance_m, 2.0);
  EXPECT_EQ(p.arc_length_m, 5.0);
  EXPECT_EQ(p.lateral_m, 2.0);
  // (12, 7) is right of the northbound leg: lateral < 0.
  EXPECT_EQ(m.project(kL, {12, 7}).lateral_m, -2.0);
}

// One arc-length table: arc_lengths, polyline_length, measure() and project_onto's arc all sum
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
  EXPECT_EQ(measure(pts).arc, arc);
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
  const MeasuredPolyline m = measure(kL);
  for (const double s : {-3.0, 0.0, 4.0, 10.0, 12.5, 15.0, 17.0, 20.0, 26.0}) {
    const PolylinePose a = m.pose_at(kL, s), b = interpolate_at(kL, s);
    EXPECT_NEAR(a.point.x, b.point.x, 1e-12) << s;
    EXPECT_NEAR(a.point.y, b.point.y, 1e-12) << s;
  }
  EXPECT_EQ(m.pose_at(kL, 12.5).point, Vec2(10, 2.5));
  EXPECT_DOUBLE_EQ(m.pose_at(kL, 12.5).heading_rad, kPi / 2);
  EXPECT_EQ(m.pose_at(kL, -3.0).point, Vec2(0, 0));
  EXPECT_EQ(m.pose_at(kL, 26.0).point, Vec2(10, 10));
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

}  // namespace
}  // namespace itraj::geometry
