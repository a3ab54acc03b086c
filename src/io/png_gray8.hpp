// A fast decoder for the one PNG kind cameras write: 8-bit grayscale, not interlaced (every EuRoC
// image). It inflates with libdeflate in one call and undoes the row filters itself, about 2.5x
// faster than libpng on the EuRoC images (bench/png_decode_bench), so that the decode of a stereo
// pair is no longer the longest stage of `dsvio run`.
//
// It returns the stored samples, as libpng and OpenCV do for this kind. Anything else (other
// colour types or depths, interlacing, transparency, damaged or unusual data) gives no image, and
// io::decodePngGray then uses libpng, which converts or reports the problem in its own words.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "core/types.hpp"

namespace dsvio::io {

std::optional<ImageU8> decodeGray8Png(const std::uint8_t* bytes, std::size_t size);

// PNG's Paeth predictor (spec §9.4) from the left (a), upper (b) and upper-left (c) samples.
int paethPredictor(int a, int b, int c);

}  // namespace dsvio::io
