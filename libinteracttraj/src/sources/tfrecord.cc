#include "interacttraj/sources/tfrecord.h"

#include <algorithm>
#include <fstream>
#include <istream>
#include <utility>

#include "interacttraj/core/error.h"
#include "interacttraj/sources/crc32c.h"

namespace itraj::sources {
namespace {

constexpr size_t kHeaderBytes = 12;              // uint64 length + uint32 masked CRC of the length
constexpr size_t kFooterBytes = 4;               // uint32 masked CRC of the payload
constexpr size_t kChunkBytes = size_t{1} << 20;  // payloads grow by at most this per read

uint64_t load_le64(const char* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}
uint32_t load_le32(const char* p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

}  // namespace

const char* to_string(TfRecordProblem p) {
  switch (p) {
    case TfRecordProblem::kTruncatedHeader:
      return "truncated header";
    case TfRecordProblem::kBadLengthCrc:
      return "bad length CRC";
    case TfRecordProblem::kTruncatedRecord:
      return "truncated record";
    case TfRecordProblem::kBadDataCrc:
      return "bad payload CRC";
    case TfRecordProblem::kReadError:
      return "read error";
  }
  return "unknown problem";
}

std::string TfRecordIssue::message() const {
  std::string m =
      format("%s: record at byte %lld: %s", file.c_str(), static_cast<long long>(offset), to_string(problem));
  if (!detail.empty()) m += ": " + detail;
  if (stops_file) m += "; the rest of the file is not read";
  return m;
}

TfRecordReader::TfRecordReader(const std::string& path) : name_(path) {
  auto f = std::make_unique<std::ifstream>(path, std::ios::binary);
  ITRAJ_CHECK(f->is_open(), "%s: cannot open TFRecord file for reading", path.c_str());
  in_ = std::move(f);
  in_->seekg(0, std::ios::end);
  const std::streamoff end = in_->tellg();
  in_->seekg(0, std::ios::beg);
  if (end >= 0 && *in_) size_ = static_cast<int64_t>(end);
  in_->clear();
}

TfRecordReader::TfRecordReader(std::unique_ptr<std::istream> stream, std::string name)
    : in_(std::move(stream)), name_(std::move(name)) {
  ITRAJ_ASSERT(in_ != nullptr);
  const std::streamoff start = in_->tellg();
  if (start >= 0) {
    in_->seekg(0, std::ios::end);
    const std::streamoff end = in_->tellg();
    in_->seekg(start, std::ios::beg);
    if (end >= start && *in_) size_ = static_cast<int64_t>(end - start);
  }
  in_->clear();
}

TfRecordReader::~TfRecordReader() = default;

size_t TfRecordReader::read_up_to(char* out, size_t n) {
  in_->read(out, static_cast<std::streamsize>(n));
  return static_cast<size_t>(in_->gcount());
}

TfRecordResult TfRecordReader::fail(int64_t offset, TfRecordProblem problem, std::string detail, bool stops) {
  TfRecordResult r;
  r.kind = TfRecordResult::Kind::kIssue;
  r.issue.file = name_;
  r.issue.offset = offset;
  r.issue.problem = problem;
  r.issue.detail = std::move(detail);
  r.issue.stops_file = stops;
  if (stops) done_ = true;
  return r;
}

TfRecordResult TfRecordReader::next() {
  TfRecordResult r;
  if (done_) return r;
  const int64_t start = offset_;

  char header[kHeaderBytes];
  const size_t got = read_up_to(header, kHeaderBytes);
  if (in_->bad()) return fail(start, TfRecordProblem::kReadError, "stream error in the header", true);
  if (got == 0) {
    done_ = true;
    return r;  // clean end of file
  }
  if (got < kHeaderBytes) {
    return fail(start, TfRecordProblem::kTruncatedHeader,
                format("file ends after %zu of the %zu header bytes", got, kHeaderBytes), true);
  }
  const uint64_t length = load_le64(header);
  const uint32_t stored_len_crc = load_le32(header + 8);
  const uint32_t len_crc = masked_crc32c(header, 8);
  if (stored_len_crc != len_crc) {
    std::string detail = format("stored masked CRC 0x%08x, computed 0x%08x over length field %llu", stored_len_crc,
                                len_crc, static_cast<unsigned long long>(length));
    if (size_ >= 0) {
      detail += format(" (%lld bytes after this record's start are skipped)", static_cast<long long>(size_ - start));
    }
    return fail(start, TfRecordProblem::kBadLengthCrc, std::move(detail), true);
  }

  // The payload grows chunk by chunk, so a huge (CRC-valid) length in a short file never makes
  // us allocate more than the bytes that are really there.
  r.record.offset = start;
  std::string& data = r.record.data;
  if (size_ >= 0) {
    const int64_t after_header = size_ - start - static_cast<int64_t>(kHeaderBytes);
    const uint64_t remaining = after_header > 0 ? static_cast<uint64_t>(after_header) : 0;
    if (length > remaining || remaining - length < kFooterBytes) {
      return fail(
          start, TfRecordProblem::kTruncatedRecord,
          format("header says %llu payload bytes + %zu CRC bytes, only %llu bytes follow",
                 static_cast<unsigned long long>(length), kFooterBytes, static_cast<unsigned long long>(remaining)),
          true);
    }
    data.resize(static_cast<size_t>(length));
    const size_t n = length > 0 ? read_up_to(&data[0], data.size()) : 0;
    if (n < data.size()) {
      if (in_->bad()) return fail(start, TfRecordProblem::kReadError, "stream error in the payload", true);
      return fail(
          start, TfRecordProblem::kTruncatedRecord,
          format("header says %llu payload bytes, the file ends after %zu", static_cast<unsigned long long>(length), n),
          true);
    }
  } else {
    uint64_t have = 0;
    while (have < length) {
      const size_t want = static_cast<size_t>(std::min<uint64_t>(length - have, kChunkBytes));
      data.resize(static_cast<size_t>(have) + want);
      const size_t n = read_up_to(&data[static_cast<size_t>(have)], want);
      have += n;
      if (n < want) {
        if (in_->bad()) return fail(start, TfRecordProblem::kReadError, "stream error in the payload", true);
        return fail(start, TfRecordProblem::kTruncatedRecord,
                    format("header says %llu payload bytes, the file ends after %llu",
                           static_cast<unsigned long long>(length), static_cast<unsigned long long>(have)),
                    true);
      }
    }
  }

  char footer[kFooterBytes];
  const size_t fgot = read_up_to(footer, kFooterBytes);
  if (fgot < kFooterBytes) {
    if (in_->bad()) return fail(start, TfRecordProblem::kReadError, "stream error in the payload CRC", true);
    return fail(start, TfRecordProblem::kTruncatedRecord,
                format("file ends after %zu of the %zu payload-CRC bytes", fgot, kFooterBytes), true);
  }
  offset_ = start + static_cast<int64_t>(kHeaderBytes + length + kFooterBytes);

  const uint32_t stored_crc = load_le32(footer);
  const uint32_t crc = masked_crc32c(data.data(), data.size());
  if (stored_crc != crc) {
    return fail(start, TfRecordProblem::kBadDataCrc,
                format("stored masked CRC 0x%08x, computed 0x%08x over %llu payload bytes", stored_crc, crc,
                       static_cast<unsigned long long>(length)),
                false);
  }
  r.kind = TfRecordResult::Kind::kRecord;
  return r;
}

}  // namespace itraj::sources
