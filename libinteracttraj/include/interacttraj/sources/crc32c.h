// CRC-32C (Castagnoli) and the "masked" CRC that TFRecord files store.
//
// CRC-32C: reflected polynomial 0x82F63B78, initial value and final xor 0xFFFFFFFF (the CRC used
// by iSCSI, ext4 and TensorFlow). Check value: crc32c("123456789") == 0xE3069283.
// TFRecord mask: masked = ((crc >> 15) | (crc << 17)) + 0xA282EAD8 (mod 2^32).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace itraj::sources {

/// Continues a CRC-32C: `crc` is the CRC of the bytes before `data` (0 for none), the result is
/// the CRC of those bytes followed by data[0, size). crc32c_extend(crc32c(a), b) == crc32c(a + b).
[[nodiscard]] uint32_t crc32c_extend(uint32_t crc, const void* data, size_t size);

/// CRC-32C of data[0, size).
[[nodiscard]] inline uint32_t crc32c(const void* data, size_t size) { return crc32c_extend(0, data, size); }
[[nodiscard]] inline uint32_t crc32c(std::string_view bytes) { return crc32c_extend(0, bytes.data(), bytes.size()); }

/// The TFRecord mask of a CRC and its inverse (unmask_crc(mask_crc(c)) == c).
[[nodiscard]] constexpr uint32_t mask_crc(uint32_t crc) { return ((crc >> 15) | (crc << 17)) + 0xA282EAD8u; }
[[nodiscard]] constexpr uint32_t unmask_crc(uint32_t masked) {
  const uint32_t rot = masked - 0xA282EAD8u;
  return (rot >> 17) | (rot << 15);
}

/// mask_crc(crc32c(data, size)): what a TFRecord file stores after a length or a payload.
[[nodiscard]] inline uint32_t masked_crc32c(const void* data, size_t size) { return mask_crc(crc32c(data, size)); }

}  // namespace itraj::sources
