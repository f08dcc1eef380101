#include "interacttraj/codes/code_book.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "interacttraj/core/error.h"

using namespace itraj;
using namespace itraj::codes;
constexpr double kPi = geometry::kPi;
double deg(double d) { return d * kPi / 180.0; }

TEST(CodeBook, DefaultsAreThePapersSetup) {
  const CodeOptions o;
  EXPECT_EQ(o.vehicle_distance_gap_m, 15.0);
  EXPECT_EQ(o.interaction_distance_gap_m, 15.0);
  EXPECT_EQ(o.num_regions, 6);
  EXPECT_EQ(o.speed_gap_mps, 2.5);
  EXPECT_EQ(o.sample_interval_s, 1.0);
  // 0..60 m in 15 m bins: 0..3 (the prompt's "[0,3]"); 0..20 m/s in 2.5 m/s: nine grades 0..8.
  EXPECT_EQ(o.max_vehicle_distance_bin(), 3);
  EXPECT_EQ(o.max_speed_bin(), 8);
  EXPECT_EQ(o.sample_step(4, 0.1), 40);
  EXPECT_EQ(o.sample_step(3, 0.5), 6);
}

TEST(CodeBook, DistanceBinsFloorAndClip) {
  EXPECT_EQ(distance_bin(0.0, 15, 60), 0);
  EXPECT_EQ(distance_bin(14.999, 15, 60), 0);
  EXPECT_EQ(distance_bin(15.0, 15, 60), 1);  // "less than 15 meters -> 0"
  EXPECT_EQ(distance_bin(44.9, 15, 60), 2);
  EXPECT_EQ(distance_bin(59.0, 15, 60), 3);
  EXPECT_EQ(distance_bin(70.7, 15, 60), 3);  // window corner: clipped to the last bin
  EXPECT_EQ(distance_bin(-1.0, 15, 60), 0);
  EXPECT_EQ(distance_bin(std::nan(""), 15, 60), 0);
  // Ablation gaps: ceil(60 / 10) = 6 bins (0..5), ceil(60 / 20) = 3 bins (0..2).
  EXPECT_EQ(max_distance_bin(10, 60), 5);
  EXPECT_EQ(max_distance_bin(20, 60), 2);
  EXPECT_EQ(max_distance_bin(25, 60), 2);  // [0,25) [25,50) [50,..)
  EXPECT_EQ(distance_bin(55, 10, 60), 5);
  EXPECT_EQ(distance_bin(45, 20, 60), 2);
}

TEST(CodeBook, SpeedBinsGrowWithSpeed) {
  const CodeOptions o;
  EXPECT_EQ(speed_bin(0.0, o), 0);
  EXPECT_EQ(speed_bin(2.49, o), 0);
  EXPECT_EQ(speed_bin(2.5, o), 1);
  EXPECT_EQ(speed_bin(10.0, o), 4);
  EXPECT_EQ(speed_bin(19.99, o), 7);
  EXPECT_EQ(speed_bin(20.0, o), 8);  // the prompt: "20m/s is in the range of 8"
  EXPECT_EQ(speed_bin(35.0, o), 8);
}

TEST(CodeBook, SixRegionsNumberedClockwiseAsThePrompt) {
  // 0 front [-30,30), 5 front left [30,90), 4 back left [90,150), 3 back [150,210),
  // 2 back right [-150,-90), 1 front right [-90,-30).
  EXPECT_EQ(region_of(deg(0), 6), 0);
  EXPECT_EQ(region_of(deg(29), 6), 0);
  EXPECT_EQ(region_of(deg(30), 6), 5);  // boundary: counter-clockwise side
  EXPECT_EQ(region_of(deg(60), 6), 5);
  EXPECT_EQ(region_of(deg(120), 6), 4);
  EXPECT_EQ(region_of(deg(180), 6), 3);
  EXPECT_EQ(region_of(deg(-180), 6), 3);
  EXPECT_EQ(region_of(deg(-120), 6), 2);
  EXPECT_EQ(region_of(deg(-60), 6), 1);
  EXPECT_EQ(region_of(deg(-30), 6), 0);  // boundary: counter-clockwise side is front
  EXPECT_EQ(region_of(deg(-31), 6), 1);
  EXPECT_EQ(region_of(deg(360 + 60), 6), 5);  // any range
  EXPECT_EQ(region_name(1, 6), "front right");
  EXPECT_EQ(region_name(5, 6), "front left");
  for (int r = 0; r < 6; ++r) EXPECT_EQ(region_of(region_center_rad(r, 6), 6), r);
}

TEST(CodeBook, FourAndEightRegionsForTheAblation) {
  // 4: 0 front [-45,45), 1 right, 2 back, 3 left.
  EXPECT_EQ(region_of(deg(30), 4), 0);
  EXPECT_EQ(region_of(deg(-90), 4), 1);
  EXPECT_EQ(region_of(deg(180), 4), 2);
  EXPECT_EQ(region_of(deg(90), 4), 3);
  EXPECT_EQ(region_name(3, 4), "left");
  // 8: 45 deg sectors, 7 front left [22.5, 67.5).
  EXPECT_EQ(region_of(deg(30), 8), 7);
  EXPECT_EQ(region_of(deg(-45), 8), 1);
  EXPECT_EQ(region_of(deg(-90), 8), 2);
  EXPECT_EQ(region_of(deg(90), 8), 6);
  EXPECT_EQ(region_name(2, 8), "right");
  for (int n : {4, 8, 5}) {
    for (int r = 0; r < n; ++r) EXPECT_EQ(region_of(region_center_rad(r, n), n), r) << n << " " << r;
  }
}

