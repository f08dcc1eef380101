// Streaming reader of TFRecord files (the container of WOMD scenario files), without TensorFlow.
//
// Framing of one record, all integers little-endian:
//   uint64 length | uint32 masked_crc32c(the 8 length bytes) | data[length] | uint32 masked_crc32c(data)
// (crc32c.h defines the mask). Files are not compressed (WOMD's are not).
//
// The reader streams: it holds one record in memory at a time, never the whole file, and it
// grows a record's buffer only as bytes actually arrive, so a corrupt length cannot make it
// allocate more than the file holds. Both CRCs of EVERY record are checked.
//
// Problems are reported, not thrown: next() returns a TfRecordIssue naming the file, the byte
// offset of the record's header and the reason, and the caller decides whether to log and go on.
// What happens after each problem:
//   * kBadDataCrc: the length was intact, so the framing is intact: the bad record is skipped and
//     the next call reads the record after it.
//   * kBadLengthCrc: the length cannot be trusted, so where the next record starts is unknown.
//     The reader does NOT scan for a plausible header (a false resync would yield garbage that
//     merely passes a 32-bit check); it reports the issue as `stops_file` and the next call
//     returns kEnd. The rest of the file is lost, and the issue says how many bytes that is
//     when the stream size is known.
//   * kTruncatedHeader / kTruncatedRecord: the file ends inside a header, a payload or the
//     payload CRC; reported as `stops_file`, then kEnd.
//   * kReadError: the stream failed (I/O error); `stops_file`, then kEnd.
// Only a file that cannot be opened throws (itraj::Error, in the constructor).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>

namespace itraj::sources {

/// One record's payload and where its header starts in the file.
struct TfRecord {
  int64_t offset = 0;  ///< byte offset of the record's 12-byte header from the start of the file
  std::string data;    ///< the payload (length bytes)
};

enum class TfRecordProblem : int8_t {
  kTruncatedHeader = 0,  ///< the file ends inside the 12-byte header
  kBadLengthCrc = 1,     ///< the length's CRC does not match: framing lost
  kTruncatedRecord = 2,  ///< the file ends inside the payload or its CRC
  kBadDataCrc = 3,       ///< the payload's CRC does not match: this record is skipped
  kReadError = 4,        ///< the stream reported an I/O error
};
[[nodiscard]] const char* to_string(TfRecordProblem p);

/// Why a record was not returned.
struct TfRecordIssue {
  std::string file;    ///< the file (or stream name) given to the reader
  int64_t offset = 0;  ///< byte offset of the header of the record concerned
  TfRecordProblem problem = TfRecordProblem::kReadError;
  std::string detail;       ///< e.g. "stored masked CRC 0x..., computed 0x..."
  bool stops_file = false;  ///< true: the reader cannot go on; the next call returns kEnd
  /// "<file>: record at byte <offset>: <problem>: <detail>[; rest of the file not read]"
  [[nodiscard]] std::string message() const;
};

/// What one call to TfRecordReader::next() produced.
struct TfRecordResult {
  enum class Kind : int8_t { kRecord = 0, kIssue = 1, kEnd = 2 };
  Kind kind = Kind::kEnd;
  TfRecord record;      ///< set when kind == kRecord
  TfRecordIssue issue;  ///< set when kind == kIssue
  [[nodiscard]] bool is_record() const { return kind == Kind::kRecord; }
  [[nodiscard]] bool is_issue() const { return kind == Kind::kIssue; }
  [[nodiscard]] bool is_end() const { return kind == Kind::kEnd; }
};

class TfRecordReader {
 public:
  /// Opens `path` for streaming. Throws itraj::Error when it cannot be opened.
  explicit TfRecordReader(const std::string& path);
  /// Reads from any stream (e.g. std::istringstream over bytes in memory); `name` stands for the
  /// file in issues. The stream should be at its beginning: offsets count from where it is.
  TfRecordReader(std::unique_ptr<std::istream> stream, std::string name);
  ~TfRecordReader();
  TfRecordReader(const TfRecordReader&) = delete;
  TfRecordReader& operator=(const TfRecordReader&) = delete;

  /// The next record, the issue of a record that could not be returned, or the end.
  /// After kEnd (or an issue with stops_file) every further call returns kEnd.
  [[nodiscard]] TfRecordResult next();

  [[nodiscard]] const std::string& name() const { return name_; }
  /// Byte offset where the next header is expected.
  [[nodiscard]] int64_t position() const { return offset_; }

 private:
  size_t read_up_to(char* out, size_t n);
  TfRecordResult fail(int64_t offset, TfRecordProblem problem, std::string detail, bool stops);

  std::unique_ptr<std::istream> in_;
  std::string name_;
  int64_t offset_ = 0;
  int64_t size_ = -1;  ///< total stream size when it could be determined, else -1
  bool done_ = false;
};

}  // namespace itraj::sources
