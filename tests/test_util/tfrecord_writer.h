// The tests' own TFRecord writer (header-only; the tests that use it link interacttraj::sources
// for the CRC): length (uint64 LE) | masked crc32c(length) | payload | masked crc32c(payload),
// the framing sources/tfrecord.h reads. Also whole-file byte helpers.
#pragma once

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>

#include "interacttraj/sources/crc32c.h"

namespace itraj::test {

/// v as `bytes` little-endian bytes.
inline std::string little_endian(uint64_t v, int bytes) {
  std::string s;
  for (int i = 0; i < bytes; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  return s;
}

/// One TFRecord: the payload framed with its length and both masked CRCs.
inline std::string tfrecord_frame(const std::string& payload) {
  const std::string len = little_endian(payload.size(), 8);
  return len + little_endian(sources::masked_crc32c(len.data(), 8), 4) + payload +
         little_endian(sources::masked_crc32c(payload.data(), payload.size()), 4);
}

/// The payload of a file holding exactly one record (12-byte header, 4-byte trailing CRC).
inline std::string single_record_payload(const std::string& file_bytes) {
  return file_bytes.substr(12, file_bytes.size() - 16);
}

inline std::string read_file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

inline void write_file_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace itraj::test
