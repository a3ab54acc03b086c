#include "io/image_file.hpp"

#include <fstream>
#include <system_error>

#include "io/png_chunks.hpp"
#include "io/png_codec.hpp"

namespace dsvio::io {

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
  if (!png::hasSignature(bytes.data(), bytes.size())) {
    return makeError(where, "cannot decode image (corrupt or not an image)");
  }
  return decodePngGray(bytes, where);
}

}  // namespace dsvio::io
