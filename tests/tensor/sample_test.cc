// Window -> sample -> batch: segments, start segments, targets, padding and masks.
#include <gtest/gtest.h>

#include <cmath>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/core/error.h"
#include "interacttraj/tensor/batch.h"
#include "interacttraj/scene/window.h"
#include "interacttraj/tensor/sample.h"
#include "test_util/scene_builder.h"
#include "test_util/synthetic_windows.h"

namespace itraj::tensor {
namespace {

scene::Scene two_car_window() {
  scene::Scene s = test::SceneBuilder(50, 0.1)
                       .straight_agent({0, 0}, 0.0, 10.0)      // ego on lane 1
                       .straight_agent({12.2, 3.6}, 0.0, 5.0)  // on lane 2, 0.1 m left of it
                       .lane(1, {{-40, 0}, {40, 0}})
                       .lane(2, {{-40, 3.5}, {40, 3.5}})
                       .build();
  s.frame = scene::FrameKind::kEgoAtWindowStart;
  return s;
}

TEST(Segments, CutToLengthInRangeNearestFirstAndCapped) {
  WindowSample s;
  SampleOptions o;
  build_segments(two_car_window(), o, &s);
  // Each 80 m lane becomes 16 pieces of 5 m; all inside |x|,|y| < 50.
  EXPECT_EQ(s.num_segments, 32);
  double prev = -1;
  for (int k = 0; k < s.num_segments; ++k) {
    const double len =
        std::hypot(s.segments[4 * k + 2] - s.segments[4 * k], s.segments[4 * k + 3] - s.segments[4 * k + 1]);
    EXPECT_NEAR(len, 5.0, 1e-4);
    const double d = std::hypot(s.segments[4 * k], s.segments[4 * k + 1]);
    EXPECT_GE(d + 1e-6, prev) << "segments are not sorted nearest first at " << k;
    prev = d;
  }
  o.max_segments = 5;
  o.range_m = 20;
  build_segments(two_car_window(), o, &s);
  EXPECT_EQ(s.num_segments, 5);
  for (int k = 0; k < s.num_segments; ++k) {
    for (int j = 0; j < 4; ++j) EXPECT_LT(std::abs(s.segments[4 * k + j]), 20.0f);
  }
}

TEST(Sample, TargetsOfAVehicleOnItsLane) {
  const scene::Scene w = two_car_window();
  const codes::ExtractedCodes ex = codes::extract_codes_detailed(w);
  ASSERT_EQ(ex.codes.num_vehicles(), 2);
  const WindowSample s = build_sample(w, ex, SampleOptions{});
  ASSERT_EQ(s.num_vehicles, 2);
  EXPECT_EQ(s.num_future, 49);
  // Vehicle 1 sits 0.1 m left of lane 2's piece [10, 15] (midpoint 12.5): long -0.3, lat +0.1.
  const int seg = static_cast<int>(s.start_segment[1]);
  EXPECT_NEAR(s.segments[4 * seg], 10.0, 1e-4);
  EXPECT_NEAR(s.segments[4 * seg + 1], 3.5, 1e-4);
  EXPECT_NEAR(s.position[2], -0.3, 1e-4);
  EXPECT_NEAR(s.position[3], 0.1, 1e-4);
  EXPECT_NEAR(s.heading[1], 0.0, 1e-6);
  EXPECT_NEAR(s.speed[1], 5.0, 1e-4);
  EXPECT_NEAR(s.box[2], 4.5, 1e-6);
  EXPECT_EQ(s.off_lane[1], 0);
  // Agent-local future: 5 m/s straight ahead -> dx = 0.5 m per step.
  const float* f = &s.future[(1 * 49 + 9) * 5];  // step 10
  EXPECT_NEAR(f[0], 5.0, 1e-4);
  EXPECT_NEAR(f[1], 0.0, 1e-4);
  EXPECT_NEAR(f[3], 5.0, 1e-3);
  EXPECT_EQ(s.future_valid[1 * 49 + 48], 1);
  EXPECT_EQ(s.vehicle_code[10 + 9], s.type[1]);
}

TEST(Sample, VehicleWithNoAlignedLaneKeepsItsRowAndIsFlagged) {
  scene::Scene w = test::SceneBuilder(50, 0.1)
                       .straight_agent({0, 0}, 0.0, 10.0)
                       .straight_agent({10, 20}, M_PI / 2, 3.0)  // 20 m off the road, heading across it
                       .lane(1, {{-40, 0}, {40, 0}})
                       .build();
  w.frame = scene::FrameKind::kEgoAtWindowStart;
  const codes::ExtractedCodes ex = codes::extract_codes_detailed(w);
  const WindowSample s = build_sample(w, ex, SampleOptions{});
  ASSERT_EQ(s.num_vehicles, 2);
  EXPECT_EQ(s.off_lane[0], 0);
  EXPECT_EQ(s.off_lane[1], 1);
  // Its exact offset from the nearest piece's midpoint (12.5, 0) in that piece's frame.
  const int seg = static_cast<int>(s.start_segment[1]);
  const double mx = 0.5 * (s.segments[4 * seg] + s.segments[4 * seg + 2]);
  EXPECT_NEAR(s.position[2], 10.0 - mx, 1e-4);
  EXPECT_NEAR(s.position[3], 20.0, 1e-4);
}

TEST(Sample, WindowWithoutLanesIsAnErrorNamingIt) {
  scene::Scene w = test::SceneBuilder(50, 0.1).straight_agent({0, 0}, 0.0, 10.0).build();
  w.frame = scene::FrameKind::kEgoAtWindowStart;
  w.provenance.scenario_id = "lonely";
  const codes::ExtractedCodes ex = codes::extract_codes_detailed(w);
  try {
    (void)build_sample(w, ex, SampleOptions{});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("lonely@0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no lane segment"), std::string::npos) << e.what();
  }
}

TEST(Sample, SceneOutsideTheEgoFrameGivesTheSameSample) {
  const scene::Scene w = two_car_window();
  const scene::Scene moved = scene::transform_scene(w, geometry::Transform2d{{100.0, -40.0}, 0.7});
  const WindowSample a = build_sample(w, codes::extract_codes_detailed(w), SampleOptions{});
  const WindowSample b = build_sample(moved, codes::extract_codes_detailed(moved), SampleOptions{});
  ASSERT_EQ(a.num_segments, b.num_segments);
  for (size_t i = 0; i < a.segments.size(); ++i) EXPECT_NEAR(a.segments[i], b.segments[i], 1e-3);
  for (size_t i = 0; i < a.future.size(); ++i) EXPECT_NEAR(a.future[i], b.future[i], 1e-3);
  EXPECT_EQ(a.start_segment, b.start_segment);
}

TEST(Batch, PadsToTheBatchMaximumWithMasks) {
  const auto windows = test::synthetic_windows(3, 7);
  std::vector<WindowSample> samples;
  for (const auto& w : windows) samples.push_back(build_sample(w, codes::extract_codes_detailed(w), SampleOptions{}));
  std::vector<const WindowSample*> ptrs;
  int64_t max_s = 0, max_n = 0;
  for (const auto& s : samples) {
    ptrs.push_back(&s);
    max_s = std::max<int64_t>(max_s, s.num_segments);
    max_n = std::max<int64_t>(max_n, s.num_vehicles);
  }
  const Batch b = collate(ptrs, 50.0);
  EXPECT_EQ(b.input.segments.size(1), max_s);
  EXPECT_EQ(b.input.vehicle_code.size(1), max_n);
  for (size_t i = 0; i < samples.size(); ++i) {
    EXPECT_EQ(b.input.segment_mask[i].sum().item<int64_t>(), samples[i].num_segments);
    EXPECT_EQ(b.input.vehicle_mask[i].sum().item<int64_t>(), samples[i].num_vehicles);
    EXPECT_FLOAT_EQ(b.input.segments[i][0][0].item<float>(), samples[i].segments[0] / 50.0f);
    EXPECT_EQ(b.target.start_segment[i][0].item<int64_t>(), samples[i].start_segment[0]);
    if (samples[i].num_vehicles < max_n) {
      EXPECT_FLOAT_EQ(b.input.vehicle_code[i][max_n - 1][0].item<float>(), -1.0f);
      EXPECT_FALSE(b.target.future_mask[i][max_n - 1].any().item<bool>());
    }
  }
  EXPECT_EQ(b.scenario_ids.size(), 3u);
}

}  // namespace
}  // namespace itraj::tensor
