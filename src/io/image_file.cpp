#include "io/image_file.hpp"

#include <libdeflate.h>

#include <array>
#include <fstream>
#include <system_error>

#include "io/png_codec.hpp"

namespace dsvio::io {
namespace {

constexpr std::array<std::uint8_t, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

// CRC-32 as PNG defines it (ISO 3309), over `n` bytes: libdeflate's (carry-less multiply where the
// CPU has it; several times zlib's speed, which counted on every EuRoC image).
std::uint32_t pngCrc32(const std::uint8_t* data, size_t n) { return libdeflate_crc32(0, data, n); }

std::uint32_t bigEndian32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

bool hasPngSignature(const std::vector<std::uint8_t>& bytes) {
  return bytes.size() >= kPngSignature.size() &&
         std::equal(kPngSignature.begin(), kPngSignature.end(), bytes.begin());
}

}  // namespace

std::string checkPngStructure(const std::vector<std::uint8_t>& bytes) {
  if (!hasPngSignature(bytes)) return "not a PNG file (bad signature)";
  size_t pos = kPngSignature.size();
  bool first = true;
  while (true) {
    if (bytes.size() - pos < 12) return "PNG file is truncated";
    const std::uint32_t length = bigEndian32(&bytes[pos]);
    if (length > bytes.size() - pos - 12) return "PNG file is truncated";
    const std::uint8_t* type = &bytes[pos + 4];
    const std::string name(reinterpret_cast<const char*>(type), 4);
    if (first && name != "IHDR") return "PNG file does not start with an IHDR chunk";
    first = false;
    if (pngCrc32(type, 4 + size_t{length}) != bigEndian32(type + 4 + length)) {
      return "PNG chunk " + name + " has a bad CRC (corrupt file)";
    }
    pos += 12 + size_t{length};
    if (name == "IEND") return "";
  }
}

Expected<ImageU8> readGrayImage(const std::filesystem::path& path) {
  const std::string where = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return makeError(where, "image file does not exist");
  }
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) return makeError(where, "cannot open image file");
  // One read of the whole file (an istreambuf_iterator copy costs about 1 ms per EuRoC image).
  const std::streamoff size = file.tellg();
  if (size < 0) return makeError(where, "cannot read image file");
  std::vector<std::uint8_t> bytes(static_cast<size_t>(size));
  file.seekg(0);
  if (!file.read(reinterpret_cast<char*>(bytes.data()), size)) {
    return makeError(where, "cannot read image file");
  }
  if (hasPngSignature(bytes)) {
    const std::string problem = checkPngStructure(bytes);
    if (!problem.empty()) return makeError(where, "cannot decode image: " + problem);
  }
  if (!hasPngSignature(bytes)) {
    return makeError(where, "cannot decode image (corrupt or not an image)");
  }
  return decodePngGray(bytes, where);
}

}  // namespace dsvio::io
