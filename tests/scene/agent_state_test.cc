// scene::all_finite and scene::first_non_finite_field: the finite check Psi and the evaluator run
// on every valid state they read.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "interacttraj/scene/scene.h"

namespace itraj::scene {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(AgentState, AllFiniteAndTheFirstNonFiniteField) {
  AgentState s{1.5, -2.0, 0.3, 10.0, -0.25, true};
  double value = 0.0;
  EXPECT_TRUE(all_finite(s));
  EXPECT_EQ(first_non_finite_field(s, &value), nullptr);
  // The largest finite values (their sum would overflow) and -0 are finite.
  const double big = std::numeric_limits<double>::max();
  EXPECT_TRUE(all_finite(AgentState{big, big, -big, big, -0.0, true}));
  EXPECT_TRUE(all_finite(AgentState{std::numeric_limits<double>::denorm_min(), 0, 0, 0, 0, false}));
  // Each field, each kind of non-finite value: found and named, the first in field order.
  const char* names[] = {"x_m", "y_m", "heading_rad", "vx_mps", "vy_mps"};
  for (int f = 0; f < 5; ++f) {
    for (const double bad : {kInf, -kInf, std::nan("")}) {
      AgentState t = s;
      double* fields[] = {&t.x_m, &t.y_m, &t.heading_rad, &t.vx_mps, &t.vy_mps};
      *fields[f] = bad;
      EXPECT_FALSE(all_finite(t)) << names[f] << " = " << bad;
      value = 0.0;
      const char* name = first_non_finite_field(t, &value);
      ASSERT_NE(name, nullptr) << names[f];
      EXPECT_STREQ(name, names[f]);
      EXPECT_TRUE(std::isnan(bad) ? std::isnan(value) : value == bad);
      if (f + 1 < 5) {
        *fields[4] = std::nan("");  // a later field too: the first is named
        EXPECT_STREQ(first_non_finite_field(t, &value), names[f]);
      }
    }
  }
}

}  // namespace
}  // namespace itraj::scene
