#include "io/image_file.hpp"

#include <array>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <system_error>

namespace dsvio::io {
namespace {

constexpr std::array<std::uint8_t, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

std::array<std::uint32_t, 256> makeCrcTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}

// CRC-32 as PNG defines it (ISO 3309), over `n` bytes.
std::uint32_t crc32(const std::uint8_t* data, size_t n) {
  static const std::array<std::uint32_t, 256> kTable = makeCrcTable();  // immutable after init
  std::uint32_t c = 0xFFFFFFFFU;
  for (size_t i = 0; i < n; ++i) c = kTable[(c ^ data[i]) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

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
    if (crc32(type, 4 + size_t{length}) != bigEndian32(type + 4 + length)) {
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
  std::ifstream file(path, std::ios::binary);
  if (!file) return makeError(where, "cannot open image file");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(file)),
                                  std::istreambuf_iterator<char>());
  if (hasPngSignature(bytes)) {
    const std::string problem = checkPngStructure(bytes);
    if (!problem.empty()) return makeError(where, "cannot decode image: " + problem);
  }
  cv::Mat mat;
  try {
    mat = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, bytes.data()),
                       cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    return makeError(where, "cannot decode image: " + e.msg);
  }
  if (mat.empty()) return makeError(where, "cannot decode image (corrupt or not an image)");
  if (mat.type() != CV_8UC1) return makeError(where, "image is not 8-bit grayscale");
  ImageU8 img;
  img.width = mat.cols;
  img.height = mat.rows;
  img.pixels.resize(static_cast<size_t>(mat.cols) * static_cast<size_t>(mat.rows));
  for (int y = 0; y < mat.rows; ++y) {
    const std::uint8_t* src = mat.ptr<std::uint8_t>(y);
    std::copy(src, src + mat.cols, img.pixels.begin() + static_cast<std::ptrdiff_t>(y) * mat.cols);
  }
  return img;
}

}  // namespace dsvio::io
