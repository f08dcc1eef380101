// Psi per window of a shard, for bench/bench_psi_before_after.sh. Uses only interfaces that every
// version of the library since Psi's lane index was written has had (io::ShardReader::read,
// codes::extract_codes, the code fields), so that one source builds against old and new trees.
//
//   psi_driver SHARD.h5 REPS [CODES.txt]
//
// Prints one line: the thread's CPU time per window in microseconds (REPS passes over every
// window of the shard), then a 64-bit FNV-1a hash of every code of every window, so that two
// builds can be checked for identical codes. CODES.txt gets the codes, a row a line.
#include <time.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <vector>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/io/shard.h"

namespace {

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Fnv {
  uint64_t h = 1469598103934665603ull;
  void add(int64_t v) {
    for (int b = 0; b < 8; ++b) {
      h ^= static_cast<uint64_t>(v >> (8 * b)) & 0xff;
      h *= 1099511628211ull;
    }
  }
  template <typename C>
  void add_all(const C& c, std::ofstream* out, const char* tag, int64_t window, size_t row) {
    add(static_cast<int64_t>(c.size()));
    for (const auto& v : c) add(static_cast<int64_t>(v));
    if (!out->is_open()) return;
    *out << window << ' ' << tag << row;
    for (const auto& v : c) *out << ' ' << v;
    *out << '\n';
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: psi_driver SHARD.h5 REPS [CODES.txt]\n");
    return 2;
  }
  try {
    const itraj::io::ShardReader reader(argv[1]);
    const int reps = std::atoi(argv[2]);
    if (reps < 1) {
      std::fprintf(stderr, "psi_driver: REPS must be >= 1, got '%s'\n", argv[2]);
      return 2;
    }
    std::vector<itraj::scene::Scene> windows;
    for (int64_t i = 0; i < reader.num_scenes(); ++i) windows.push_back(reader.read(i));
    if (windows.empty()) {
      std::fprintf(stderr, "psi_driver: %s holds no windows\n", argv[1]);
      return 2;
    }
    std::ofstream out;
    if (argc == 4) {
      out.open(argv[3]);
      if (!out) {
        std::fprintf(stderr, "psi_driver: cannot write %s\n", argv[3]);
        return 2;
      }
    }
    Fnv fnv;
    for (size_t w = 0; w < windows.size(); ++w) {  // warm-up pass, also the codes that are hashed
      const itraj::codes::SceneCodes c = itraj::codes::extract_codes(windows[w]);
      const auto iw = static_cast<int64_t>(w);
      fnv.add_all(c.map.to_array(), &out, "M", iw, 0);
      for (size_t i = 0; i < c.vehicles.size(); ++i) fnv.add_all(c.vehicles[i].to_array(), &out, "V", iw, i);
      for (size_t i = 0; i < c.interactions.size(); ++i) fnv.add_all(c.interactions[i].to_array(), &out, "I", iw, i);
    }
    const double t0 = thread_cpu_s();
    int64_t sink = 0;
    for (int r = 0; r < reps; ++r) {
      for (const auto& w : windows) sink += static_cast<int64_t>(itraj::codes::extract_codes(w).vehicles.size());
    }
    const double per_window_us = (thread_cpu_s() - t0) * 1e6 / (static_cast<double>(reps) * windows.size());
    std::printf("%.2f %016llx %lld\n", per_window_us, static_cast<unsigned long long>(fnv.h),
                static_cast<long long>(sink));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "psi_driver: %s\n", e.what());
    return 1;
  }
}
