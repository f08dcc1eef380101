// model/dropout.h: torch::dropout's mathematics with counter-based masks: the kept share and its
// scaling, masks that depend on the seed only (not on the thread count or the strides), the
// backward's mask equal to the forward's, NaN propagated as by x * 0, eval mode and p = 0 as the
// identity, and StockDropoutScope giving ATen's own draws.
#include <gtest/gtest.h>

#include <ATen/Parallel.h>

#include <cmath>
#include <limits>

#include "interacttraj/core/error.h"
#include "interacttraj/model/dropout.h"

namespace itraj::model {
namespace {

using torch::Tensor;

class ThreadCount {
 public:
  explicit ThreadCount(int n) : saved_(at::get_num_threads()) { at::set_num_threads(n); }
  ~ThreadCount() { at::set_num_threads(saved_); }

 private:
  int saved_;
};

TEST(Dropout, KeepsOneMinusPOfTheElementsScaledByItsInverse) {
  constexpr int64_t n = 1 << 20;
  for (const double p : {0.1, 0.5, 0.9}) {
    torch::manual_seed(3);
    const Tensor x = torch::rand({n}) + 0.5;  // no zeros: a zero output means dropped
    const Tensor y = apply_dropout(x, p, /*train=*/true);
    const Tensor kept = y != 0;
    const double share = kept.sum().item<double>() / n;
    // Binomial(n, 1 - p): 5 standard deviations.
    EXPECT_NEAR(share, 1 - p, 5 * std::sqrt(p * (1 - p) / n)) << "p = " << p;
    const Tensor expected = x * static_cast<float>(1.0 / (1.0 - p));
    EXPECT_TRUE(torch::equal(y.masked_select(kept), expected.masked_select(kept))) << "p = " << p;
    // Neighbours are independent: both of two adjacent elements dropped with probability p^2.
    const Tensor both = (~kept.slice(0, 0, n - 1)) & (~kept.slice(0, 1, n));
    EXPECT_NEAR(both.sum().item<double>() / (n - 1), p * p, 5 * std::sqrt(p * p * (1 - p * p) / n)) << "p = " << p;
  }
}

TEST(Dropout, TheMaskDependsOnTheSeedOnly) {
  const Tensor x = torch::ones({257, 129});
  torch::manual_seed(11);
  const Tensor a = apply_dropout(x, 0.3, true), a2 = apply_dropout(x, 0.3, true);
  EXPECT_FALSE(torch::equal(a, a2)) << "consecutive calls must draw new masks";
  torch::manual_seed(11);
  EXPECT_TRUE(torch::equal(apply_dropout(x, 0.3, true), a)) << "the same generator state, the same mask";
  torch::manual_seed(12);
  EXPECT_FALSE(torch::equal(apply_dropout(x, 0.3, true), a)) << "another seed, another mask";
  for (const int threads : {1, 2, 3}) {
    const ThreadCount tc(threads);
    torch::manual_seed(11);
    EXPECT_TRUE(torch::equal(apply_dropout(x, 0.3, true), a)) << threads << " threads";
  }
  // Strides do not matter: element i of the contiguous order gets the same decision.
  const Tensor xt = torch::rand({129, 257}).t();
  torch::manual_seed(11);
  const Tensor yt = apply_dropout(xt, 0.3, true);
  torch::manual_seed(11);
  EXPECT_TRUE(torch::equal(yt, apply_dropout(xt.contiguous(), 0.3, true)));
}

TEST(Dropout, TheBackwardUsesTheForwardsMask) {
  torch::manual_seed(5);
  const Tensor x = torch::ones({64, 33}, torch::kFloat64).requires_grad_(true);
  const Tensor upstream = torch::randn({64, 33}, torch::kFloat64);
  const Tensor y = apply_dropout(x, 0.25, true);
  (y * upstream).sum().backward();
  // With x = 1, y is the mask times 1 / (1 - p), which is also dy/dx.
  EXPECT_TRUE(torch::allclose(x.grad(), upstream * y.detach(), 0, 0));
  EXPECT_GT((y == 0).sum().item<int64_t>(), 0);
}

TEST(Dropout, NonFiniteValuesPropagateAsTimesZero) {
  torch::manual_seed(2);
  Tensor x = torch::ones({4096});
  x.index_put_({torch::arange(0, 4096, 7)}, std::numeric_limits<float>::quiet_NaN());
  const Tensor y = apply_dropout(x, 0.5, true);
  EXPECT_TRUE(torch::equal(torch::isnan(y), torch::isnan(x)));
}

TEST(Dropout, EvalModeAndZeroPAreTheIdentity) {
  const Tensor x = torch::randn({5, 7});
  EXPECT_TRUE(apply_dropout(x, 0.4, /*train=*/false).is_same(x));
  EXPECT_TRUE(apply_dropout(x, 0.0, /*train=*/true).is_same(x));
  EXPECT_THROW((void)apply_dropout(x, 1.0, true), itraj::Error);
  EXPECT_THROW((void)apply_dropout(x, -0.1, true), itraj::Error);
}

TEST(Dropout, StockDropoutScopeGivesAtensDraws) {
  const Tensor x = torch::rand({300}) + 0.5;
  torch::manual_seed(9);
  const Tensor stock = torch::dropout(x, 0.2, true);
  {
    const StockDropoutScope outer;
    {
      const StockDropoutScope inner;
      torch::manual_seed(9);
      EXPECT_TRUE(torch::equal(apply_dropout(x, 0.2, true), stock));
    }
    torch::manual_seed(9);
    EXPECT_TRUE(torch::equal(apply_dropout(x, 0.2, true), stock)) << "the outer scope still holds";
  }
  torch::manual_seed(9);
  EXPECT_FALSE(torch::equal(apply_dropout(x, 0.2, true), stock)) << "out of every scope: the counter-based masks";
}

}  // namespace
}  // namespace itraj::model
