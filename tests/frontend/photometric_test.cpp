#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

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
