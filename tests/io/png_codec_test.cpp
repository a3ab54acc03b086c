// io/png_codec against OpenCV's codec (which io used before): decoding gives OpenCV's pixels for
// gray images of every bit depth and filter OpenCV writes; what we encode (gray and BGR) OpenCV
// reads back unchanged; bad bytes are one-line errors. The real EuRoC images:
// png_codec_real_data_test.cpp.
#include "io/png_codec.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <vector>

namespace dsvio::io {
namespace {

cv::Mat randomImage(int rows, int cols, int type, unsigned seed) {
  cv::Mat m(rows, cols, type);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, type == CV_16UC1 ? 65536 : 256);
  // Smooth part too, so that every PNG filter type gets used.
  for (int y = 0; y < rows / 2; ++y) {
    for (int x = 0; x < cols; ++x) {
      if (type == CV_8UC1) m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(x + 2 * y);
    }
  }
  return m;
}

std::vector<std::uint8_t> encodeWithOpenCv(const cv::Mat& m, int level) {
  std::vector<std::uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(".png", m, bytes, {cv::IMWRITE_PNG_COMPRESSION, level}));
  return bytes;
}

TEST(PngCodec, DecodesWhatOpenCvDecodes) {
  for (int level : {0, 1, 6, 9}) {
    const cv::Mat gray = randomImage(37, 53, CV_8UC1, 1 + level);
    const auto bytes = encodeWithOpenCv(gray, level);
    auto ours = decodePngGray(bytes, "gray.png");
    ASSERT_TRUE(ours.isOk()) << ours.message();
    ASSERT_EQ(ours->width, 53);
    ASSERT_EQ(ours->height, 37);
    const cv::Mat theirs = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
    EXPECT_EQ(0, std::memcmp(theirs.data, ours->pixels.data(), ours->pixels.size()));
  }
  // 16-bit gray: the high byte, as OpenCV's IMREAD_GRAYSCALE.
  const cv::Mat wide = randomImage(9, 11, CV_16UC1, 7);
  const auto bytes16 = encodeWithOpenCv(wide, 3);
  auto ours16 = decodePngGray(bytes16, "wide.png");
  ASSERT_TRUE(ours16.isOk()) << ours16.message();
  const cv::Mat theirs16 = cv::imdecode(bytes16, cv::IMREAD_GRAYSCALE);
  EXPECT_EQ(0, std::memcmp(theirs16.data, ours16->pixels.data(), ours16->pixels.size()));
}

TEST(PngCodec, EncodesWhatOpenCvReadsBack) {
  const cv::Mat gray = randomImage(40, 31, CV_8UC1, 3);
  auto bytes = encodePng(gray.data, gray.cols, gray.rows, 1, gray.step, "g.png");
  ASSERT_TRUE(bytes.isOk()) << bytes.message();
  const cv::Mat back = cv::imdecode(*bytes, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(back, gray, cv::NORM_INF), 0.0);
  // Rows with padding between them (a region of a larger image).
  const cv::Mat wide = randomImage(40, 45, CV_8UC1, 4);
  const cv::Mat region = wide(cv::Rect(3, 0, 31, 40));
  auto padded = encodePng(region.data, region.cols, region.rows, 1, region.step, "p.png");
  ASSERT_TRUE(padded.isOk()) << padded.message();
  EXPECT_EQ(cv::norm(cv::imdecode(*padded, cv::IMREAD_UNCHANGED), region, cv::NORM_INF), 0.0);

  cv::Mat bgr(20, 17, CV_8UC3);
  cv::randu(bgr, 0, 256);
  auto colour = encodePng(bgr.data, bgr.cols, bgr.rows, 3, bgr.step, "c.png");
  ASSERT_TRUE(colour.isOk()) << colour.message();
  const cv::Mat back3 = cv::imdecode(*colour, cv::IMREAD_COLOR);
  ASSERT_EQ(back3.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(back3, bgr, cv::NORM_INF), 0.0);  // channel order kept (BGR)

  EXPECT_FALSE(encodePng(gray.data, 0, 5, 1, 0, "x.png").isOk());
  EXPECT_FALSE(encodePng(gray.data, 5, 5, 2, 10, "x.png").isOk());
}

TEST(PngCodec, BadBytesAreOneLineErrors) {
  const cv::Mat gray = randomImage(16, 16, CV_8UC1, 5);
  auto bytes = encodeWithOpenCv(gray, 1);
  bytes.resize(bytes.size() / 2);
  auto cut = decodePngGray(bytes, "cut.png");
  ASSERT_FALSE(cut.isOk());
  EXPECT_EQ(cut.message().rfind("cut.png: cannot decode image", 0), 0u) << cut.message();
  EXPECT_EQ(cut.message().find('\n'), std::string::npos);
  auto junk = decodePngGray({1, 2, 3}, "junk.png");
  EXPECT_FALSE(junk.isOk());
}

}  // namespace
}  // namespace dsvio::io
