// Batched matrix products whose batch items are spread over the intra-op threads, each item one
// BLAS call on one thread (docs/performance.md, "Decoder training step", round 4).
//
// ATen's CPU bmm / baddbmm run their items one after the other, each item a select of the three
// operands and one BLAS call that OpenBLAS threads itself. At the decoder's attention shapes
// ([64, 32, 384] by [64, 384, 64]: one item is 1.6 MFLOP) that threading gives nothing: at 2
// threads such a bmm ran at 57-66 GFLOP/s, below its 84-90 at 1 thread (this machine,
// 2026-12-22). Here the items are split over at::parallel_for's threads and each item is one
// direct call of the BLAS that LibTorch itself calls (`sgemm_` / `dgemm_`, looked up in the
// process); inside the parallel region the OpenMP OpenBLAS that Debian's LibTorch uses runs it
// single-threaded. The same shapes then ran at 173-185 GFLOP/s at 2 threads, and the map's
// [16, 512, 384] by [16, 384, 256] products at 217 instead of 166-183. Forward and backward (a
// torch::autograd::Function) are both products of this kind, and each item's product is the
// same BLAS call whatever the thread count, so the result of an item does not depend on it.
//
// Shapes: a [B, M, K] or [M, K] (one matrix shared by every item, as an expanded weight: its
// gradient is summed over the items without a [B, M, K] intermediate, one partial sum per
// thread, added in order), b [B, K, N], bias broadcastable to [B, M, N] or undefined; the result
// is [B, M, N], contiguous. Any strides whose item matrices have a unit stride in one dimension
// (the transposed views of the attention's keys and values included); other operands are copied
// first. float32 and float64 on the CPU. Other dtypes and devices, sizes beyond the BLAS's 32-bit
// integers, and a process without `sgemm_` (a LibTorch built on MKL) use torch::baddbmm /
// torch::bmm with their own autograd.
#pragma once

#include <torch/torch.h>

namespace itraj::model {

/// bias + a[i] b[i] for every item i (a 2-D: a b[i]), autograd-aware (gradients for a, b and
/// bias). torch::baddbmm(bias, a, b) / torch::bmm(a, b) up to the order of the float sums.
[[nodiscard]] torch::Tensor batched_matmul(const torch::Tensor& a, const torch::Tensor& b,
                                           const torch::Tensor& bias = {});

/// Whether batched_matmul() runs its own item-parallel products here (false: the stock fallback).
[[nodiscard]] bool batched_matmul_uses_blas();

}  // namespace itraj::model
