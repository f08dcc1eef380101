// libFuzzer target: arbitrary bytes through the TFRecord reader and the WOMD Scenario -> Scene
// conversion. The first input byte picks the route (so one corpus covers all three):
//   byte % 3 == 0: the rest is a TFRecord file, read from a seekable in-memory stream; every
//                  record that comes out is converted;
//   byte % 3 == 1: the rest is one Scenario payload, converted directly (skips the CRC gate);
//   byte % 3 == 2: as 0, from a stream that cannot seek (the reader's "size unknown" path).
// itraj::Error is the documented answer to bad input and is swallowed; anything else (a crash,
// an ASan report, another exception, a broken reader invariant) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <streambuf>
#include <string>

#include "interacttraj/core/error.h"
#include "interacttraj/sources/tfrecord.h"
#include "interacttraj/sources/womd_reader.h"

namespace {

class NoSeekBuf : public std::streambuf {
 public:
  explicit NoSeekBuf(std::string s) : s_(std::move(s)) {
    char* b = s_.empty() ? nullptr : &s_[0];
    setg(b, b, b + s_.size());
  }

 private:
  std::string s_;
};
class NoSeekStream : public std::istream {
 public:
  explicit NoSeekStream(std::string s) : std::istream(nullptr), buf_(std::move(s)) { rdbuf(&buf_); }

 private:
  NoSeekBuf buf_;
};

void check(bool ok) {
  if (!ok) std::abort();  // a reader invariant broke: let libFuzzer record the input
}

void convert(const std::string& payload, int64_t offset) {
  try {
    const itraj::scene::Scene s = itraj::sources::convert_womd_scenario(payload, "fuzz", offset);
    check(s.num_steps > 0 && static_cast<size_t>(s.num_steps) == s.signals.size());
    check(s.ego_index >= 0 && static_cast<size_t>(s.ego_index) < s.agents.size());
  } catch (const itraj::Error&) {
  }
}

void read_stream(std::unique_ptr<std::istream> in, size_t size) {
  itraj::sources::TfRecordReader reader(std::move(in), "fuzz");
  int64_t last_end = 0;
  for (;;) {
    itraj::sources::TfRecordResult r = reader.next();
    if (r.is_end()) break;
    if (r.is_issue()) {
      check(r.issue.offset == last_end);
      (void)r.issue.message();
      if (r.issue.stops_file) {
        check(reader.next().is_end());
        break;
      }
      check(reader.position() > last_end);
      last_end = reader.position();
      continue;
    }
    check(r.record.offset == last_end);
    last_end = r.record.offset + 16 + static_cast<int64_t>(r.record.data.size());
    check(static_cast<size_t>(last_end) <= size && reader.position() == last_end);
    convert(r.record.data, r.record.offset);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const int route = data[0] % 3;
  std::string body(reinterpret_cast<const char*>(data + 1), size - 1);
  const size_t n = body.size();
  switch (route) {
    case 0:
      read_stream(std::make_unique<std::istringstream>(std::move(body)), n);
      break;
    case 1:
      convert(body, 0);
      break;
    default:
      read_stream(std::make_unique<NoSeekStream>(std::move(body)), n);
      break;
  }
  return 0;
}
