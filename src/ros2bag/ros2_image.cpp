#include "ros2bag/ros2_image.hpp"

// clang-format off
#include <cstdio>  // jpeglib.h needs FILE
#include <jpeglib.h>
// clang-format on

#include <csetjmp>
#include <vector>

#include "io/png_codec.hpp"

namespace dsvio::ros2 {
namespace {

// Bytes per pixel and the offsets of R, G, B in a pixel (-1: gray).
struct Layout {
  int bytes = 0;
  int r = -1, g = -1, b = -1;
};

bool layoutOf(const std::string& encoding, Layout* layout) {
  if (encoding == "mono8" || encoding == "8UC1")
    *layout = {1};
  else if (encoding == "mono16" || encoding == "16UC1")
    *layout = {2};
  else if (encoding == "rgb8")
    *layout = {3, 0, 1, 2};
  else if (encoding == "bgr8")
    *layout = {3, 2, 1, 0};
  else if (encoding == "rgba8")
    *layout = {4, 0, 1, 2};
  else if (encoding == "bgra8")
    *layout = {4, 2, 1, 0};
  else
    return false;
  return true;
}

// OpenCV's fixed-point RGB to gray for 8 bits (weights 0.299, 0.587, 0.114 in 14 bits).
std::uint8_t luminance(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  return static_cast<std::uint8_t>((r * 4899 + g * 9617 + b * 1868 + (1 << 13)) >> 14);
}

struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = {};
};

void onJpegError(j_common_ptr info) {
  auto* err = reinterpret_cast<JpegError*>(info->err);
  info->err->format_message(info, err->message);
  std::longjmp(err->jump, 1);
}

void ignoreJpegMessage(j_common_ptr, int) {}

// Only plain data lives across setjmp (the decompressor and the output image are set up first).
bool decodeJpeg(const std::uint8_t* bytes, std::size_t size, ImageU8* out, std::string* problem) {
  jpeg_decompress_struct info{};
  JpegError err{};
  info.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = onJpegError;
  err.mgr.emit_message = ignoreJpegMessage;
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&info);
    *problem = std::string("corrupt JPEG: ") + err.message;
    return false;
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, bytes, static_cast<unsigned long>(size));
  jpeg_read_header(&info, TRUE);
  info.out_color_space = JCS_GRAYSCALE;
  jpeg_start_decompress(&info);
  if (static_cast<std::uint64_t>(info.output_width) * info.output_height > (1u << 28)) {
    jpeg_destroy_decompress(&info);
    *problem = "JPEG of " + std::to_string(info.output_width) + "x" +
               std::to_string(info.output_height) + " pixels is implausibly large";
    return false;
  }
  out->width = static_cast<int>(info.output_width);
  out->height = static_cast<int>(info.output_height);
  out->pixels.resize(static_cast<std::size_t>(info.output_width) * info.output_height);
  while (info.output_scanline < info.output_height) {
    JSAMPROW row = out->pixels.data() + static_cast<std::size_t>(info.output_scanline) * out->width;
    jpeg_read_scanlines(&info, &row, 1);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return true;
}

Expected<ImageU8> compressedToGray(const std::uint8_t* bytes, std::size_t size,
                                   const std::string& format, const std::string& where) {
  static const std::uint8_t kPng[4] = {0x89, 'P', 'N', 'G'};
  if (size >= 4 && std::equal(kPng, kPng + 4, bytes)) {
    return io::decodePngGray(std::vector<std::uint8_t>(bytes, bytes + size), where);
  }
  if (size >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) {
    ImageU8 image;
    std::string problem;
    if (!decodeJpeg(bytes, size, &image, &problem)) return makeError(where, problem);
    return image;
  }
  return makeError(where, "compressed image (format '" + format +
                              "') is neither PNG nor JPEG (dsvio decodes png and jpeg)");
}

}  // namespace

std::string rawImageProblem(const ImageHead& head) {
  Layout layout;
  if (!layoutOf(head.encoding, &layout)) {
    return "image encoding '" + head.encoding +
           "' is not supported (dsvio reads mono8, mono16, rgb8, bgr8, rgba8, bgra8)";
  }
  if (head.width == 0 || head.height == 0) {
    return "image is empty (" + std::to_string(head.width) + "x" + std::to_string(head.height) +
           ")";
  }
  const std::uint64_t row_bytes = static_cast<std::uint64_t>(head.width) * layout.bytes;
  if (head.step < row_bytes) {
    return "image step " + std::to_string(head.step) + " is shorter than a row of " +
           std::to_string(row_bytes) + " bytes";
  }
  const std::uint64_t expected = static_cast<std::uint64_t>(head.step) * head.height;
  if (head.data_bytes != expected) {
    return "image data has " + std::to_string(head.data_bytes) + " bytes, height * step is " +
           std::to_string(expected);
  }
  return {};
}

Expected<ImageU8> imageToGray(const ImageHead& head, const std::uint8_t* cdr, std::size_t size,
                              const std::string& where) {
  if (head.data_offset > size || head.data_bytes > size - head.data_offset) {
    return makeError(where, "image data lie outside the message");
  }
  const std::uint8_t* data = cdr + head.data_offset;
  if (head.kind == ImageKind::kCompressed) {
    return compressedToGray(data, head.data_bytes, head.format, where);
  }
  const std::string problem = rawImageProblem(head);
  if (!problem.empty()) return makeError(where, problem);
  Layout layout;
  layoutOf(head.encoding, &layout);
  ImageU8 image;
  image.width = static_cast<int>(head.width);
  image.height = static_cast<int>(head.height);
  image.pixels.resize(static_cast<std::size_t>(head.width) * head.height);
  // mono16: the most significant byte, wherever the message's byte order puts it.
  const int high_byte = head.big_endian ? 0 : 1;
  for (std::uint32_t y = 0; y < head.height; ++y) {
    const std::uint8_t* row = data + static_cast<std::size_t>(y) * head.step;
    std::uint8_t* dest = image.pixels.data() + static_cast<std::size_t>(y) * head.width;
    for (std::uint32_t x = 0; x < head.width; ++x) {
      const std::uint8_t* px = row + static_cast<std::size_t>(x) * layout.bytes;
      if (layout.bytes == 1)
        dest[x] = px[0];
      else if (layout.bytes == 2)
        dest[x] = px[high_byte];
      else
        dest[x] = luminance(px[layout.r], px[layout.g], px[layout.b]);
    }
  }
  return image;
}

}  // namespace dsvio::ros2
