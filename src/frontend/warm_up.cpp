#include "frontend/warm_up.hpp"

#include <cstdint>
#include <mutex>
#include <vector>

#include "frontend/grid_detector.hpp"
#include "frontend/klt.hpp"
#include "frontend/photometric.hpp"

namespace dsvio::frontend {

namespace {
// A fixed, corner-rich texture (no random state touched: OpenCV's global RNG stays as it was).
cv::Mat syntheticImage(int width, int height, int shift) {
  cv::Mat image(height, width, CV_8U);
  for (int y = 0; y < height; ++y) {
    std::uint8_t* row = image.ptr<std::uint8_t>(y);
    for (int x = 0; x < width; ++x) {
      const int u = x + shift;
      row[x] = static_cast<std::uint8_t>((((u / 9) ^ (y / 7)) & 1) * 160 + ((u * 7 + y * 13) & 63));
    }
  }
  return image;
}

void warmUp(int width, int height, const TrackerConfig& config) {
  const cv::Mat left_raw = syntheticImage(width, height, 0);
  const cv::Mat right_raw = syntheticImage(width, height, 3);
  const cv::Size size(width, height);
  // Two rounds, as two frames: the second allocates while the first's pyramid is still held, as
  // the tracker does with its previous left pyramid.
  Pyramid previous;
  for (int round = 0; round < 2; ++round) {
    cv::Mat left, right;
    preprocessStereo(left_raw, right_raw, config, left, right);
    Pyramid left_pyr = buildPyramid(left, config, true);
    const Pyramid right_pyr = buildPyramid(right, config, false);
    const std::vector<DetectedCorner> corners = detectOnGrid(left, {}, config);
    std::vector<cv::Point2f> from;
    for (const DetectedCorner& c : corners) from.push_back(c.pt);
    std::vector<cv::Point2f> to = from;
    std::vector<std::uint8_t> ok;
    trackKlt(left_pyr, right_pyr, from, to, ok, config, size, config.pyramid_levels);
    to = from;
    trackKlt(left_pyr, right_pyr, from, to, ok, config, size, 0);
    if (!previous.empty()) {
      to = from;
      trackKlt(previous, left_pyr, from, to, ok, config, size, config.predicted_levels);
    }
    previous = std::move(left_pyr);
  }
}

}  // namespace

void warmUpImagePipeline(int width, int height, const TrackerConfig& config) {
  if (width <= 0 || height <= 0) return;
  // Once per process: the code stays mapped and the freed buffers stay in the allocator.
  static std::once_flag once;
  std::call_once(once, [&] { warmUp(width, height, config); });
}

}  // namespace dsvio::frontend
