// io/png_codec on the real EuRoC images: decoding (through the fast path, io/png_gray8, and
// through libpng) gives OpenCV's pixels.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "common/test_data.hpp"
#include "io/png_codec.hpp"
#include "io/png_gray8.hpp"

namespace dsvio::io {
namespace {

TEST(PngCodec, RealEurocImagesDecodeAsOpenCvDecodesThem) {
  DSVIO_REQUIRE_EUROC(mh, "MH_01_easy_0to10s");
  int checked = 0;
  for (const auto& e : std::filesystem::directory_iterator(mh / "mav0" / "cam1" / "data")) {
    if (checked++ == 10) break;
    std::ifstream in(e.path(), std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                          std::istreambuf_iterator<char>());
    auto ours = decodePngGray(bytes, e.path().string());
    ASSERT_TRUE(ours.isOk()) << ours.message();
    // Through the fast decoder (io/png_gray8), and libpng agrees.
    ASSERT_TRUE(decodeGray8Png(bytes.data(), bytes.size()).has_value()) << e.path();
    const auto libpng = decodePngGrayLibpng(bytes, e.path().string());
    ASSERT_TRUE(libpng.isOk()) << libpng.message();
    EXPECT_EQ(libpng->pixels, ours->pixels);
    const cv::Mat theirs = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
    ASSERT_EQ(theirs.total(), ours->pixels.size());
    EXPECT_EQ(0, std::memcmp(theirs.data, ours->pixels.data(), ours->pixels.size())) << e.path();
  }
  EXPECT_EQ(checked, 11);
}

}  // namespace
}  // namespace dsvio::io
