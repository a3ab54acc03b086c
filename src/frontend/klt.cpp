#include "frontend/klt.hpp"

#include <algorithm>
#include <opencv2/video/tracking.hpp>

namespace dsvio::frontend {

namespace {
cv::Size window(const TrackerConfig& c) { return {c.patch_size_px, c.patch_size_px}; }
}  // namespace

Pyramid buildPyramid(const cv::Mat& image, const TrackerConfig& config, bool with_derivatives) {
  Pyramid pyramid;
  if (image.empty()) return pyramid;
  cv::buildOpticalFlowPyramid(image, pyramid, window(config), config.pyramid_levels,
                              with_derivatives);
  return pyramid;
}

void trackKlt(const Pyramid& prev, const Pyramid& next, const std::vector<cv::Point2f>& from,
              std::vector<cv::Point2f>& to, std::vector<std::uint8_t>& ok,
              const TrackerConfig& config, const cv::Size& image_size, int max_level) {
  ok.assign(from.size(), 0);
  if (from.empty() || prev.empty() || next.empty()) return;
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                  config.klt_max_iterations, config.klt_epsilon);
  const int level = std::max(0, std::min(max_level, config.pyramid_levels));
  // No error output: OpenCV then skips a pass over each point's window, and its one use of that
  // pass (dropping points far outside the image) is within the border check below.
  cv::calcOpticalFlowPyrLK(prev, next, from, to, ok, cv::noArray(), window(config), level, criteria,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  const float b = static_cast<float>(config.border_px);
  const float x_max = static_cast<float>(image_size.width - 1) - b;
  const float y_max = static_cast<float>(image_size.height - 1) - b;
  for (size_t i = 0; i < from.size(); ++i) {
    const cv::Point2f& p = to[i];
    if (ok[i] && !(p.x >= b && p.y >= b && p.x <= x_max && p.y <= y_max)) ok[i] = 0;
  }
}

void setOpenCvThreads(int threads) { cv::setNumThreads(threads); }

}  // namespace dsvio::frontend
