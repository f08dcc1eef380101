// Tensor comparison for the model tests: max |a - b| <= rel_tol * max |b|, the shapes equal, and a
// reference that is not all zeros (a comparison with zeros would prove nothing).
#pragma once

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <string>

namespace itraj::test {

inline void expect_close(const torch::Tensor& a, const torch::Tensor& b, const std::string& what,
                         double rel_tol = 1e-5) {
  ASSERT_TRUE(a.defined() && b.defined()) << what;
  ASSERT_EQ(a.sizes(), b.sizes()) << what;
  const double scale = b.abs().max().item<double>();
  const double diff = (a - b).abs().max().item<double>();
  EXPECT_GT(scale, 0.0) << what << ": the reference is all zeros, the comparison would prove nothing";
  EXPECT_LE(diff, rel_tol * scale) << what << ": max |diff| " << diff << ", max |reference| " << scale;
}

}  // namespace itraj::test
