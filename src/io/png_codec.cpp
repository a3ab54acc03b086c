#include "io/png_codec.hpp"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <utility>

#include "io/png_chunks.hpp"
#include "io/png_gray8.hpp"

namespace dsvio::io {
namespace {

// libpng reports errors by longjmp; the message is kept here instead of printed.
struct WriteContext {
  std::vector<std::uint8_t>* out = nullptr;
  char message[200] = {0};
};

void onError(png_structp png, png_const_charp message) {
  auto* ctx = static_cast<WriteContext*>(png_get_error_ptr(png));
  std::snprintf(ctx->message, sizeof ctx->message, "%s", message);
  png_longjmp(png, 1);
}

void onWarning(png_structp /*png*/, png_const_charp /*message*/) {}

void onWrite(png_structp png, png_bytep data, png_size_t n) {
  auto* ctx = static_cast<WriteContext*>(png_get_io_ptr(png));
  ctx->out->insert(ctx->out->end(), data, data + n);
}

void onFlush(png_structp /*png*/) {}

// The libpng part of encodePng, in a function of its own: no C++ object with a destructor lives in
// the frame that setjmp/longjmp cross.
bool encodeRows(WriteContext* ctx, const std::uint8_t* pixels, int width, int height, int channels,
                std::size_t stride) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, ctx, onError, onWarning);
  if (png == nullptr) {
    std::snprintf(ctx->message, sizeof ctx->message, "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, ctx, onWrite, onFlush);
  // Fast settings, as OpenCV's default PNG writer: speed over size for rendered sequences.
  png_set_compression_level(png, Z_BEST_SPEED);
  png_set_compression_strategy(png, Z_RLE);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (channels == 3) png_set_bgr(png);
  for (int y = 0; y < height; ++y) {
    png_write_row(png, pixels + static_cast<std::size_t>(y) * stride);
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::string checkPngStructure(const std::vector<std::uint8_t>& bytes) {
  return png::walkChunks(bytes.data(), bytes.size(), [](const png::Chunk&) { return true; });
}

Expected<ImageU8> decodePngGrayLibpng(const std::vector<std::uint8_t>& bytes,
                                      const std::string& where) {
  // libpng is not handed a file that fails this: its messages are less clear.
  const std::string problem = checkPngStructure(bytes);
  if (!problem.empty()) return makeError(where, "cannot decode image: " + problem);
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()) == 0) {
    return makeError(where, std::string("cannot decode image: ") + image.message);
  }
  // A header claiming more pixels than the file's data could inflate to (at least one bit per
  // pixel) is damaged: nothing is allocated for it.
  const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
  if (pixels / 8 > png::kMaxInflateRatio * bytes.size()) {
    png_image_free(&image);
    return makeError(where, "cannot decode image: its size does not match its data (corrupt file)");
  }
  ImageU8 out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.pixels.resize(pixels);
  bool ok = false;
  if ((image.format & PNG_FORMAT_FLAG_LINEAR) != 0) {
    // 16-bit input: read 16-bit luminance and keep the high byte (what OpenCV does); libpng's own
    // 8-bit output would apply an sRGB curve.
    image.format = PNG_FORMAT_LINEAR_Y;
    std::vector<std::uint16_t> wide(out.pixels.size());
    ok = png_image_finish_read(&image, nullptr, wide.data(), 0, nullptr) != 0;
    for (std::size_t i = 0; ok && i < wide.size(); ++i) {
      out.pixels[i] = static_cast<std::uint8_t>(wide[i] >> 8);
    }
  } else {
    image.format = PNG_FORMAT_GRAY;
    ok = png_image_finish_read(&image, nullptr, out.pixels.data(), 0, nullptr) != 0;
  }
  if (!ok) {
    const std::string message = image.message;
    png_image_free(&image);
    return makeError(where, "cannot decode image: " + message);
  }
  return out;
}

Expected<ImageU8> decodePngGray(const std::vector<std::uint8_t>& bytes, const std::string& where) {
  // The fast path checks every chunk itself; whatever it declines, libpng decodes or explains.
  if (auto image = decodeGray8Png(bytes.data(), bytes.size())) return std::move(*image);
  return decodePngGrayLibpng(bytes, where);
}

Expected<std::vector<std::uint8_t>> encodePng(const std::uint8_t* pixels, int width, int height,
                                              int channels, std::size_t stride,
                                              const std::string& where) {
  if (width <= 0 || height <= 0 || (channels != 1 && channels != 3) ||
      stride < static_cast<std::size_t>(width) * static_cast<std::size_t>(channels)) {
    return makeError(where, "cannot encode PNG: bad image size or channel count");
  }
  if (channels == 1) {
    auto png = encodeGray8Png(pixels, width, height, stride);
    if (png.empty()) return makeError(where, "cannot encode PNG: image too large or out of memory");
    return png;
  }
  std::vector<std::uint8_t> bytes;
  bytes.reserve(static_cast<std::size_t>(width) * height * channels / 2);
  WriteContext ctx;
  ctx.out = &bytes;
  if (!encodeRows(&ctx, pixels, width, height, channels, stride)) {
    return makeError(where, std::string("cannot encode PNG: ") + ctx.message);
  }
  return bytes;
}

Expected<std::vector<std::uint8_t>> encodePng(const ImageU8& image, const std::string& where) {
  return encodePng(image.pixels.data(), image.width, image.height, 1,
                   static_cast<std::size_t>(image.width), where);
}

Status writePng(const std::filesystem::path& path, const std::uint8_t* pixels, int width,
                int height, int channels, std::size_t stride) {
  const std::string where = path.string();
  auto bytes = encodePng(pixels, width, height, channels, stride, where);
  if (!bytes) return bytes.error();
  std::FILE* f = std::fopen(where.c_str(), "wb");
  if (f == nullptr) return makeError(where, "cannot write PNG (cannot create the file)");
  bool ok = std::fwrite(bytes->data(), 1, bytes->size(), f) == bytes->size();
  ok = std::fclose(f) == 0 && ok;
  if (!ok) return makeError(where, "cannot write PNG (write failed)");
  return Status::ok();
}

Status writePng(const std::filesystem::path& path, const ImageU8& image) {
  return writePng(path, image.pixels.data(), image.width, image.height, 1,
                  static_cast<std::size_t>(image.width));
}

}  // namespace dsvio::io
