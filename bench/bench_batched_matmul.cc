// model::batched_matmul against ATen's torch::bmm at the decoder's batched-product shapes.
//
//   build/bin/bench_batched_matmul [--threads-list 1,2] [--reps 10] [--rounds 5]
//
// For each thread count and each shape (the paper-size step's attention scores and values, the
// map keys and values, the segment logits), the forward product alone on random float32 operands:
// GFLOP/s of torch::bmm and of model::batched_matmul (best of --rounds rounds of --reps calls),
// and the largest difference of their results. docs/performance.md, "Decoder training step",
// round 4. Exit status: 0 when it ran, 2 on bad arguments.
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "bench_args.h"
#include "interacttraj/model/batched_matmul.h"

namespace {

using Clock = std::chrono::steady_clock;

// Best GFLOP/s of f over `rounds` rounds of `reps` calls.
template <typename F>
double gflops(double flop, int reps, int rounds, const F& f) {
  double best = 1e30;
  for (int r = 0; r <= rounds; ++r) {  // round 0 a warm-up
    const auto t0 = Clock::now();
    for (int k = 0; k < reps; ++k) (void)f();
    const double s = std::chrono::duration<double>(Clock::now() - t0).count() / reps;
    if (r > 0) best = std::min(best, s);
  }
  return flop / best / 1e9;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> threads_list = {1, 2};
  int reps = 10, rounds = 5;
  itraj::bench::Args args("bench_batched_matmul", argc, argv);
  for (; args.more(); args.step()) {
    if (args.is("--threads-list")) {
      threads_list = args.int_list(1);
    } else if (args.is("--reps")) {
      reps = args.int_value(1);
    } else if (args.is("--rounds")) {
      rounds = args.int_value(1);
    } else if (args.is("--help") || args.is("-h")) {
      std::printf("usage: bench_batched_matmul [--threads-list 1,2] [--reps 10] [--rounds 5]\n");
      return 0;
    } else {
      args.unknown("see --help");
    }
  }
  if (threads_list.empty() || reps < 1 || rounds < 1 ||
      std::any_of(threads_list.begin(), threads_list.end(), [](int t) { return t < 1; })) {
    std::fprintf(stderr, "bench_batched_matmul: --threads-list needs counts >= 1, --reps and --rounds >= 1\n");
    return 2;
  }
  // (items, M, K, N): the attention's scores and values (batch 16 x 4 heads, 32 vehicles, 384
  // segments, head width 64) and their backward shapes, the map keys and values (16 items, 2E =
  // 512, E = 256, 384 segments) and the segment logits.
  const int64_t shapes[][4] = {{64, 32, 64, 384},   {64, 32, 384, 64},   {64, 384, 32, 64},   {64, 64, 32, 384},
                               {16, 512, 256, 384}, {16, 512, 384, 256}, {16, 256, 512, 384}, {16, 384, 256, 32}};
  std::printf("model::batched_matmul against torch::bmm (float32, best of %d rounds x %d calls)%s\n", rounds, reps,
              itraj::model::batched_matmul_uses_blas() ? "" : " -- no sgemm_ in this process: the stock fallback");
  torch::manual_seed(1);
  for (int threads : threads_list) {
    at::set_num_threads(threads);
    std::printf("\n== %d intra-op thread(s) ==\n", at::get_num_threads());
    for (const auto& s : shapes) {
      const torch::Tensor a = torch::randn({s[0], s[1], s[2]}), b = torch::randn({s[0], s[2], s[3]});
      const double flop = 2.0 * static_cast<double>(s[0] * s[1] * s[2] * s[3]);
      const double diff = (itraj::model::batched_matmul(a, b) - torch::bmm(a, b)).abs().max().item<double>();
      const double stock = gflops(flop, reps, rounds, [&] { return torch::bmm(a, b); });
      const double ours = gflops(flop, reps, rounds, [&] { return itraj::model::batched_matmul(a, b); });
      std::printf(
          "  [%lld, %lld, %lld] by [%lld, %lld, %lld]: torch::bmm %6.1f GFLOP/s, batched_matmul %6.1f GFLOP/s"
          " (%.2fx), max |diff| %.2g\n",
          static_cast<long long>(s[0]), static_cast<long long>(s[1]), static_cast<long long>(s[2]),
          static_cast<long long>(s[0]), static_cast<long long>(s[2]), static_cast<long long>(s[3]), stock, ours,
          ours / stock, diff);
    }
  }
  return 0;
}
