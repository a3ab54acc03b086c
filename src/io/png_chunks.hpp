// What io's PNG readers share about the file layout (PNG spec §5): the signature, big-endian
// lengths, and the chunk CRC.
#pragma once

#include <libdeflate.h>

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace dsvio::io::png {

constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

inline bool hasSignature(const std::uint8_t* bytes, std::size_t size) {
  return size >= sizeof kSignature && std::memcmp(bytes, kSignature, sizeof kSignature) == 0;
}

inline std::uint32_t bigEndian32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

// CRC-32 (ISO 3309) over a chunk's type and data: libdeflate's, which uses carry-less multiply
// where the CPU has it (several times zlib's speed; it counted on every EuRoC image).
inline std::uint32_t crc32(const std::uint8_t* data, std::size_t n) {
  return libdeflate_crc32(0, data, n);
}

}  // namespace dsvio::io::png
