#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "interacttraj/geometry/polygon.h"
#include "interacttraj/geometry/polyline.h"
#include "interacttraj/geometry/vec2.h"

using namespace itraj::geometry;

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(kPi), -kPi, 1e-12);  // [-pi, pi): +pi maps to -pi
  EXPECT_NEAR(wrap_angle(0.25 + 20 * kPi), 0.25, 1e-9);
}

// wrap_angle skips fmod where fmod would return its argument; every value is still the one of
// the definition, fmod(a + pi, 2 pi) moved into [0, 2 pi) minus pi, bit for bit: around the
// bounds of the shortcut (a + pi = +-2 pi), at +-0 and +-pi, far out and on a dense sweep.
TEST(WrapAngle, SameBitsAsTheFmodDefinition) {
  auto by_definition = [](double a) {
    double r = std::fmod(a + kPi, 2.0 * kPi);
    if (r < 0) r += 2.0 * kPi;
    return r - kPi;
  };
  std::vector<double> angles = {0.0, -0.0, kPi, -kPi, 2 * kPi, -2 * kPi, 3 * kPi, -3 * kPi, 1e6, -1e6, 1e300};
  for (const double edge : {kPi, -3 * kPi}) {  // a + pi = 2 pi and a + pi = -2 pi
    double a = edge;
    for (int k = 0; k < 40; ++k) a = std::nextafter(a, -1e9);
    for (int k = 0; k < 80; ++k, a = std::nextafter(a, 1e9)) angles.push_back(a);
  }
  for (int k = -20000; k <= 20000; ++k) angles.push_back(k * 1e-3 * 1.0000001);
  for (const double a : angles) {
    const double got = wrap_angle(a), want = by_definition(a);
    EXPECT_EQ(std::signbit(got), std::signbit(want)) << a;
    EXPECT_EQ(got, want) << a;
  }
  EXPECT_TRUE(std::isnan(wrap_angle(std::nan(""))));
  EXPECT_TRUE(std::isnan(wrap_angle(INFINITY)));
}

TEST(Transform2d, IntoFrameMovesOriginAndRotatesHeading) {
  // Frame at (10, 5) looking along +y (heading pi/2). The world point (10, 8) is 3 m straight
  // ahead -> (3, 0); the world point (8, 5) is 2 m to the frame's left -> (0, 2).
  const Transform2d tf = Transform2d::into_frame({10, 5}, kPi / 2);
  const Vec2 a = tf.apply_point({10, 8}), b = tf.apply_point({8, 5});
  EXPECT_NEAR(a.x, 3, 1e-12);
  EXPECT_NEAR(a.y, 0, 1e-12);
  EXPECT_NEAR(b.x, 0, 1e-12);
  EXPECT_NEAR(b.y, 2, 1e-12);
  // A velocity along world +y points along the frame's +x.
  const Vec2 v = tf.apply_vector({0, 7});
  EXPECT_NEAR(v.x, 7, 1e-12);
  EXPECT_NEAR(v.y, 0, 1e-12);
  EXPECT_NEAR(tf.apply_heading(kPi / 2), 0, 1e-12);
  // inverse() undoes it.
  const Vec2 back = tf.inverse().apply_point(a);
  EXPECT_NEAR(back.x, 10, 1e-12);
  EXPECT_NEAR(back.y, 8, 1e-12);
}

TEST(OrientedBox, CornersOfAHeadingNinetyBox) {
  // 4 m long, 2 m wide, pointing +y at the origin: front-right corner is (1, 2).
  const OrientedBox b{{0, 0}, kPi / 2, 4, 2};
  const auto c = b.corners();
  EXPECT_NEAR(c[0].x, 1, 1e-12);
  EXPECT_NEAR(c[0].y, 2, 1e-12);
  EXPECT_NEAR(c[2].x, -1, 1e-12);
  EXPECT_NEAR(c[2].y, -2, 1e-12);
  EXPECT_NEAR(signed_area({c.begin(), c.end()}), 8, 1e-12);  // counter-clockwise, 4 x 2
}

TEST(BoxIou, IdenticalBoxesGiveOne) {
  const OrientedBox b{{3, 4}, 0.7, 4.5, 2};
  EXPECT_NEAR(box_iou(b, b), 1.0, 1e-12);
}

TEST(BoxIou, HalfLengthShiftGivesOneThird) {
  // Two 4x2 boxes, one shifted by 2 m along its length: intersection 2x2 = 4, union 8+8-4 = 12.
  const OrientedBox a{{0, 0}, 0, 4, 2}, b{{2, 0}, 0, 4, 2};
  EXPECT_NEAR(box_iou(a, b), 4.0 / 12.0, 1e-12);
}

