// CRC-32C against published check values and a bit-at-a-time reference; the TFRecord reader on
// hand-framed streams (records, offsets, every corruption it must report and what follows it).
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include "interacttraj/core/error.h"
#include "interacttraj/sources/crc32c.h"
#include "interacttraj/sources/tfrecord.h"
#include "test_util/paths.h"

namespace itraj::sources {
namespace {

// The definition, one bit at a time (reflected polynomial 0x82F63B78, init/xorout ~0): an
// independent reference for the sliced table implementation.
uint32_t crc32c_bitwise(const std::string& s) {
  uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : s) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
  }
  return ~c;
}

std::string le(uint64_t v, int bytes) {
  std::string s;
  for (int i = 0; i < bytes; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  return s;
}

// Our own TFRecord framing of one payload, written from the format description.
std::string frame(const std::string& payload) {
  const std::string len = le(payload.size(), 8);
  return len + le(mask_crc(crc32c_bitwise(len)), 4) + payload + le(mask_crc(crc32c_bitwise(payload)), 4);
}

std::vector<TfRecordResult> read_all(std::unique_ptr<std::istream> in) {
  TfRecordReader reader(std::move(in), "mem.tfrecord");
  std::vector<TfRecordResult> out;
  for (;;) {
    TfRecordResult r = reader.next();
    if (r.is_end()) break;
    out.push_back(std::move(r));
    EXPECT_LT(out.size(), 100u) << "reader does not terminate";
    if (out.size() >= 100) break;
  }
  // Once ended, it stays ended.
  EXPECT_TRUE(reader.next().is_end());
  return out;
}

std::vector<TfRecordResult> read_all(const std::string& bytes) {
  return read_all(std::make_unique<std::istringstream>(bytes));
}

// A stream that cannot seek or tell: exercises the reader's "size unknown" path.
class NoSeekBuf : public std::streambuf {
 public:
  explicit NoSeekBuf(std::string s) : s_(std::move(s)) { setg(&s_[0], &s_[0], &s_[0] + s_.size()); }

 private:
  std::string s_;
};
class NoSeekStream : public std::istream {
 public:
  explicit NoSeekStream(std::string s) : std::istream(nullptr), buf_(std::move(s)) { rdbuf(&buf_); }

 private:
  NoSeekBuf buf_;
};

TEST(Crc32c, MatchesTheStandardCheckValue) {
  EXPECT_EQ(crc32c("123456789"), 0xE3069283u);
  EXPECT_EQ(crc32c(""), 0u);
}

TEST(Crc32c, MatchesTheIscsiTestVectors) {
  // RFC 3720 appendix B.4: 32 bytes of 0x00, of 0xFF, and 0x00..0x1F ascending.
  EXPECT_EQ(crc32c(std::string(32, '\0')), 0x8A9136AAu);
  EXPECT_EQ(crc32c(std::string(32, '\xFF')), 0x62A8AB43u);
  std::string asc;
  for (int i = 0; i < 32; ++i) asc.push_back(static_cast<char>(i));
  EXPECT_EQ(crc32c(asc), 0x46DD794Eu);
}

TEST(Crc32c, AgreesWithTheBitwiseDefinitionAndExtends) {
  // Lengths 0..99 cover the 8-byte sliced loop and every tail length.
  std::string s;
  uint32_t x = 12345;
  for (int n = 0; n < 100; ++n) {
    EXPECT_EQ(crc32c(s), crc32c_bitwise(s)) << "length " << n;
    for (size_t cut = 0; cut <= s.size(); cut += 7) {
      EXPECT_EQ(crc32c_extend(crc32c(s.data(), cut), s.data() + cut, s.size() - cut), crc32c(s));
    }
    x = x * 1103515245u + 12345u;
    s.push_back(static_cast<char>(x >> 16));
  }
}

TEST(Crc32c, MaskIsTheTfRecordRotationAndInverts) {
  EXPECT_EQ(mask_crc(0), 0xA282EAD8u);
  // 1 rotated right by 15 is 1 << 17 = 0x20000; plus the constant.
  EXPECT_EQ(mask_crc(1), 0x20000u + 0xA282EAD8u);
  for (uint32_t c : {0u, 1u, 0xE3069283u, 0xFFFFFFFFu, 0x80000000u}) EXPECT_EQ(unmask_crc(mask_crc(c)), c);
}

TEST(TfRecordReader, YieldsRecordsWithTheirOffsets) {
  const std::string a = "", b = "hello", c(3000000, 'z');  // c spans several 1 MiB chunks
  const auto rs = read_all(frame(a) + frame(b) + frame(c));
  ASSERT_EQ(rs.size(), 3u);
  for (const auto& r : rs) ASSERT_TRUE(r.is_record()) << r.issue.message();
  EXPECT_EQ(rs[0].record.offset, 0);
  EXPECT_EQ(rs[1].record.offset, 16);  // 12 + 0 + 4
  EXPECT_EQ(rs[2].record.offset, 16 + 12 + 5 + 4);
  EXPECT_EQ(rs[0].record.data, a);
  EXPECT_EQ(rs[1].record.data, b);
  EXPECT_EQ(rs[2].record.data, c);
}

TEST(TfRecordReader, ReadsTheSameFromANonSeekableStream) {
  const std::string c(2500000, 'q');
  const auto rs = read_all(std::make_unique<NoSeekStream>(frame("x") + frame(c)));
  ASSERT_EQ(rs.size(), 2u);
  ASSERT_TRUE(rs[1].is_record());
  EXPECT_EQ(rs[1].record.offset, 17);
  EXPECT_EQ(rs[1].record.data, c);
}

TEST(TfRecordReader, EmptyStreamHasNoRecords) { EXPECT_TRUE(read_all(std::string()).empty()); }

TEST(TfRecordReader, BadPayloadCrcSkipsOnlyThatRecord) {
  std::string bytes = frame("first") + frame("second");
  bytes[12 + 2] ^= 0x01;  // a payload byte of record 0
  const auto rs = read_all(bytes);
  ASSERT_EQ(rs.size(), 2u);
  ASSERT_TRUE(rs[0].is_issue());
  EXPECT_EQ(rs[0].issue.problem, TfRecordProblem::kBadDataCrc);
  EXPECT_EQ(rs[0].issue.offset, 0);
  EXPECT_FALSE(rs[0].issue.stops_file);
  EXPECT_NE(rs[0].issue.message().find("mem.tfrecord: record at byte 0: bad payload CRC"), std::string::npos)
      << rs[0].issue.message();
  ASSERT_TRUE(rs[1].is_record());
  EXPECT_EQ(rs[1].record.offset, 12 + 5 + 4);
  EXPECT_EQ(rs[1].record.data, "second");
}

TEST(TfRecordReader, BadStoredPayloadCrcIsReportedToo) {
  std::string bytes = frame("first") + frame("second");
  bytes[12 + 5 + 1] ^= 0x40;  // the stored payload CRC of record 0
  const auto rs = read_all(bytes);
  ASSERT_EQ(rs.size(), 2u);
  EXPECT_EQ(rs[0].issue.problem, TfRecordProblem::kBadDataCrc);
  EXPECT_TRUE(rs[1].is_record());
}

TEST(TfRecordReader, BadLengthCrcStopsTheFile) {
  for (int pos : {0, 9}) {  // a length byte, a byte of the stored length CRC
    std::string bytes = frame("first") + frame("second");
    bytes[21 + pos] ^= 0x01;  // record 1's header (starts at 12 + 5 + 4 = 21)
    const auto rs = read_all(bytes);
    ASSERT_EQ(rs.size(), 2u) << "pos " << pos;
    EXPECT_TRUE(rs[0].is_record());
    ASSERT_TRUE(rs[1].is_issue());
    EXPECT_EQ(rs[1].issue.problem, TfRecordProblem::kBadLengthCrc);
    EXPECT_EQ(rs[1].issue.offset, 21);
    EXPECT_TRUE(rs[1].issue.stops_file);
  }
}

TEST(TfRecordReader, TruncatedHeaderIsReported) {
  const std::string bytes = frame("first") + frame("second").substr(0, 7);
  const auto rs = read_all(bytes);
  ASSERT_EQ(rs.size(), 2u);
  EXPECT_EQ(rs[1].issue.problem, TfRecordProblem::kTruncatedHeader);
  EXPECT_EQ(rs[1].issue.offset, 21);
  EXPECT_NE(rs[1].issue.detail.find("7 of the 12"), std::string::npos) << rs[1].issue.detail;
}

TEST(TfRecordReader, TruncatedPayloadOrCrcIsReportedOnBothStreamKinds) {
  const std::string full = frame("abcdefgh");  // 12 + 8 + 4 = 24 bytes
  for (size_t keep : {13u, 19u, 20u, 23u}) {   // inside the payload, or inside its CRC
    for (bool seekable : {true, false}) {
      std::unique_ptr<std::istream> in;
      if (seekable) {
        in = std::make_unique<std::istringstream>(full.substr(0, keep));
      } else {
        in = std::make_unique<NoSeekStream>(full.substr(0, keep));
      }
      const auto rs = read_all(std::move(in));
      ASSERT_EQ(rs.size(), 1u);
      EXPECT_EQ(rs[0].issue.problem, TfRecordProblem::kTruncatedRecord) << keep << " " << seekable;
      EXPECT_TRUE(rs[0].issue.stops_file);
    }
  }
}

TEST(TfRecordReader, HugeLengthWithAValidCrcIsATruncationNotAnAllocation) {
  // A CRC-valid header announcing 2^60 bytes followed by 10 bytes: must report, not allocate.
  const std::string len = le(uint64_t{1} << 60, 8);
  const std::string bytes = len + le(mask_crc(crc32c(len)), 4) + std::string(10, 'a');
  for (bool seekable : {true, false}) {
    std::unique_ptr<std::istream> in;
    if (seekable)
      in = std::make_unique<std::istringstream>(bytes);
    else
      in = std::make_unique<NoSeekStream>(bytes);
    const auto rs = read_all(std::move(in));
    ASSERT_EQ(rs.size(), 1u);
    EXPECT_EQ(rs[0].issue.problem, TfRecordProblem::kTruncatedRecord);
  }
}

TEST(TfRecordReader, OpensFilesAndNamesThem) {
  const std::string dir = test::make_temp_dir("tfrecord");
  const std::string path = dir + "/two.tfrecord";
  {
    std::ofstream f(path, std::ios::binary);
    f << frame("one") << frame("two").substr(0, 14);
  }
  TfRecordReader reader(path);
  TfRecordResult r0 = reader.next();
  ASSERT_TRUE(r0.is_record());
  EXPECT_EQ(r0.record.data, "one");
  EXPECT_EQ(reader.position(), 19);
  TfRecordResult r1 = reader.next();
  ASSERT_TRUE(r1.is_issue());
  EXPECT_EQ(r1.issue.file, path);
  EXPECT_EQ(r1.issue.offset, 19);
  EXPECT_EQ(r1.issue.problem, TfRecordProblem::kTruncatedRecord);
  EXPECT_TRUE(reader.next().is_end());
}

TEST(TfRecordReader, MissingFileThrows) { EXPECT_THROW(TfRecordReader("/nonexistent/dir/x.tfrecord"), itraj::Error); }

}  // namespace
}  // namespace itraj::sources
