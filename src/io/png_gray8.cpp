#include "io/png_gray8.hpp"

#include <libdeflate.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

#include "io/png_chunks.hpp"

namespace dsvio::io {
namespace {

// Larger images go to libpng, which has its own limits and messages.
constexpr std::size_t kMaxRawBytes = std::size_t{1} << 28;

// Ancillary chunks leave the stored samples alone, except transparency (an alpha channel).
// Unknown critical chunks (upper-case first letter) and a palette are libpng's to judge.
bool isInert(const png::Chunk& chunk) { return (chunk.type[0] & 0x20) != 0 && !chunk.is("tRNS"); }

struct Chunks {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> idat;  // the zlib stream, IDAT chunks joined
};

// The header and image data of a sound 8-bit gray, non-interlaced PNG; false for anything this
// decoder leaves to libpng.
bool readChunks(const std::uint8_t* bytes, std::size_t size, Chunks* out) {
  bool ours = true, ended = false, idat_done = false, header = true;
  const std::string problem = png::walkChunks(bytes, size, [&](const png::Chunk& c) {
    if (header) {  // IHDR: 8-bit gray, compression 0, filter method 0, no interlacing
      header = false;
      const std::uint8_t* d = c.data;
      ours = c.length == 13 && d[8] == 8 && d[9] == 0 && d[10] == 0 && d[11] == 0 && d[12] == 0;
      if (ours) {
        out->width = png::bigEndian32(d);
        out->height = png::bigEndian32(d + 4);
      }
    } else if (c.is("IDAT")) {
      ours = !idat_done;  // IDAT chunks must be consecutive
      out->idat.insert(out->idat.end(), c.data, c.data + c.length);
    } else if (c.is("IEND")) {
      ended = true;
    } else {
      ours = isInert(c);
      idat_done = !out->idat.empty();
    }
    return ours;
  });
  return problem.empty() && ours && ended && !out->idat.empty();
}

}  // namespace

int paethPredictor(int a, int b, int c) {
  // The spec's form (p = a + b - c; the one of a, b, c nearest p, ties to a then b) picks by
  // |b - c|, |a - c| and |a + b - 2c|, which a compiler turns into branches that the image
  // mispredicts. Equivalent form: with lo = min(a, b), hi = max(a, b) and t = 3c - a - b, the
  // nearest is hi when t <= lo (c far below both), lo when hi <= t (c far above both), else c.
  // Two selects on values known early (tested against the spec's form for every a, b, c).
  const int lo = std::min(a, b), hi = std::max(a, b);
  const int t = 3 * c - a - b;
  const int near_lo_or_c = hi <= t ? lo : c;
  return t <= lo ? hi : near_lo_or_c;
}

namespace {

// Undoes one row's filter (PNG spec §9, one byte per pixel). `prev` is the row above, decoded
// (zeros for the first row). Returns false for an unknown filter type.
bool unfilterRow(int filter, const std::uint8_t* src, const std::uint8_t* prev, std::uint8_t* dst,
                 std::size_t width) {
  switch (filter) {
    case 0:
      std::memcpy(dst, src, width);
      return true;
    case 1: {
      std::uint8_t a = 0;
      for (std::size_t x = 0; x < width; ++x) dst[x] = a = static_cast<std::uint8_t>(src[x] + a);
      return true;
    }
    case 2:
      for (std::size_t x = 0; x < width; ++x) dst[x] = static_cast<std::uint8_t>(src[x] + prev[x]);
      return true;
    case 3: {
      unsigned a = 0;
      for (std::size_t x = 0; x < width; ++x) {
        dst[x] = static_cast<std::uint8_t>(src[x] + ((a + prev[x]) >> 1));
        a = dst[x];
      }
      return true;
    }
    case 4: {
      int a = 0, c = 0;  // left and upper-left, decoded
      for (std::size_t x = 0; x < width; ++x) {
        const int b = prev[x];
        a = static_cast<std::uint8_t>(src[x] + paethPredictor(a, b, c));
        dst[x] = static_cast<std::uint8_t>(a);
        c = b;
      }
      return true;
    }
    default:
      return false;
  }
}

void put32(std::vector<std::uint8_t>* out, std::uint32_t v) {
  out->resize(out->size() + 4);
  png::storeBigEndian32(out->data() + out->size() - 4, v);
}

// Appends a chunk whose data is already in place after an 8-byte gap left for length and type.
void finishChunk(std::vector<std::uint8_t>* png, std::size_t start, const char* type) {
  const std::size_t length = png->size() - start - 8;
  std::uint8_t* head = png->data() + start;
  png::storeBigEndian32(head, static_cast<std::uint32_t>(length));
  std::memcpy(head + 4, type, 4);
  put32(png, png::crc32(head + 4, 4 + length));
}

// Two Paeth rows at once (most rows of camera images are Paeth): each sample waits for its left
// neighbour, so one row is a chain of dependent steps; the second row's step x needs only the
// first row's step x, so the two chains run side by side in the CPU.
void unpaethRowPair(const std::uint8_t* src0, const std::uint8_t* src1, const std::uint8_t* prev,
                    std::uint8_t* dst0, std::uint8_t* dst1, std::size_t width) {
  int a0 = 0, c0 = 0, a1 = 0, c1 = 0;
  for (std::size_t x = 0; x < width; ++x) {
    const int b0 = prev[x];
    a0 = static_cast<std::uint8_t>(src0[x] + paethPredictor(a0, b0, c0));
    dst0[x] = static_cast<std::uint8_t>(a0);
    const int b1 = a0;
    a1 = static_cast<std::uint8_t>(src1[x] + paethPredictor(a1, b1, c1));
    dst1[x] = static_cast<std::uint8_t>(a1);
    c0 = b0;
    c1 = b1;
  }
}

struct DecompressorDeleter {
  void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
};

}  // namespace

std::optional<ImageU8> decodeGray8Png(const std::uint8_t* bytes, std::size_t size) {
  Chunks chunks;
  if (!readChunks(bytes, size, &chunks)) return std::nullopt;
  const std::size_t width = chunks.width, height = chunks.height;
  if (width == 0 || height == 0 || width >= kMaxRawBytes) return std::nullopt;
  const std::size_t row_bytes = width + 1;  // the filter type, then the samples
  if (height > kMaxRawBytes / row_bytes) return std::nullopt;
  if (row_bytes * height > png::kMaxInflateRatio * chunks.idat.size()) return std::nullopt;
  std::vector<std::uint8_t> raw(row_bytes * height);
  const std::unique_ptr<libdeflate_decompressor, DecompressorDeleter> inflater(
      libdeflate_alloc_decompressor());
  if (inflater == nullptr) return std::nullopt;
  std::size_t inflated = 0;
  // Exactly the image's bytes, no more and no fewer (libpng reports either case).
  if (libdeflate_zlib_decompress(inflater.get(), chunks.idat.data(), chunks.idat.size(), raw.data(),
                                 raw.size(), &inflated) != LIBDEFLATE_SUCCESS ||
      inflated != raw.size()) {
    return std::nullopt;
  }
  ImageU8 image;
  image.width = static_cast<int>(width);
  image.height = static_cast<int>(height);
  image.pixels.resize(width * height);
  const std::vector<std::uint8_t> zeros(width, 0);
  std::size_t y = 0;
  while (y < height) {
    const std::uint8_t* row = raw.data() + y * row_bytes;
    const std::uint8_t* prev = y == 0 ? zeros.data() : image.pixels.data() + (y - 1) * width;
    std::uint8_t* dst = image.pixels.data() + y * width;
    if (y + 1 < height && row[0] == 4 && row[row_bytes] == 4) {
      unpaethRowPair(row + 1, row + row_bytes + 1, prev, dst, dst + width, width);
      y += 2;
      continue;
    }
    if (!unfilterRow(row[0], row + 1, prev, dst, width)) return std::nullopt;
    ++y;
  }
  return image;
}

std::vector<std::uint8_t> encodeGray8Png(const std::uint8_t* pixels, int width, int height,
                                         std::size_t stride) {
  if (width <= 0 || height <= 0) return {};
  const std::size_t w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
  if (stride < w || (w + 1) * h > kMaxRawBytes) return {};  // zlib's one-call sizes are 32-bit
  // Paeth on every row (the first row's upper neighbours are zeros, so it is Sub there): the
  // predictors use the original samples, so the loop has no carried dependency and vectorizes.
  std::vector<std::uint8_t> raw((w + 1) * h);
  const std::vector<std::uint8_t> zeros(w, 0);
  for (std::size_t y = 0; y < h; ++y) {
    const std::uint8_t* row = pixels + y * stride;
    const std::uint8_t* up = y == 0 ? zeros.data() : pixels + (y - 1) * stride;
    std::uint8_t* out = raw.data() + y * (w + 1);
    out[0] = 4;
    out[1] = static_cast<std::uint8_t>(row[0] - up[0]);  // a = c = 0: the predictor is b
    for (std::size_t x = 1; x < w; ++x) {
      out[x + 1] = static_cast<std::uint8_t>(row[x] - paethPredictor(row[x - 1], up[x], up[x - 1]));
    }
  }
  std::vector<std::uint8_t> png(png::kSignature, png::kSignature + sizeof png::kSignature);
  std::size_t start = png.size();
  png.resize(start + 8);
  put32(&png, static_cast<std::uint32_t>(w));
  put32(&png, static_cast<std::uint32_t>(h));
  png.insert(png.end(), {8, 0, 0, 0, 0});  // 8-bit gray, deflate, adaptive filters, no interlace
  finishChunk(&png, start, "IHDR");

  z_stream zs{};
  if (deflateInit2(&zs, Z_BEST_SPEED, Z_DEFLATED, 15, 8, Z_RLE) != Z_OK) return {};
  start = png.size();
  const uLong bound = deflateBound(&zs, static_cast<uLong>(raw.size()));
  png.resize(start + 8 + bound);
  zs.next_in = raw.data();
  zs.avail_in = static_cast<uInt>(raw.size());
  zs.next_out = png.data() + start + 8;
  zs.avail_out = static_cast<uInt>(bound);
  const int status = deflate(&zs, Z_FINISH);
  const std::size_t compressed = zs.total_out;
  deflateEnd(&zs);
  if (status != Z_STREAM_END) return {};
  png.resize(start + 8 + compressed);
  finishChunk(&png, start, "IDAT");
  start = png.size();
  png.resize(start + 8);
  finishChunk(&png, start, "IEND");
  return png;
}

}  // namespace dsvio::io
