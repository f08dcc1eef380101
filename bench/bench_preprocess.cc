// Preprocess throughput against a read-only baseline, measured in the same run:
//   baseline  read + CRC-check + protobuf-parse + convert to Scene (no windowing, no writing)
//   full      the above + windowing + HDF5 shard writing (dataprep::preprocess, one thread)
// and the shard's bytes per scene against the raw record's bytes.
//
//   build/bin/bench_preprocess [--repeat N] [--copies K] [--stride-s S] [--level L] FILE.tfrecord...
// --level: the shards' deflate level (preprocess's default is 4).
// --copies K first writes a scratch file holding every record of the inputs K times (so that a
// one-record fixture becomes a file of realistic size: shard creation is then amortised).
// Prints one line per figure; docs/performance.md quotes them.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "interacttraj/io/shard.h"
#include "interacttraj/dataprep/preprocess.h"
#include "interacttraj/sources/tfrecord.h"
#include "interacttraj/sources/womd_reader.h"
#include "bench_args.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  int repeat = 20, copies = 1, level = 4;
  double stride_s = 5.0;
  std::vector<std::string> files;
  itraj::bench::Args args("bench_preprocess", argc, argv);
  for (; args.more(); args.step()) {
    if (args.is("--repeat")) {
      repeat = args.int_value(1);
    } else if (args.is("--copies")) {
      copies = args.int_value(1);
    } else if (args.is("--level")) {
      level = args.int_value(0);
    } else if (args.is("--stride-s")) {
      stride_s = args.double_value();
    } else if (args.is("--help")) {
      std::printf("usage: bench_preprocess [--repeat N] [--copies K] [--stride-s S] [--level L] FILE.tfrecord...\n");
      return 0;
    } else if (args.arg()[0] == '-') {
      args.unknown("see --help");
    } else {
      files.emplace_back(args.arg());
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "bench_preprocess: give at least one WOMD .tfrecord file (--help)\n");
    return 1;
  }
  const fs::path out = fs::temp_directory_path() / ("itraj-bench-" + std::to_string(getpid()));
  fs::create_directories(out);
  if (copies > 1) {
    // Re-frame every record K times into one scratch file (same bytes, same CRCs).
    const std::string big = (out / "copies.tfrecord").string();
    std::ofstream dst(big, std::ios::binary);
    for (int c = 0; c < copies; ++c) {
      for (const auto& f : files) {
        std::ifstream src(f, std::ios::binary);
        dst << src.rdbuf();
      }
    }
    files = {big};
  }
  int64_t bytes = 0;
  for (const auto& f : files) bytes += static_cast<int64_t>(fs::file_size(f));

  // Baseline: read, CRC-check, parse, convert.
  int64_t records = 0;
  const auto b0 = Clock::now();
  for (int r = 0; r < repeat; ++r) {
    for (const auto& f : files) {
      itraj::sources::WomdFileReader reader(f);
      while (auto rec = reader.next()) records += rec->ok() ? 1 : 0;
    }
  }
  const double base_s = std::chrono::duration<double>(Clock::now() - b0).count();

  // Full preprocess into a scratch directory.
  int64_t full_records = 0, windows = 0;
  const auto f0 = Clock::now();
  for (int r = 0; r < repeat; ++r) {
    itraj::dataprep::PreprocessOptions o;
    o.source = "womd";
    o.inputs = files;
    o.output_dir = (out / std::to_string(r)).string();
    o.window.stride_s = stride_s;
    o.compression_level = level;
    const auto res = itraj::dataprep::preprocess(o);
    full_records += res.records_read;
    windows += res.scenes_written;
  }
  const double full_s = std::chrono::duration<double>(Clock::now() - f0).count();
  int64_t shard_bytes = 0;
  for (const auto& e : fs::directory_iterator(out / "0")) {
    if (e.path().extension() == ".h5") shard_bytes += static_cast<int64_t>(e.file_size());
  }
  const double mb = static_cast<double>(bytes) * repeat / 1e6;
  std::printf("input: %zu file(s), %lld bytes, %lld record(s) per pass, %d passes\n", files.size(),
              static_cast<long long>(bytes), static_cast<long long>(records / repeat), repeat);
  std::printf("baseline read+crc+parse+convert: %.1f records/s, %.1f MB/s\n", records / base_s, mb / base_s);
  std::printf("preprocess (windows+shards, 1 thread): %.1f records/s, %.1f MB/s, %.1f windows/s\n",
              full_records / full_s, mb / full_s, windows / full_s);
  const int64_t w_per_pass = windows / repeat;
  if (w_per_pass > 0) {
    std::printf("shard bytes per window: %.0f (raw bytes per record: %.0f; %lld windows per record)\n",
                static_cast<double>(shard_bytes) / w_per_pass, static_cast<double>(bytes) / (records / repeat),
                static_cast<long long>(w_per_pass / std::max<int64_t>(1, records / repeat)));
  }
  fs::remove_all(out);
  return 0;
}
