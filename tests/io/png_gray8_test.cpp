// io/png_gray8 (the fast 8-bit gray decoder and encoder) against PNGs assembled here by hand from
// known pixels: every filter type, split and late image-data chunks, and the cases it must leave
// to libpng (other kinds, transparency, damaged data), where io::decodePngGray still answers.
#include "io/png_gray8.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "io/png_codec.hpp"

namespace dsvio::io {
namespace {

using Bytes = std::vector<std::uint8_t>;

// The predictor as the PNG specification writes it (§9.4).
int specPaeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

void put32(Bytes* out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out->push_back(static_cast<std::uint8_t>(v >> shift));
}

void putChunk(Bytes* png, const std::string& type, const Bytes& data) {
  put32(png, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = png->size();
  png->insert(png->end(), type.begin(), type.end());
  png->insert(png->end(), data.begin(), data.end());
  put32(png, static_cast<std::uint32_t>(
                 crc32(0L, png->data() + start, static_cast<uInt>(png->size() - start))));
}

struct Image {
  int width = 0, height = 0;
  Bytes pixels;
};

// Rows filtered with filter type `filters[y % size]` (the forward filters of §9.2).
Bytes filterRows(const Image& im, const std::vector<int>& filters) {
  Bytes raw;
  for (int y = 0; y < im.height; ++y) {
    const int f = filters[y % filters.size()];
    raw.push_back(static_cast<std::uint8_t>(f));
    for (int x = 0; x < im.width; ++x) {
      auto at = [&](int xx, int yy) {
        return xx < 0 || yy < 0 ? 0 : im.pixels[yy * im.width + xx];
      };
      const int a = at(x - 1, y), b = at(x, y - 1), c = at(x - 1, y - 1);
      const int predictors[5] = {0, a, b, (a + b) / 2, specPaeth(a, b, c)};
      raw.push_back(static_cast<std::uint8_t>(at(x, y) - predictors[f]));
    }
  }
  return raw;
}

struct PngOptions {
  std::uint8_t bit_depth = 8, colour_type = 0, interlace = 0;
  std::size_t idat_piece = 1000;  // IDAT chunk size
  bool text_before = false, text_after = false, transparency = false;
};

Bytes assemblePng(int width, int height, const Bytes& zlib_stream, const PngOptions& o) {
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes header;
  put32(&header, static_cast<std::uint32_t>(width));
  put32(&header, static_cast<std::uint32_t>(height));
  header.insert(header.end(), {o.bit_depth, o.colour_type, 0, 0, o.interlace});
  putChunk(&png, "IHDR", header);
  if (o.text_before) putChunk(&png, "tEXt", Bytes{'a', 0, 'b'});
  if (o.transparency) putChunk(&png, "tRNS", Bytes{0, 7});
  for (std::size_t pos = 0; pos < zlib_stream.size(); pos += o.idat_piece) {
    const std::size_t end = std::min(zlib_stream.size(), pos + o.idat_piece);
    putChunk(&png, "IDAT", Bytes(zlib_stream.begin() + pos, zlib_stream.begin() + end));
  }
  if (o.text_after) putChunk(&png, "tEXt", Bytes{'c', 0, 'd'});
  putChunk(&png, "IEND", {});
  return png;
}

Bytes deflate(const Bytes& raw) {
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  Bytes out(size);
  EXPECT_EQ(compress2(out.data(), &size, raw.data(), static_cast<uLong>(raw.size()), 6), Z_OK);
  out.resize(size);
  return out;
}

// Noise on top of gradients and flat patches, so that every predictor sees every case.
Image testImage(int width, int height, unsigned seed) {
  Image im{width, height, Bytes(static_cast<std::size_t>(width) * height)};
  std::mt19937 rng(seed);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int smooth = (x < width / 3) ? 3 * x + y : (y < height / 2 ? 200 : 255 - 2 * y);
      const int noise = static_cast<int>(rng() % 9) - 4;
      im.pixels[y * width + x] = static_cast<std::uint8_t>(std::clamp(smooth + noise, 0, 255));
    }
  }
  return im;
}

TEST(PngGray8, PaethPredictorIsTheSpecsForEverySampleTriple) {
  int mismatches = 0;
  for (int a = 0; a < 256; ++a) {
    for (int b = 0; b < 256; ++b) {
      for (int c = 0; c < 256; ++c) mismatches += paethPredictor(a, b, c) != specPaeth(a, b, c);
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(PngGray8, DecodesEveryFilterTypeToTheStoredPixels) {
  const std::vector<std::vector<int>> filter_plans = {{0}, {1}, {2}, {3}, {4}, {4, 0, 3, 1, 2, 4}};
  for (std::size_t k = 0; k < filter_plans.size(); ++k) {
    const Image im = testImage(61, 23, static_cast<unsigned>(k));
    PngOptions o;
    o.idat_piece = 97;  // many chunks, split anywhere in the zlib stream
    o.text_before = k % 2 == 0;
    o.text_after = true;
    const Bytes png = assemblePng(im.width, im.height, deflate(filterRows(im, filter_plans[k])), o);
    const auto fast = decodeGray8Png(png.data(), png.size());
    ASSERT_TRUE(fast.has_value()) << "filter plan " << k;
    EXPECT_EQ(fast->width, im.width);
    EXPECT_EQ(fast->height, im.height);
    EXPECT_EQ(fast->pixels, im.pixels) << "filter plan " << k;
    const auto libpng = decodePngGrayLibpng(png, "plan.png");  // an independent decoder
    ASSERT_TRUE(libpng.isOk()) << libpng.message();
    EXPECT_EQ(libpng->pixels, im.pixels);
  }
}

TEST(PngGray8, LeavesOtherKindsAndTransparencyToLibpng) {
  const Image im = testImage(8, 6, 3);
  const Bytes z = deflate(filterRows(im, {0}));
  PngOptions transparent;
  transparent.transparency = true;
  const Bytes with_alpha = assemblePng(im.width, im.height, z, transparent);
  EXPECT_FALSE(decodeGray8Png(with_alpha.data(), with_alpha.size()).has_value());
  EXPECT_TRUE(decodePngGray(with_alpha, "alpha.png").isOk());  // libpng's answer

  PngOptions interlaced;
  interlaced.interlace = 1;
  const Bytes adam7 = assemblePng(im.width, im.height, z, interlaced);
  EXPECT_FALSE(decodeGray8Png(adam7.data(), adam7.size()).has_value());

  Bytes bgr(4 * 3 * 3, 100);
  const auto colour = encodePng(bgr.data(), 4, 3, 3, 12, "c.png");
  ASSERT_TRUE(colour.isOk());
  EXPECT_FALSE(decodeGray8Png(colour->data(), colour->size()).has_value());
  const auto grey = decodePngGray(*colour, "c.png");
  ASSERT_TRUE(grey.isOk()) << grey.message();
  EXPECT_EQ(grey->pixels.size(), 12u);
}

TEST(PngGray8, DamagedDataGivesNoImageAndLibpngsError) {
  const Image im = testImage(30, 12, 5);
  const Bytes raw = filterRows(im, {4, 1});

  Bytes bad_filter = raw;
  bad_filter[5 * 31] = 9;  // row 5's filter type
  const Bytes png_bad_filter = assemblePng(im.width, im.height, deflate(bad_filter), {});
  EXPECT_FALSE(decodeGray8Png(png_bad_filter.data(), png_bad_filter.size()).has_value());
  EXPECT_FALSE(decodePngGray(png_bad_filter, "f.png").isOk());

  const Bytes short_data(raw.begin(), raw.end() - 31);  // one row missing
  const Bytes png_short = assemblePng(im.width, im.height, deflate(short_data), {});
  EXPECT_FALSE(decodeGray8Png(png_short.data(), png_short.size()).has_value());
  const auto short_result = decodePngGray(png_short, "short.png");
  ASSERT_FALSE(short_result.isOk());
  EXPECT_EQ(short_result.message().rfind("short.png: cannot decode image", 0), 0u);

  Bytes long_data = raw;
  long_data.insert(long_data.end(), raw.begin(), raw.begin() + 31);  // one row too many
  const Bytes png_long = assemblePng(im.width, im.height, deflate(long_data), {});
  EXPECT_FALSE(decodeGray8Png(png_long.data(), png_long.size()).has_value());

  const Bytes good = assemblePng(im.width, im.height, deflate(raw), {});
  ASSERT_TRUE(decodeGray8Png(good.data(), good.size()).has_value());
  Bytes bad_crc = good;
  bad_crc[8 + 25 + 8 + 3] ^= 0x10;  // a data byte of the first IDAT chunk (after signature, IHDR)
  EXPECT_FALSE(decodeGray8Png(bad_crc.data(), bad_crc.size()).has_value());
  // Every cut of the file: no image from the fast path, and no crash (ASan in CI).
  for (std::size_t n = 0; n < good.size(); ++n) {
    EXPECT_FALSE(decodeGray8Png(good.data(), n).has_value()) << n;
  }
}

TEST(PngGray8, GammaChunkLeavesTheStoredSamples) {
  // As OpenCV decodes it; libpng's simplified API would gamma-correct a gAMA of 1.0.
  const Image im{4, 1, Bytes{10, 64, 128, 200}};
  Bytes png = assemblePng(im.width, im.height, deflate(filterRows(im, {0})), {});
  Bytes gamma;
  put32(&gamma, 100000);                            // gamma 1.0
  Bytes with_gamma(png.begin(), png.begin() + 33);  // signature and IHDR
  putChunk(&with_gamma, "gAMA", gamma);
  with_gamma.insert(with_gamma.end(), png.begin() + 33, png.end());
  const auto fast = decodeGray8Png(with_gamma.data(), with_gamma.size());
  ASSERT_TRUE(fast.has_value());
  EXPECT_EQ(fast->pixels, im.pixels);
  const auto libpng = decodePngGrayLibpng(with_gamma, "gamma.png");
  ASSERT_TRUE(libpng.isOk());
  EXPECT_NE(libpng->pixels, im.pixels);
}

TEST(PngGray8, HugeHeaderOverTinyDataAllocatesNothing) {
  // Valid CRCs, a 1e6 x 1e6 header over a few bytes of data: an error, never a huge allocation.
  const Image im = testImage(4, 4, 2);
  Bytes png = assemblePng(1000000, 1000000, deflate(filterRows(im, {0})), {});
  EXPECT_FALSE(decodeGray8Png(png.data(), png.size()).has_value());
  const auto decoded = decodePngGray(png, "huge.png");
  ASSERT_FALSE(decoded.isOk());
  EXPECT_EQ(decoded.message().rfind("huge.png: cannot decode image", 0), 0u) << decoded.message();
}

TEST(PngGray8, ShortHeaderChunkIsNotReadPastItsEnd) {
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  putChunk(&png, "IHDR", Bytes{0, 0, 0});     // 3 bytes instead of 13, and the file ends there
  const Bytes exact(png.begin(), png.end());  // no spare capacity: ASan sees a read past the end
  EXPECT_FALSE(decodeGray8Png(exact.data(), exact.size()).has_value());
  EXPECT_FALSE(decodePngGray(exact, "short_header.png").isOk());
}

TEST(PngGray8, EncoderRefusesBadSizes) {
  const Bytes pixels(64, 1);
  EXPECT_TRUE(encodeGray8Png(pixels.data(), 0, 4, 8).empty());
  EXPECT_TRUE(encodeGray8Png(pixels.data(), -1, 4, 8).empty());
  EXPECT_TRUE(encodeGray8Png(pixels.data(), 8, 0, 8).empty());
  EXPECT_TRUE(encodeGray8Png(pixels.data(), 8, 4, 7).empty());  // stride below the width
  EXPECT_FALSE(encodeGray8Png(pixels.data(), 8, 4, 8).empty());
}

TEST(PngGray8, EncodesFilesThatDecodeToThePixels) {
  // Rows `stride` apart with padding that must not leak into the file. (OpenCV reads the encoder's
  // files back in png_codec_test: a decoder that is not ours.)
  for (const auto& [width, height] : {std::pair{1, 1}, std::pair{61, 23}, std::pair{752, 4}}) {
    const Image im = testImage(width, height, 11);
    const std::size_t stride = width + 5;
    Bytes padded(stride * height, 0xAB);
    for (int y = 0; y < height; ++y) {
      std::copy_n(im.pixels.begin() + y * width, width, padded.begin() + y * stride);
    }
    const Bytes png = encodeGray8Png(padded.data(), width, height, stride);
    ASSERT_FALSE(png.empty());
    EXPECT_EQ(checkPngStructure(png), "");
    const auto back = decodeGray8Png(png.data(), png.size());
    ASSERT_TRUE(back.has_value()) << width << "x" << height;
    EXPECT_EQ(back->pixels, im.pixels) << width << "x" << height;
  }
}

}  // namespace
}  // namespace dsvio::io
