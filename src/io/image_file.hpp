// Reading one PNG image file as 8-bit grayscale (libpng, io/png_codec.hpp), with errors as values.
//
// PNG files are checked first (signature, every chunk's length and CRC, an IEND at the end), so a
// truncated or garbage file gives "FILE: ..." here instead of libpng printing to stderr.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"

namespace dsvio::io {

Expected<ImageU8> readGrayImage(const std::filesystem::path& path);

// Empty string when `bytes` is a structurally sound PNG, else what is wrong.
std::string checkPngStructure(const std::vector<std::uint8_t>& bytes);

}  // namespace dsvio::io
