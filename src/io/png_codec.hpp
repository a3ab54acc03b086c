// PNG encode/decode for 8-bit grayscale and 8-bit BGR images: libpng, and io/png_gray8 for the
// common 8-bit gray kind (libdeflate and our own row unfiltering, faster than libpng).
//
// Why not OpenCV's imgcodecs: Debian's libopencv-imgcodecs pulls in GDAL and about 140 shared
// libraries, which every process linking it maps at start (most of `dsvio`'s memory before any data
// is read), and it decodes no faster than libpng's simplified API (bench/png_decode_bench; the
// figures are in docs/cost.md). The pixels are the same
// (PNG is lossless; tests/io/png_codec_test). Errors are values: libpng's messages never reach
// stderr.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"

namespace dsvio::io {

// Decodes a PNG of any colour type and bit depth to 8-bit grayscale: 8-bit gray through
// io/png_gray8 (the stored samples), everything else with libpng (colour converted with its
// luminance weights, 16-bit reduced to the high byte as OpenCV does). The file's structure is
// checked (signature, every chunk's length and CRC, an IEND at the end). `where` names the file in
// errors.
Expected<ImageU8> decodePngGray(const std::vector<std::uint8_t>& bytes, const std::string& where);

// decodePngGray without the fast path: libpng for every kind (for comparisons; it applies a gAMA
// chunk's gamma to 8-bit gray, which the fast path and OpenCV do not).
Expected<ImageU8> decodePngGrayLibpng(const std::vector<std::uint8_t>& bytes,
                                      const std::string& where);

// Empty string when `bytes` is a structurally sound PNG, else what is wrong.
std::string checkPngStructure(const std::vector<std::uint8_t>& bytes);

// Encodes `channels` (1: gray, 3: BGR as OpenCV stores it) interleaved 8-bit pixels, rows
// `stride` bytes apart. Fast zlib settings (the simulator writes many images); gray goes
// through io/png_gray8.
Expected<std::vector<std::uint8_t>> encodePng(const std::uint8_t* pixels, int width, int height,
                                              int channels, std::size_t stride,
                                              const std::string& where);
Expected<std::vector<std::uint8_t>> encodePng(const ImageU8& image, const std::string& where);

// encodePng and a write of the bytes to `path` (errors name the path).
Status writePng(const std::filesystem::path& path, const std::uint8_t* pixels, int width,
                int height, int channels, std::size_t stride);
Status writePng(const std::filesystem::path& path, const ImageU8& image);

}  // namespace dsvio::io
