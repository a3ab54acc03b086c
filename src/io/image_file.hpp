// Reading one PNG image file as 8-bit grayscale (io/png_codec.hpp), with errors as values: a
// missing, unreadable, truncated or garbage file gives one "FILE: ..." line.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"

namespace dsvio::io {

Expected<ImageU8> readGrayImage(const std::filesystem::path& path);

}  // namespace dsvio::io
