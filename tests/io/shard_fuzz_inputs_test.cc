// Inputs found by fuzz/shard_reader_fuzz.cc (docs/fuzzing.md, "The shard reader"), kept gzipped
// in tests/data/io/: shards written by ShardWriter with bytes changed by the fuzzer. All four are
// HDF5's own behaviour on a damaged file, and ShardReader must answer each with an itraj::Error
// that names the file:
//   fuzz-h5dopen-leak.h5.gz           a damaged layout message: H5Dopen2 fails (and libhdf5 leaks
//                                     128 bytes on that error path);
//   fuzz-huge-metadata-malloc.h5.gz   a damaged metadata size: libhdf5 mallocs 72 PB, gets NULL
//                                     and H5Fopen fails (libhdf5 then prints "HDF5: infinite loop
//                                     closing library" at exit: its own state, no id of ours is
//                                     left open; the exit status stays 0).
//   fuzz-global-heap-hang.h5.gz       a damaged global heap collection: libhdf5 1.10.8 spins in
//                                     H5HG_read under H5Aread of a string attribute (over 90 s of
//                                     CPU, not ended). An HDF5 bug this project cannot fix; its
//                                     test is DISABLED_ until the HDF5 in use reads the file to an
//                                     error (run it with --gtest_also_run_disabled_tests).
//   fuzz-global-heap-overrun.h5.gz    a damaged global heap object size: libhdf5 1.10.8's H5HG_read
//                                     memcpys about 2^64 - 2^56 bytes (ASan: memcpy-param-overlap,
//                                     past a 4104-byte heap block), under the same H5Aread. Also
//                                     HDF5's; also DISABLED_. Without ASan the process dies of
//                                     SIGSEGV (g++ build, checked by hand).
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "interacttraj/core/error.h"
#include "interacttraj/io/shard.h"
#include "test_util/paths.h"

// Under AddressSanitizer (scripts/test.sh --sanitize), behave as glibc does for the absurd size
// the second input makes HDF5 ask for (NULL, not an abort; C++ new still aborts), and do not count
// the leak inside libhdf5 (HDF5's, not this project's). Unused in a build without ASan.
extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1"; }
extern "C" const char* __lsan_default_suppressions() { return "leak:libhdf5_serial.so\n"; }

namespace itraj::io {
namespace {

std::string gunzip_to_temp(const std::string& name) {
  const std::string src = test::source_dir() + "/tests/data/io/" + name + ".gz";
  gzFile gz = gzopen(src.c_str(), "rb");
  if (gz == nullptr) throw std::runtime_error("cannot open " + src);
  std::string bytes;
  std::vector<char> buf(1 << 16);
  int n = 0;
  while ((n = gzread(gz, buf.data(), static_cast<unsigned>(buf.size()))) > 0)
    bytes.append(buf.data(), static_cast<size_t>(n));
  gzclose(gz);
  if (n < 0) throw std::runtime_error("cannot gunzip " + src);
  const std::string path = test::make_temp_dir("shard-fuzz") + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// Opens the shard and reads every scene; returns the itraj::Error's message ("" when none).
std::string error_reading(const std::string& path) {
  try {
    const ShardReader r(path);
    for (int64_t i = 0; i < r.num_scenes(); ++i) (void)r.read(i);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ShardFuzzInputs, DamagedLayoutMessageIsAnError) {
  const std::string path = gunzip_to_temp("fuzz-h5dopen-leak.h5");
  const std::string e = error_reading(path);
  EXPECT_EQ(e.rfind("shard '" + path + "'", 0), 0u) << e;
}

TEST(ShardFuzzInputs, HugeMetadataSizeIsAnError) {
  const std::string path = gunzip_to_temp("fuzz-huge-metadata-malloc.h5");
  const std::string e = error_reading(path);
  EXPECT_EQ(e.rfind("shard '" + path + "'", 0), 0u) << e;
}

// Hangs with Debian's libhdf5 1.10.8 (see the top of the file).
TEST(ShardFuzzInputs, DISABLED_DamagedGlobalHeapIsAnError) {
  const std::string path = gunzip_to_temp("fuzz-global-heap-hang.h5");
  const std::string e = error_reading(path);
  EXPECT_EQ(e.rfind("shard '" + path + "'", 0), 0u) << e;
}

// Overruns a buffer inside Debian's libhdf5 1.10.8 (see the top of the file).
TEST(ShardFuzzInputs, DISABLED_DamagedGlobalHeapObjectSizeIsAnError) {
  const std::string path = gunzip_to_temp("fuzz-global-heap-overrun.h5");
  const std::string e = error_reading(path);
  EXPECT_EQ(e.rfind("shard '" + path + "'", 0), 0u) << e;
}

}  // namespace
}  // namespace itraj::io
