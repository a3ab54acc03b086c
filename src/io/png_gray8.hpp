// A fast decoder and encoder for the one PNG kind cameras write: 8-bit grayscale, not interlaced
// (every EuRoC image). The decoder inflates with libdeflate in one call and undoes the row filters
// itself, much faster than libpng on the EuRoC images (bench/png_decode_bench; docs/cost.md), so
// that the decode of a stereo pair is no longer the longest stage of `dsvio run`. The encoder (the
// simulator's images) filters every row with Paeth and deflates with zlib's fast run-length
// setting: faster than libpng's adaptive filtering at the same zlib setting, for files a little
// larger.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/types.hpp"

namespace dsvio::io {

// The stored samples of an 8-bit gray, non-interlaced PNG, as OpenCV's decoder gives them (a gAMA
// or colour-space chunk is not applied; libpng's simplified API would apply gAMA). Every chunk's
// length and CRC is checked. nullopt for anything else: other colour types or depths,
// interlacing, transparency (tRNS), unknown critical chunks, damaged data, or an image larger than
// its compressed data could hold. io::decodePngGray then hands the file to libpng, which converts
// it or reports the problem in its own words.
std::optional<ImageU8> decodeGray8Png(const std::uint8_t* bytes, std::size_t size);

// The PNG file of `width` x `height` 8-bit gray pixels, rows `stride` bytes apart; empty for a
// size that is not positive, a stride below the width, an image over 256 MB, or a zlib failure.
std::vector<std::uint8_t> encodeGray8Png(const std::uint8_t* pixels, int width, int height,
                                         std::size_t stride);

// PNG's Paeth predictor (spec §9.4) from the left (a), upper (b) and upper-left (c) samples.
int paethPredictor(int a, int b, int c);

}  // namespace dsvio::io
