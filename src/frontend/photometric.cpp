#include "frontend/photometric.hpp"

#include <array>
#include <cstdint>
#include <opencv2/imgproc.hpp>

namespace dsvio::frontend {

namespace {
std::array<double, 256> cumulativeHistogram(const cv::Mat& image, int stride) {
  // Integer counts in four tables, one per pixel of every four: an increment need not wait on the
  // previous one to the same bin (neighbouring pixels mostly share it). The sum is the same count.
  std::array<std::array<std::uint32_t, 256>, 4> count{};
  for (int y = 0; y < image.rows; y += stride) {
    const auto* row = image.ptr<std::uint8_t>(y);
    int x = 0, k = 0;
    for (; x + 3 * stride < image.cols; x += 4 * stride) {
      ++count[0][row[x]];
      ++count[1][row[x + stride]];
      ++count[2][row[x + 2 * stride]];
      ++count[3][row[x + 3 * stride]];
    }
    for (; x < image.cols; x += stride, ++k) ++count[k][row[x]];
  }
  std::array<double, 256> cdf{};
  double total = 0.0;
  for (int i = 0; i < 256; ++i) {
    total += count[0][i] + count[1][i] + count[2][i] + count[3][i];
    cdf[i] = total;
  }
  if (total > 0) {
    for (double& c : cdf) c /= total;
  }
  return cdf;
}
}  // namespace

cv::Mat histogramMatchingLut(const cv::Mat& source, const cv::Mat& reference, int stride) {
  cv::Mat lut(1, 256, CV_8U);
  const auto src = cumulativeHistogram(source, stride);
  const auto ref = cumulativeHistogram(reference, stride);
  // Each source level goes to the reference level whose CDF first reaches the CDF at the middle of
  // that source bin (mid-bin keeps a uniform source image's single level where it is when the
  // reference equals it).
  int r = 0;
  for (int s = 0; s < 256; ++s) {
    const double below = s > 0 ? src[s - 1] : 0.0;
    const double target = 0.5 * (below + src[s]);
    while (r < 255 && ref[r] < target) ++r;
    lut.at<std::uint8_t>(0, s) = static_cast<std::uint8_t>(r);
  }
  return lut;
}

void preprocessStereo(const cv::Mat& left_raw, const cv::Mat& right_raw,
                      const TrackerConfig& config, cv::Mat& left_out, cv::Mat& right_out) {
  switch (config.photometric) {
    case PhotometricMode::kNone:
      left_out = left_raw;
      right_out = right_raw;
      return;
    case PhotometricMode::kMatchRightToLeft:
      left_out = left_raw;
      cv::LUT(right_raw, histogramMatchingLut(right_raw, left_raw), right_out);
      return;
    case PhotometricMode::kEqualize:
      cv::equalizeHist(left_raw, left_out);
      cv::equalizeHist(right_raw, right_out);
      return;
    case PhotometricMode::kClahe: {
      const auto clahe = cv::createCLAHE(config.clahe_clip_limit,
                                         cv::Size(config.clahe_tiles, config.clahe_tiles));
      clahe->apply(left_raw, left_out);
      clahe->apply(right_raw, right_out);
      return;
    }
  }
}

}  // namespace dsvio::frontend
