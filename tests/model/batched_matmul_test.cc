// model/batched_matmul.h against torch::baddbmm / torch::bmm with autograd: outputs and the
// gradients of every operand, for per-item and shared (2-D) left operands, broadcast biases,
// transposed views, operands BLAS cannot read as they are, size-1 and empty dimensions, float64,
// 1, 2 and 3 threads; an item's result whatever the thread count; NaN through the products;
// the fallback for other dtypes; and its shape errors.
#include <gtest/gtest.h>

#include <ATen/Parallel.h>

#include <limits>
#include <string>
#include <vector>

#include "interacttraj/core/error.h"
#include "expect_close.h"
#include "interacttraj/model/batched_matmul.h"

namespace itraj::model {
namespace {

using torch::Tensor;

using test::expect_close;  // max |a - b| <= 1e-5 * max |b|

struct Case {
  std::string name;
  Tensor a, b, bias;  // bias may be undefined
};

// The output and the gradients of a, b (and bias) of sum(f(a, b, bias) * upstream), on fresh leaves.
std::vector<Tensor> run(const Case& c, bool ours, const Tensor& upstream) {
  const Tensor a = c.a.detach().clone().requires_grad_(true), b = c.b.detach().clone().requires_grad_(true);
  const Tensor bias = c.bias.defined() ? c.bias.detach().clone().requires_grad_(true) : Tensor();
  Tensor out;
  if (ours) {
    out = batched_matmul(a, b, bias);
  } else {
    const Tensor a3 = a.dim() == 2 ? a.unsqueeze(0).expand({b.size(0), a.size(0), a.size(1)}) : a;
    out = bias.defined() ? torch::baddbmm(bias, a3, b) : torch::bmm(a3, b);
  }
  (out * upstream).sum().backward();
  std::vector<Tensor> r{out.detach(), a.grad(), b.grad()};
  if (bias.defined()) r.push_back(bias.grad());
  return r;
}

std::vector<Case> cases() {
  torch::manual_seed(7);
  std::vector<Case> out;
  // The attention's scores: q [BH, L, d] by k^T, k a transposed view, with a key-padding bias [BH, 1, S].
  out.push_back(
      {"scores", torch::randn({12, 5, 8}), torch::randn({12, 9, 8}).transpose(1, 2), torch::randn({12, 1, 9})});
  // The attention's values: weights [BH, L, S] by v [BH, S, d], no bias.
  out.push_back({"values", torch::randn({12, 5, 9}), torch::randn({12, 9, 8}), Tensor()});
  // The map keys and values: one weight [2E, E] for every item, by memory^T, bias [1, 2E, 1].
  out.push_back(
      {"shared weight", torch::randn({6, 4}), torch::randn({5, 7, 4}).transpose(1, 2), torch::randn({1, 6, 1})});
  // A shared operand that is itself a transposed view, and an odd item count for the thread split.
  out.push_back({"shared transposed", torch::randn({4, 6}).t(), torch::randn({3, 4, 2}), Tensor()});
  // One item.
  out.push_back({"one item", torch::randn({1, 3, 4}), torch::randn({1, 4, 5}), torch::randn({3, 5})});
  // Operands with no unit stride in their item matrices (every other row and column): copied first.
  out.push_back({"strided", torch::randn({4, 6, 10}).slice(1, 0, 6, 2).slice(2, 0, 10, 2),
                 torch::randn({4, 10, 8}).slice(1, 0, 10, 2).slice(2, 0, 8, 2), Tensor()});
  // Size-1 rows and columns (their strides are arbitrary), and a single-row shared operand.
  out.push_back({"size-1 dims", torch::randn({5, 1, 3}), torch::randn({5, 3, 7}).slice(2, 0, 1), torch::randn({1})});
  out.push_back({"shared row", torch::randn({1, 3}), torch::randn({6, 3, 2}), Tensor()});
  // Double precision, and enough items (9) to split unevenly over 2 and 3 threads.
  out.push_back({"float64", torch::randn({9, 4, 5}, torch::kFloat64), torch::randn({9, 5, 3}, torch::kFloat64),
                 torch::randn({9, 4, 1}, torch::kFloat64)});
  out.push_back({"float64 shared", torch::randn({4, 5}, torch::kFloat64),
                 torch::randn({9, 3, 5}, torch::kFloat64).transpose(1, 2), Tensor()});
  return out;
}

class BatchedMatmulThreads : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    saved_ = at::get_num_threads();
    at::set_num_threads(GetParam());
  }
  void TearDown() override { at::set_num_threads(saved_); }
  int saved_ = 1;
};

