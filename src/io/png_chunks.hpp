// What io's PNG code shares about the file layout (PNG spec §5): the signature, big-endian
// numbers, the chunk CRC, and the walk over the chunks with their lengths and CRCs checked.
#pragma once

#include <libdeflate.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace dsvio::io::png {

constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

// Deflate expands at most about 1032:1: a header claiming more image bytes than this many per byte
// of compressed data is a damaged file, and nothing is allocated for it.
constexpr std::size_t kMaxInflateRatio = 1040;

inline bool hasSignature(const std::uint8_t* bytes, std::size_t size) {
  return size >= sizeof kSignature && std::memcmp(bytes, kSignature, sizeof kSignature) == 0;
}

inline std::uint32_t bigEndian32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

inline void storeBigEndian32(std::uint8_t* p, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) p[k] = static_cast<std::uint8_t>(v >> (24 - 8 * k));
}

// CRC-32 (ISO 3309) over a chunk's type and data: libdeflate's, which uses carry-less multiply
// where the CPU has it (several times zlib's speed; it counted on every EuRoC image).
inline std::uint32_t crc32(const std::uint8_t* data, std::size_t n) {
  return libdeflate_crc32(0, data, n);
}

struct Chunk {
  const std::uint8_t* type = nullptr;  // 4 bytes
  const std::uint8_t* data = nullptr;  // `length` bytes
  std::uint32_t length = 0;

  bool is(const char* name) const { return std::memcmp(type, name, 4) == 0; }
};

// Walks the chunks from the signature to IEND. Each chunk's length must fit the file, the first
// must be IHDR, and each CRC must match; each sound chunk (IEND included) then goes to
// `visit(chunk)`, which returns false to stop the walk. Returns "" when the walk reached IEND or
// `visit` stopped it, else what is wrong with the file.
template <typename Visit>
std::string walkChunks(const std::uint8_t* bytes, std::size_t size, Visit&& visit) {
  if (!hasSignature(bytes, size)) return "not a PNG file (bad signature)";
  std::size_t pos = sizeof kSignature;
  for (bool first = true;; first = false) {
    if (size - pos < 12) return "PNG file is truncated";
    const std::uint32_t length = bigEndian32(bytes + pos);
    if (length > size - pos - 12) return "PNG file is truncated";
    const Chunk chunk{bytes + pos + 4, bytes + pos + 8, length};
    if (first && !chunk.is("IHDR")) return "PNG file does not start with an IHDR chunk";
    if (crc32(chunk.type, 4 + std::size_t{length}) != bigEndian32(chunk.data + length)) {
      return "PNG chunk " + std::string(reinterpret_cast<const char*>(chunk.type), 4) +
             " has a bad CRC (corrupt file)";
    }
    pos += 12 + std::size_t{length};
    if (!visit(chunk) || chunk.is("IEND")) return "";
  }
}

}  // namespace dsvio::io::png
