// libFuzzer target: PNG image reading (chunk check, io/png_gray8's fast path, libpng's fallback).
// Random bytes rarely pass a CRC or zlib's checksum, so the first input byte picks a mode:
// odd: the rest is a PNG file whose chunk CRCs the target fixes first (chunk walking, headers);
// even: the next two bytes are width and height, the rest the filtered rows, which the target
// compresses into a valid 8-bit gray PNG (filter types, row counts, sizes that do not match).
// Whatever the fast path decodes must match libpng's decode of the same bytes.
#include <zlib.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "fuzz_input.hpp"
#include "io/image_file.hpp"
#include "io/png_chunks.hpp"
#include "io/png_codec.hpp"
#include "io/png_gray8.hpp"

namespace {

using Bytes = std::vector<std::uint8_t>;

void put32(Bytes* out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out->push_back(static_cast<std::uint8_t>(v >> shift));
}

void putChunk(Bytes* png, const char* type, const Bytes& data) {
  put32(png, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = png->size();
  png->insert(png->end(), type, type + 4);
  png->insert(png->end(), data.begin(), data.end());
  put32(png, static_cast<std::uint32_t>(
                 crc32(0L, png->data() + start, static_cast<uInt>(png->size() - start))));
}

void fixCrcs(Bytes* png) {
  std::size_t pos = 8;
  while (pos + 12 <= png->size()) {
    const std::uint32_t length = dsvio::io::png::bigEndian32(png->data() + pos);
    if (length > png->size() - pos - 12) return;
    dsvio::io::png::storeBigEndian32(png->data() + pos + 8 + length,
                                     dsvio::io::png::crc32(png->data() + pos + 4, length + 4));
    pos += 12 + std::size_t{length};
  }
}

Bytes grayPng(std::uint32_t width, std::uint32_t height, const std::uint8_t* rows, std::size_t n) {
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes header;
  put32(&header, width);
  put32(&header, height);
  header.insert(header.end(), {8, 0, 0, 0, 0});
  putChunk(&png, "IHDR", header);
  uLongf size = compressBound(static_cast<uLong>(n));
  Bytes z(size);
  if (compress2(z.data(), &size, rows, static_cast<uLong>(n), 1) != Z_OK) return {};
  z.resize(size);
  putChunk(&png, "IDAT", z);
  putChunk(&png, "IEND", {});
  return png;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  Bytes png;
  if ((data[0] & 1) != 0) {
    png.assign(data + 1, data + size);
    fixCrcs(&png);
  } else {
    png = grayPng(data[1], data[2], data + 3, size - 3);
  }
  const std::string path = dsvio::fuzz::asFile(png.data(), png.size());
  if (path.empty()) return 0;
  const auto image = dsvio::io::readGrayImage(path);
  if (image && image->pixels.size() != static_cast<std::size_t>(image->width) * image->height) {
    std::abort();
  }
  // Differential: what the fast path decodes, libpng decodes to the same pixels (but for a gAMA
  // chunk, which libpng applies and the fast path, as OpenCV, does not).
  const auto fast = dsvio::io::decodeGray8Png(png.data(), png.size());
  const std::string gama = "gAMA";
  if (fast && std::search(png.begin(), png.end(), gama.begin(), gama.end()) == png.end()) {
    const auto libpng = dsvio::io::decodePngGrayLibpng(png, "fuzz.png");
    if (libpng && libpng->pixels != fast->pixels) std::abort();
  }
  if (fast && !image) std::abort();  // the fast path only takes files the reader accepts
  return 0;
}