TEST(CodeBook, OffsetRegionUsesTheEgoHeadingAndCoincidentIsFront) {
  // Offset (0, 10) seen from an ego heading +90 deg: straight ahead.
  EXPECT_EQ(region_of_offset({0, 10}, kPi / 2, 6), 0);
  // Seen from heading 0 it is at +90 deg: back left's lower boundary -> 4.
  EXPECT_EQ(region_of_offset({0, 10}, 0, 6), 4);
  EXPECT_EQ(region_of_offset({0, 0}, 0, 6), 0);
  EXPECT_EQ(region_of_offset({1e-4, -1e-4}, 0, 6), 0);
}

TEST(CodeBook, DirectionClasses) {
  EXPECT_EQ(direction_of(0), Direction::kParallelSame);
  EXPECT_EQ(direction_of(deg(44)), Direction::kParallelSame);
  EXPECT_EQ(direction_of(deg(45)), Direction::kPerpendicularUp);
  EXPECT_EQ(direction_of(deg(90)), Direction::kPerpendicularUp);
  EXPECT_EQ(direction_of(deg(135)), Direction::kPerpendicularUp);
  EXPECT_EQ(direction_of(deg(136)), Direction::kParallelOpposite);
  EXPECT_EQ(direction_of(deg(-180)), Direction::kParallelOpposite);
  EXPECT_EQ(direction_of(deg(-90)), Direction::kPerpendicularDown);
  EXPECT_EQ(direction_of(deg(-45)), Direction::kPerpendicularDown);
  EXPECT_EQ(direction_of(deg(-44)), Direction::kParallelSame);
  EXPECT_EQ(direction_of(deg(270)), Direction::kPerpendicularDown);  // wrapped first
  EXPECT_STREQ(to_string(Direction::kPerpendicularUp), "perpendicular up");
  EXPECT_STREQ(to_string(TrajectoryType::kRightLaneChange), "right-change-lane");
}

TEST(CodeBook, ValidateNamesTheBadField) {
  CodeOptions o;
  o.num_regions = 1;
  try {
    o.validate();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("num_regions"), std::string::npos) << e.what();
  }
  o = CodeOptions{};
  o.interaction_distance_gap_m = 0;
  EXPECT_THROW(o.validate(), Error);
  o = CodeOptions{};
  o.speed_gap_mps = std::nan("");
  EXPECT_THROW(o.validate(), Error);
  EXPECT_NO_THROW(CodeOptions{}.validate());
}

// region_of_offset decides most offsets with a rough bearing instead of atan2, and falls back to
// atan2 near a sector edge: it must give region_of(atan2(y, x) - heading) for every offset, above
// all for those right at an edge (both sides, from rounding distance out to beyond the rough
// bearing's margin), for several region counts and ego headings, and on random offsets.
TEST(Regions, OffsetRegionIsTheRegionOfItsExactBearing) {
  auto reference = [](geometry::Vec2 d, double heading, int n) {
    if (d.norm() < kCoincidentM) return 0;
    return region_of(std::atan2(d.y, d.x) - heading, n);
  };
  uint64_t state = 0x9e3779b97f4a7c15ULL;
  auto uniform = [&state] {  // splitmix64 -> [0, 1)
    uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  const double deltas[] = {0.0, 1e-15, 1e-12, 1e-9, 2e-9, 1e-7, 1e-5, 5e-5, 1e-4, 1.2e-4, 1e-3};
  int64_t checked = 0, differing = 0;
  for (int n : {4, 5, 6, 8, 12}) {
    const double w = 2 * geometry::kPi / n;
    for (double heading : {0.0, 0.3, -1.7, geometry::kPi, -geometry::kPi, 2.9, 6.5, -12.0}) {
      for (int j = 0; j < n; ++j) {
        const double edge = heading + (j + 0.5) * w;
        for (double delta : deltas) {
          for (double sign : {-1.0, 1.0}) {
            for (double r : {0.002, 0.5, 12.0, 3e3}) {
              const double a = edge + sign * delta;
              const geometry::Vec2 d{r * std::cos(a), r * std::sin(a)};
              ++checked;
              differing += region_of_offset(d, heading, n) != reference(d, heading, n);
            }
          }
        }
      }
      for (int k = 0; k < 20000; ++k) {
        const double a = 2 * geometry::kPi * uniform(), r = 100 * uniform() + 1e-4;
        const geometry::Vec2 d{r * std::cos(a), r * std::sin(a)};
        ++checked;
        differing += region_of_offset(d, heading, n) != reference(d, heading, n);
      }
    }
  }
  // Offsets on the axes and the ego's own position.
  for (const geometry::Vec2 d : {geometry::Vec2{1, 0}, geometry::Vec2{0, 1}, geometry::Vec2{-1, 0},
                                 geometry::Vec2{0, -1}, geometry::Vec2{0, 0}, geometry::Vec2{5e-4, 0}}) {
    for (int n : {4, 5, 6, 8}) {
      ++checked;
      differing += region_of_offset(d, 0.25, n) != reference(d, 0.25, n);
    }
  }
  EXPECT_EQ(differing, 0) << "of " << checked << " offsets";
  EXPECT_GT(checked, 800000);
}
