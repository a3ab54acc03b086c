#include <gtest/gtest.h>

#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "frontend/photometric.hpp"
#include "synthetic_views.hpp"

namespace dsvio::frontend {
namespace {

cv::Mat texture8u() {
  cv::Mat t = test::makeTexture(256, 3), out;
  t.convertTo(out, CV_8U);
  return out;
}

TEST(Photometric, HistogramMatchingUndoesAGainWithSaturation) {
  const cv::Mat left = texture8u();
  cv::Mat right;
  left.convertTo(right, CV_8U, 1.6);  // saturates above 159
  cv::Mat mapped;
  cv::LUT(right, histogramMatchingLut(right, left, 1), mapped);
  cv::Mat diff;
  cv::absdiff(mapped, left, diff);
  // Unsaturated pixels come back within the quantisation of the 1.6x mapping.
  cv::Mat unsaturated = left < 150;
  EXPECT_LT(cv::mean(diff, unsaturated)[0], 1.5);
  // Saturated pixels map to the upper part of the left histogram, not to 255.
  cv::Mat saturated = right == 255;
  ASSERT_GT(cv::countNonZero(saturated), 100);
  EXPECT_LT(cv::mean(mapped, saturated)[0], 230.0);
  EXPECT_GT(cv::mean(mapped, saturated)[0], 150.0);
}

// The matching rule written out plainly: CDFs from every stride-th pixel of every stride-th row,
// each source level to the first reference level whose CDF reaches its mid-bin CDF.
cv::Mat plainMatchingLut(const cv::Mat& source, const cv::Mat& reference, int stride) {
  auto cdf = [stride](const cv::Mat& image) {
    std::vector<double> c(256, 0.0);
    double total = 0.0;
    for (int y = 0; y < image.rows; y += stride) {
      for (int x = 0; x < image.cols; x += stride) {
        c[image.at<std::uint8_t>(y, x)] += 1.0;
        total += 1.0;
      }
    }
    for (int i = 1; i < 256; ++i) c[i] += c[i - 1];
    for (double& v : c) v /= total;
    return c;
  };
  const std::vector<double> src = cdf(source), ref = cdf(reference);
  cv::Mat lut(1, 256, CV_8U);
  for (int s = 0; s < 256; ++s) {
    const double target = 0.5 * ((s > 0 ? src[s - 1] : 0.0) + src[s]);
    int r = 0;
    while (r < 255 && ref[r] < target) ++r;
    lut.at<std::uint8_t>(0, s) = static_cast<std::uint8_t>(r);
  }
  return lut;
}

TEST(Photometric, HistogramMatchingCountsEveryStridedPixel) {
  cv::RNG rng(7);
  for (int cols : {37, 38, 39, 40, 41}) {
    // Few levels, so that a pixel counted twice or missed moves a CDF step across a mid-bin.
    cv::Mat source(23, cols, CV_8U), reference(23, cols, CV_8U);
    rng.fill(source, cv::RNG::UNIFORM, 0, 12);
    rng.fill(reference, cv::RNG::UNIFORM, 3, 9);
    for (int stride : {1, 2, 3}) {
      const cv::Mat expected = plainMatchingLut(source, reference, stride);
      EXPECT_EQ(cv::countNonZero(histogramMatchingLut(source, reference, stride) != expected), 0)
          << cols << " columns, stride " << stride;
    }
  }
}

TEST(Photometric, IdenticalAndUniformImagesMapToThemselves) {
  const cv::Mat img = texture8u();
  cv::Mat mapped;
  cv::LUT(img, histogramMatchingLut(img, img, 1), mapped);
  EXPECT_EQ(cv::countNonZero(mapped != img), 0);
  const cv::Mat flat(20, 20, CV_8U, cv::Scalar(77));
  EXPECT_EQ(histogramMatchingLut(flat, flat).at<std::uint8_t>(0, 77), 77);
}

TEST(Photometric, ModesTouchTheExpectedImages) {
  const cv::Mat left = texture8u();
  cv::Mat right;
  left.convertTo(right, CV_8U, 0.7);
  TrackerConfig c;
  cv::Mat l, r;
  c.photometric = PhotometricMode::kNone;
  preprocessStereo(left, right, c, l, r);
  EXPECT_EQ(l.data, left.data);
  EXPECT_EQ(r.data, right.data);
  c.photometric = PhotometricMode::kMatchRightToLeft;
  preprocessStereo(left, right, c, l, r);
  EXPECT_EQ(l.data, left.data);  // the left image (temporal tracking) is left alone
  EXPECT_NEAR(cv::mean(r)[0], cv::mean(left)[0], 2.0);
  c.photometric = PhotometricMode::kEqualize;
  preprocessStereo(left, right, c, l, r);
  EXPECT_NEAR(cv::mean(l)[0], cv::mean(r)[0], 3.0);
}

}  // namespace
}  // namespace dsvio::frontend
