// geometry::offset_polyline: the one sideways offset of a polyline (SUMO lane borders, drawn
// lane edges).
#include <gtest/gtest.h>

#include <cmath>

#include "interacttraj/geometry/polyline.h"

namespace itraj::geometry {
namespace {

TEST(OffsetPolyline, KeepsCornersParallel) {
  // An L-shaped line offset 1 m to the left: the corner (10,0) moves to (9,1).
  const auto out = offset_polyline({{0, 0}, {10, 0}, {10, 10}}, 1.0);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_NEAR(out[0].x, 0.0, 1e-12);
  EXPECT_NEAR(out[0].y, 1.0, 1e-12);
  EXPECT_NEAR(out[1].x, 9.0, 1e-12);
  EXPECT_NEAR(out[1].y, 1.0, 1e-12);
  EXPECT_NEAR(out[2].x, 9.0, 1e-12);
  EXPECT_NEAR(out[2].y, 10.0, 1e-12);
}

TEST(OffsetPolyline, NegativeOffsetGoesRightAndKeepsTheDistanceOnAStraightLine) {
  const auto out = offset_polyline({{0, 0}, {3, 4}, {6, 8}}, -2.5);
  ASSERT_EQ(out.size(), 3u);
  // Direction (0.6, 0.8); its right normal is (0.8, -0.6).
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(out[i].x, 3.0 * static_cast<double>(i) + 2.0, 1e-12) << i;
    EXPECT_NEAR(out[i].y, 4.0 * static_cast<double>(i) - 1.5, 1e-12) << i;
  }
}

TEST(OffsetPolyline, SharpCornerMitreIsCappedAtTwice) {
  // A 150-degree turn: 1 / cos(75 deg) = 3.86 would be the full mitre; it is capped at 2.
  const double a = 150.0 * kPi / 180.0;
  const std::vector<Vec2> pts{{-10, 0}, {0, 0}, {10 * std::cos(a), 10 * std::sin(a)}};
  const auto out = offset_polyline(pts, 1.0);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_NEAR(out[1].norm(), 2.0, 1e-12);
  // Along the bisector of the two left normals, (0, 1) and (sin a, -cos a): at 165 degrees.
  EXPECT_NEAR(std::atan2(out[1].y, out[1].x), 165.0 * kPi / 180.0, 1e-12);
}

TEST(OffsetPolyline, ReversalUsesTheNextSegmentsNormal) {
  const auto out = offset_polyline({{0, 0}, {10, 0}, {0, 0}}, 1.0);
  ASSERT_EQ(out.size(), 3u);
  // The second segment points -x: its left normal is (0, -1).
  EXPECT_EQ(out[1], Vec2(10, -1));
  EXPECT_EQ(out[0], Vec2(0, 1));
  EXPECT_EQ(out[2], Vec2(0, -1));
}

TEST(OffsetPolyline, RepeatedPointHasAZeroNormalAndShortInputsComeBackUnchanged) {
  // [1, 2] has zero length, so its normal is 0: point 1's mitre is the first normal, and
  // dot(mitre, 0) = 0 is clamped to 0.5, doubling the offset there; point 2's mitre is the last
  // normal itself. (viz removes repeated points first; SUMO shapes are converted as they are.)
  const auto out = offset_polyline({{0, 0}, {5, 0}, {5, 0}, {10, 0}}, 2.0);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0], Vec2(0, 2));
  EXPECT_EQ(out[1], Vec2(5, 4));
  EXPECT_EQ(out[2], Vec2(5, 2));
  EXPECT_EQ(out[3], Vec2(10, 2));
  EXPECT_TRUE(offset_polyline({}, 1.0).empty());
  const auto one = offset_polyline({{3, 4}}, 1.0);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0], Vec2(3, 4));
}

}  // namespace
}  // namespace itraj::geometry
