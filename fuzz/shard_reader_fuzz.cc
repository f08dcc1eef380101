// libFuzzer target for the shard reader (io/shard.h): arbitrary bytes are written to a temporary
// file (on /dev/shm when it exists, else $TMPDIR or /tmp; one file per process, rewritten for each
// input) and opened with ShardReader, the public API that `evaluate`, `codes`, `train` and the
// loader use; then every scene (the first 16) is read. A file rather than an HDF5 file image in
// memory (H5Pset_fapl_core + H5Pset_file_image): ShardReader takes a path and opens it with the
// default (sec2) driver, so a file goes through exactly what a user's shard goes through, with no
// fuzz-only entry point in the library; on tmpfs the write costs microseconds.
// itraj::Error is the documented answer to bad input and is swallowed; anything else (a crash,
// an ASan report, another exception, a broken reader invariant) is a finding. The invariants:
// num_scenes() >= 0; read(-1) and read(num_scenes()) throw itraj::Error; a scene that read()
// returns has num_steps > 0 and passes scene::validate.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include "interacttraj/core/error.h"
#include "interacttraj/io/shard.h"
#include "interacttraj/scene/scene.h"

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "shard_reader_fuzz: %s: %s\n", what, detail.c_str());
  std::abort();
}

const std::string& temp_path() {
  static const std::string path = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : (tmp != nullptr ? tmp : "/tmp");
    return dir + "/shard_reader_fuzz-" + std::to_string(getpid()) + ".h5";
  }();
  return path;
}

// read(i) for an index outside [0, n) must be refused with itraj::Error.
void expect_refused(const itraj::io::ShardReader& r, int64_t i) {
  try {
    (void)r.read(i);
  } catch (const itraj::Error&) {
    return;
  }
  finding("read() accepted an index outside [0, num_scenes())", std::to_string(i));
}

void read_shard(const std::string& path) {
  const itraj::io::ShardReader r(path);
  const int64_t n = r.num_scenes();
  if (n < 0) finding("num_scenes() < 0", std::to_string(n));
  expect_refused(r, -1);
  expect_refused(r, n);
  for (int64_t i = 0; i < n && i < 16; ++i) {
    itraj::scene::Scene s;
    try {
      s = r.read(i);
    } catch (const itraj::Error&) {
      continue;  // a bad scene; the others may still be readable
    }
    if (s.num_steps <= 0) finding("read() returned a scene without steps", std::to_string(s.num_steps));
    try {
      itraj::scene::validate(s, "fuzz");
    } catch (const itraj::Error& e) {
      finding("read() returned a scene that scene::validate rejects", e.what());
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = temp_path();
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!f) finding("cannot write the temporary file", path);
  }
  try {
    read_shard(path);
  } catch (const itraj::Error&) {
  }
  return 0;
}