TEST(BoxIou, SquareRotatedFortyFiveDegrees) {
  // Unit-area square (side 1) and the same square rotated by 45 deg about the same centre:
  // the intersection is a regular octagon of area 2(sqrt2 - 1) = 0.828427; union = 2 - 0.828427.
  const OrientedBox a{{0, 0}, 0, 1, 1}, b{{0, 0}, kPi / 4, 1, 1};
  const double inter = 2 * (std::sqrt(2.0) - 1);
  EXPECT_NEAR(box_iou(a, b), inter / (2 - inter), 1e-12);
}

TEST(BoxIou, DisjointBoxesGiveZero) {
  const OrientedBox a{{0, 0}, 0, 4, 2}, b{{10, 0}, 1.0, 4, 2};
  EXPECT_EQ(box_iou(a, b), 0.0);
}

TEST(Polyline, ProjectionGivesArcLengthAndSide) {
  // L-shaped polyline (0,0) -> (10,0) -> (10,10). The point (12, 4) projects onto the second
  // segment at (10, 4): distance 2, arc length 10 + 4 = 14, and it lies to the right of the
  // segment direction (+y), so lateral = -2.
  const std::vector<Vec2> pts = {{0, 0}, {10, 0}, {10, 10}};
  EXPECT_NEAR(polyline_length(pts), 20, 1e-12);
  const auto p = project_onto(pts, {12, 4});
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->distance_m, 2, 1e-12);
  EXPECT_NEAR(p->arc_length_m, 14, 1e-12);
  EXPECT_NEAR(p->lateral_m, -2, 1e-12);
  EXPECT_NEAR(p->heading_rad, kPi / 2, 1e-12);
  const auto pose = interpolate_at(pts, 15);
  EXPECT_NEAR(pose.point.x, 10, 1e-12);
  EXPECT_NEAR(pose.point.y, 5, 1e-12);
  EXPECT_FALSE(project_onto({{1, 1}}, {0, 0}).has_value());
}

TEST(Polyline, AllFiniteFindsAnyNonFiniteCoordinate) {
  EXPECT_TRUE(all_finite({}));
  const double big = std::numeric_limits<double>::max();
  std::vector<Vec2> pts{{0, 0}, {big, -big}, {-0.0, 3}, {1e-310, 2}};
  EXPECT_TRUE(all_finite(pts));
  for (size_t k = 0; k < pts.size(); ++k) {
    for (const double bad : {INFINITY, -INFINITY, NAN}) {
      for (const bool in_y : {false, true}) {
        std::vector<Vec2> q = pts;
        (in_y ? q[k].y : q[k].x) = bad;
        EXPECT_FALSE(all_finite(q)) << k << (in_y ? " y " : " x ") << bad;
      }
    }
  }
}

TEST(Segments, PointSegmentDistance) {
  EXPECT_EQ(point_segment_distance({5, 3}, {0, 0}, {10, 0}), 3.0);    // foot inside
  EXPECT_EQ(point_segment_distance({13, 4}, {0, 0}, {10, 0}), 5.0);   // beyond b: to b
  EXPECT_EQ(point_segment_distance({-3, -4}, {0, 0}, {10, 0}), 5.0);  // before a: to a
  EXPECT_EQ(point_segment_distance({3, 4}, {0, 0}, {0, 0}), 5.0);     // a point
}

TEST(Segments, CrossOnlyProperly) {
  EXPECT_TRUE(segments_cross({0, 0}, {10, 10}, {0, 10}, {10, 0}));   // an X
  EXPECT_FALSE(segments_cross({0, 0}, {10, 0}, {5, 0}, {5, 5}));     // one ends on the other
  EXPECT_FALSE(segments_cross({0, 0}, {10, 0}, {10, 0}, {20, 5}));   // a shared end point
  EXPECT_FALSE(segments_cross({0, 0}, {10, 0}, {2, 0}, {8, 0}));     // collinear, overlapping
  EXPECT_FALSE(segments_cross({0, 0}, {10, 0}, {11, -1}, {11, 1}));  // the line only
  EXPECT_EQ(segment_distance({0, 0}, {10, 10}, {0, 10}, {10, 0}), 0.0);
  EXPECT_EQ(segment_distance({0, 0}, {10, 0}, {0, 2}, {10, 2}), 2.0);   // parallel
  EXPECT_EQ(segment_distance({0, 0}, {10, 0}, {13, 4}, {13, 9}), 5.0);  // end to end
}