TEST_P(BatchedMatmulThreads, MatchesBaddbmmAndItsGradients) {
  for (const Case& c : cases()) {
    const int64_t B = c.b.size(0), M = c.a.size(-2), N = c.b.size(2);
    const Tensor upstream = torch::randn({B, M, N}, c.b.options());
    const std::vector<Tensor> ours = run(c, true, upstream), stock = run(c, false, upstream);
    ASSERT_EQ(ours.size(), stock.size()) << c.name;
    EXPECT_TRUE(ours[0].is_contiguous()) << c.name;
    const char* names[] = {"output", "gradient of a", "gradient of b", "gradient of the bias"};
    for (size_t i = 0; i < ours.size(); ++i) expect_close(ours[i], stock[i], c.name + ": " + names[i]);
  }
}

TEST_P(BatchedMatmulThreads, OnlyTheOperandsThatNeedAGradientGetOne) {
  const Tensor a = torch::randn({2, 3, 4}), b = torch::randn({2, 4, 5}).requires_grad_(true);
  const Tensor out = batched_matmul(a, b);
  out.sum().backward();
  EXPECT_FALSE(a.grad().defined());
  ASSERT_TRUE(b.grad().defined());
  // d sum(a b) / db[i] = a[i]^T 1.
  expect_close(b.grad(), torch::bmm(a.transpose(1, 2), torch::ones({2, 3, 5})), "gradient of b alone");
}

INSTANTIATE_TEST_SUITE_P(Threads, BatchedMatmulThreads, ::testing::Values(1, 2, 3));

// Each item is one BLAS call on one thread: its result is the same bits at every thread count
// (the per-item products; a shared operand's summed gradient is split by thread count, so it is
// only close).
TEST(BatchedMatmul, AnItemsResultDoesNotDependOnTheThreadCount) {
  ASSERT_TRUE(batched_matmul_uses_blas()) << "this LibTorch's BLAS has no sgemm_ / dgemm_";
  torch::manual_seed(11);
  const Tensor a = torch::randn({8, 32, 64}), b = torch::randn({8, 64, 96}), bias = torch::randn({8, 1, 96});
  const int saved = at::get_num_threads();
  std::vector<Tensor> outs;
  for (int t : {1, 2, 4}) {
    at::set_num_threads(t);
    outs.push_back(batched_matmul(a, b, bias));
  }
  at::set_num_threads(saved);
  EXPECT_TRUE(torch::equal(outs[0], outs[1]));
  EXPECT_TRUE(torch::equal(outs[0], outs[2]));
}

// A NaN or an infinity in an operand reaches the items it belongs to, and only those (the output
// is written, not accumulated onto uninitialised memory).
TEST(BatchedMatmul, NonFiniteValuesStayInTheirItems) {
  Tensor a = torch::ones({4, 3, 5});
  a[1][2][0] = std::numeric_limits<float>::quiet_NaN();
  const Tensor out = batched_matmul(a, torch::ones({4, 5, 2}));
  EXPECT_TRUE(torch::isnan(out[1][2]).all().item<bool>());
  EXPECT_EQ(torch::isnan(out).sum().item<int64_t>(), 2);
  EXPECT_TRUE(torch::equal(out[0], torch::full({3, 2}, 5.0f)));
}

TEST(BatchedMatmul, AnEmptyContractionIsTheBias) {
  const Tensor bias = torch::randn({2, 3, 1});
  EXPECT_TRUE(
      torch::equal(batched_matmul(torch::randn({2, 3, 0}), torch::randn({2, 0, 4}), bias), bias.expand({2, 3, 4})));
  EXPECT_TRUE(torch::equal(batched_matmul(torch::randn({2, 3, 0}), torch::randn({2, 0, 4})), torch::zeros({2, 3, 4})));
}

// Dtypes BLAS does not take here go to torch::bmm, with its autograd.
TEST(BatchedMatmul, OtherDtypesUseTheStockProduct) {
  const Tensor a = torch::randint(0, 5, {3, 2, 4}, torch::kInt64), b = torch::randint(0, 5, {3, 4, 2}, torch::kInt64);
  EXPECT_TRUE(torch::equal(batched_matmul(a, b), torch::bmm(a, b)));
}

TEST(BatchedMatmul, WithoutGradientsIsTheBatchedProduct) {
  torch::NoGradGuard no_grad;
  const Tensor a = torch::randn({4, 3, 6}), b = torch::randn({4, 6, 2}), bias = torch::randn({1, 3, 1});
  expect_close(batched_matmul(a, b, bias), torch::baddbmm(bias, a, b), "no-grad forward");
}

TEST(BatchedMatmul, ShapesThatDoNotMultiplyAreAnError) {
  EXPECT_THROW((void)batched_matmul(torch::randn({2, 3, 4}), torch::randn({2, 5, 6})), itraj::Error);
  EXPECT_THROW((void)batched_matmul(torch::randn({2, 3, 4}), torch::randn({3, 4, 6})), itraj::Error);
  EXPECT_THROW((void)batched_matmul(torch::randn({3, 4}), torch::randn({4, 6})), itraj::Error);
}

}  // namespace
}  // namespace itraj::model
