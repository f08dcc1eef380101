// geometry::interiors_overlap: the one separating-axis test of oriented boxes (the collision
// metric's filter before the exact IoU, the baseline generator's overlap test).
#include <gtest/gtest.h>

#include <cmath>

#include "interacttraj/geometry/box_overlap.h"
#include "interacttraj/geometry/polygon.h"

namespace itraj::geometry {
namespace {

BoxAxes box(double x, double y, double heading_rad, double length = 4.0, double width = 2.0) {
  return box_axes({x, y}, heading_rad, length, width);
}

TEST(BoxAxes, HoldsTheUnitAxisHalfExtentsAndHalfDiagonal) {
  const BoxAxes b = box_axes(OrientedBox{{1, 2}, kPi / 2, 6.0, 8.0});
  EXPECT_EQ(b.center, Vec2(1, 2));
  EXPECT_NEAR(b.axis.x, 0.0, 1e-15);
  EXPECT_EQ(b.axis.y, 1.0);
  EXPECT_EQ(b.half_length, 3.0);
  EXPECT_EQ(b.half_width, 4.0);
  EXPECT_EQ(b.radius, 5.0);
}

TEST(InteriorsOverlap, OverlappingBoxesOverlapInEitherOrder) {
  EXPECT_TRUE(interiors_overlap(box(0, 0, 0), box(3, 0, 0)));
  EXPECT_TRUE(interiors_overlap(box(3, 0, 0), box(0, 0, 0)));
  EXPECT_TRUE(interiors_overlap(box(0, 0, 0), box(0, 0, kPi / 2)));  // a cross
}

TEST(InteriorsOverlap, TouchingBoxesDoNotOverlap) {
  // End to end (4 m long boxes 4 m apart) and side by side (2 m wide, 2 m apart).
  EXPECT_FALSE(interiors_overlap(box(0, 0, 0), box(4, 0, 0)));
  EXPECT_FALSE(interiors_overlap(box(0, 0, 0), box(0, 2, 0)));
  // 1e-6 m of overlap side by side: overlapping without a tolerance, not with 1e-5 m.
  EXPECT_TRUE(interiors_overlap(box(0, 0, 0), box(0, 2 - 1e-6, 0)));
  EXPECT_FALSE(interiors_overlap(box(0, 0, 0), box(0, 2 - 1e-6, 0), 1e-5));
}

TEST(InteriorsOverlap, BoxesInsideEachOthersCircleButApartAreSeparated) {
  // The circles (radius sqrt(5) = 2.24 m each) overlap, but a box rotated 45 degrees 3.2 m up
  // is clear of the upright one: its lowest corner is at 3.2 - 3 / sqrt(2) = 1.08 > 1.
  EXPECT_FALSE(interiors_overlap(box(0, 0, 0), box(0, 3.2, kPi / 4)));
  // 2.9 m up, the corner (at 0.78 m) is inside.
  EXPECT_TRUE(interiors_overlap(box(0, 0, 0), box(0, 2.9, kPi / 4)));
  // Only an edge normal of the rotated box separates these two: a corner of the upright box
  // points at a side of the rotated one.
  EXPECT_FALSE(interiors_overlap(box(0, 0, 0, 2, 2), box(1.72, 1.72, kPi / 4, 2, 2)));
  EXPECT_TRUE(interiors_overlap(box(0, 0, 0, 2, 2), box(1.68, 1.68, kPi / 4, 2, 2)));
}

TEST(InteriorsOverlap, AgreesWithTheExactIntersectionArea) {
  // Boxes on a grid of offsets and headings: overlap exactly when the clipped intersection has
  // a non-negligible area.
  int overlapping = 0, apart = 0;
  for (int i = -12; i <= 12; ++i) {
    for (int j = -12; j <= 12; ++j) {
      for (int h = 0; h < 8; ++h) {
        const OrientedBox a{{0, 0}, 0.3, 4.5, 1.9};
        const OrientedBox b{{0.5 * i + 0.013, 0.5 * j + 0.007}, h * kPi / 8, 4.0, 2.2};
        const auto ca = a.corners(), cb = b.corners();
        const double area = signed_area(convex_intersection({ca.begin(), ca.end()}, {cb.begin(), cb.end()}));
        const bool o = interiors_overlap(box_axes(a), box_axes(b));
        if (area > 1e-9) {
          EXPECT_TRUE(o) << i << " " << j << " " << h;
          ++overlapping;
        } else {
          EXPECT_FALSE(o) << i << " " << j << " " << h << " area " << area;
          ++apart;
        }
      }
    }
  }
  EXPECT_GT(overlapping, 100);
  EXPECT_GT(apart, 100);
}

}  // namespace
}  // namespace itraj::geometry
