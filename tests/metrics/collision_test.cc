// Box overlap and the scenario collision rate; expected values derived in the comments.
#include "interacttraj/metrics/collision.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_sets.h"

namespace itraj::metrics {
namespace {

using geometry::OrientedBox;
using test::fill_agent;
using test::Pose;

OrientedBox box(double x, double y, double heading, double length, double width) {
  OrientedBox b;
  b.center = {x, y};
  b.heading_rad = heading;
  b.length_m = length;
  b.width_m = width;
  return b;
}

TEST(BoxOverlap, IdenticalBoxesHaveIouOne) {
  const OrientedBox a = box(3, -1, 0.7, 4.5, 2.0);
  EXPECT_NEAR(geometry::box_iou(a, a), 1.0, 1e-12);
  EXPECT_TRUE(boxes_overlap_above(a, a, 0.99));
}

TEST(BoxOverlap, ShiftByHalfALengthGivesOneThird) {
  // 4 x 2 boxes, centres 2 m apart along the length: intersection 2 x 2 = 4, union 8 + 8 - 4 = 12.
  const OrientedBox a = box(0, 0, 0, 4, 2), b = box(2, 0, 0, 4, 2);
  EXPECT_NEAR(geometry::box_iou(a, b), 1.0 / 3.0, 1e-12);
  EXPECT_TRUE(boxes_overlap_above(a, b, 0.33));
  EXPECT_FALSE(boxes_overlap_above(a, b, 0.34));
}

TEST(BoxOverlap, BoxRotatedNinetyDegreesAboutItsCentre) {
  // A 4 x 2 box and the same box turned 90 degrees: they cross in a 2 x 2 square.
  // Intersection 4, union 8 + 8 - 4 = 12: IoU = 1/3.
  const OrientedBox a = box(0, 0, 0, 4, 2), b = box(0, 0, std::acos(0.0), 4, 2);
  EXPECT_NEAR(geometry::box_iou(a, b), 1.0 / 3.0, 1e-12);
}

TEST(BoxOverlap, SquareRotatedFortyFiveDegreesGivesOneOverRootTwo) {
  // 2 x 2 square and the same square turned 45 degrees: their intersection is a regular octagon
  // of area 8 (sqrt 2 - 1) (half-side 1); union = 8 - 8 (sqrt 2 - 1) = 8 (2 - sqrt 2).
  // IoU = (sqrt 2 - 1) / (2 - sqrt 2) = 1 / sqrt 2.
  const OrientedBox a = box(0, 0, 0, 2, 2), b = box(0, 0, std::atan(1.0), 2, 2);
  EXPECT_NEAR(geometry::box_iou(a, b), 1.0 / std::sqrt(2.0), 1e-12);
}

TEST(BoxOverlap, DisjointBoxesAreRejectedEvenAtThresholdZero) {
  EXPECT_FALSE(boxes_overlap_above(box(0, 0, 0, 4.5, 2), box(10, 0, 0, 4.5, 2), 0.0));
  // Centres 4.13 m apart < 2 * 2.236 m (circumscribed circles overlap), but x ranges [-2, 2] and
  // [2.1, 6.1] are disjoint: IoU 0.
  EXPECT_FALSE(boxes_overlap_above(box(0, 0, 0, 4, 2), box(4.1, 0.5, 0, 4, 2), 0.0));
}

TEST(BoxOverlap, RejectionTestsAgreeWithExactIouOnRandomBoxes) {
  // boxes_overlap_above adds circle, separating-axis and area-ratio shortcuts in front of
  // geometry::box_iou; on random nearby boxes it must give exactly box_iou(a, b) > threshold.
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> pos(-4, 4), ang(-4, 4), len(0.5, 6), wid(0.3, 3);
  int overlapping = 0;
  for (int k = 0; k < 20000; ++k) {
    const OrientedBox a = box(pos(rng), pos(rng), ang(rng), len(rng), wid(rng));
    const OrientedBox b = box(pos(rng), pos(rng), ang(rng), len(rng), wid(rng));
    const double iou = geometry::box_iou(a, b);
    overlapping += iou > 0 ? 1 : 0;
    for (double th : {0.0, 0.1, 0.15, 0.5}) {
      ASSERT_EQ(boxes_overlap_above(a, b, th), iou > th) << "k " << k << " iou " << iou;
    }
  }
  EXPECT_GT(overlapping, 2000);  // the sample exercises both sides
}

// Three vehicles over 10 steps: A parked at the origin, C parked far away, B parked 50 m up the
// y axis except at step 5, where it sits `shift` metres ahead of A (same heading, same 4.5 x 2 box).
scene::TrajectorySet three_vehicles(double shift) {
  scene::TrajectorySet s;
  s.resize(3, 10);
  fill_agent(&s, 0, [](int) { return Pose{0, 0, 0}; });
  fill_agent(&s, 1, [=](int t) { return t == 5 ? Pose{shift, 0, 0} : Pose{0, 50, 0}; });
  fill_agent(&s, 2, [](int) { return Pose{100, 100, 0}; });
  return s;
}

TEST(Collision, PairsVersusAgents) {
  // shift 2.25 = half of 4.5: IoU 1/3 > 0.15 at step 5. One colliding pair of 3: pairs SCR = 1/3;
  // agents A and B of 3 are in a colliding pair: agents SCR = 2/3.
  const scene::TrajectorySet s = three_vehicles(2.25);
  CollisionOptions pairs;
  const CollisionResult r = collisions(s, pairs);
  EXPECT_EQ(r.num_pairs, 3);
  EXPECT_EQ(r.colliding_pairs, 1);
  EXPECT_EQ(r.colliding_agents, 2);
  EXPECT_NEAR(*r.rate, 1.0 / 3.0, 1e-12);
  CollisionOptions agents;
  agents.count = CollisionCount::kAgents;
  CollisionWorkspace ws;
  EXPECT_NEAR(*collisions(s, agents, &ws).rate, 2.0 / 3.0, 1e-12);
  EXPECT_EQ(ws.colliding, (std::vector<uint8_t>{1, 1, 0}));
}

TEST(Collision, ThresholdSeparatesReferenceFromLctgen) {
  // shift 3.5: overlap 4.5 - 3.5 = 1 m of length, intersection 1 x 2 = 2, union 9 + 9 - 2 = 16,
  // IoU = 1/8 = 0.125: above LCTGen's 0.1, below the reference's 0.15.
  const scene::TrajectorySet s = three_vehicles(3.5);
  EXPECT_NEAR(geometry::box_iou(box_at(s, 0, 5), box_at(s, 1, 5)), 0.125, 1e-12);
  CollisionOptions o;
  o.iou_threshold = 0.15;
  EXPECT_EQ(collisions(s, o).colliding_pairs, 0);
  o.iou_threshold = kLctgenIouThreshold;
  EXPECT_EQ(collisions(s, o).colliding_pairs, 1);
}

TEST(Collision, AllStepsQuantifierNeedsOverlapAtEveryStep) {
  // The appendix's FOR-ALL reading: B overlaps A at step 5 only -> no collision.
  CollisionOptions all;
  all.quantifier = CollisionQuantifier::kAllSteps;
  EXPECT_EQ(collisions(three_vehicles(2.25), all).colliding_pairs, 0);
  // A second vehicle sitting on A for all 10 steps collides under both quantifiers.
  scene::TrajectorySet s;
  s.resize(2, 10);
  fill_agent(&s, 0, [](int) { return Pose{0, 0, 0}; });
  fill_agent(&s, 1, [](int) { return Pose{1, 0, 0}; });
  EXPECT_EQ(collisions(s, all).colliding_pairs, 1);
  EXPECT_DOUBLE_EQ(*collisions(s, all).rate, 1.0);
  // ... unless it is invalid at one step.
  s.valid[s.at(1, 3)] = 0;
  EXPECT_EQ(collisions(s, all).colliding_pairs, 0);
  EXPECT_EQ(collisions(s, CollisionOptions{}).colliding_pairs, 1);
}

TEST(Collision, OverlapAtAnInvalidStepDoesNotCount) {
  scene::TrajectorySet s = three_vehicles(2.25);
  s.valid[s.at(1, 5)] = 0;  // B's overlapping state is invalid
  EXPECT_EQ(collisions(s).colliding_pairs, 0);
}

TEST(Collision, RateUndefinedForPairsWithFewerThanTwoAgents) {
  scene::TrajectorySet s;
  s.resize(1, 5);
  fill_agent(&s, 0, [](int) { return Pose{0, 0, 0}; });
  EXPECT_FALSE(collisions(s).rate.has_value());
  CollisionOptions agents;
  agents.count = CollisionCount::kAgents;
  EXPECT_DOUBLE_EQ(*collisions(s, agents).rate, 0.0);
}

}  // namespace
}  // namespace itraj::metrics
