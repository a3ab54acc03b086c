#include "frontend/right_camera_check.hpp"

#include <algorithm>
#include <cmath>

namespace dsvio::frontend {

const char* toString(RightImageState state) {
  switch (state) {
    case RightImageState::kUsable:
      return "usable";
    case RightImageState::kAbsent:
      return "absent";
    case RightImageState::kUniform:
      return "uniform";
    case RightImageState::kFrozen:
      return "frozen";
  }
  return "?";
}

namespace {

bool samePixels(const ImageU8& a, const ImageU8& b) {
  return a.width == b.width && a.height == b.height && a.pixels == b.pixels;
}

}  // namespace

double subsampledIntensityStd(const ImageU8& image) {
  constexpr int kStep = 7;
  double sum = 0.0, sum2 = 0.0;
  std::size_t n = 0;
  for (int y = 0; y < image.height; y += kStep) {
    const std::uint8_t* row = image.pixels.data() + static_cast<std::size_t>(y) * image.width;
    for (int x = 0; x < image.width; x += kStep) {
      const double v = row[x];
      sum += v;
      sum2 += v * v;
      ++n;
    }
  }
  if (n == 0) return 0.0;
  const double mean = sum / static_cast<double>(n);
  return std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - mean * mean));
}

RightImageState RightCameraCheck::check(const ImageU8& left, const ImageU8& right) {
  if (right.empty()) {
    has_prev_ = false;
    return RightImageState::kAbsent;
  }
  const bool frozen = has_prev_ && samePixels(right, prev_right_) && !samePixels(left, prev_left_);
  has_prev_ = true;
  prev_left_ = left;
  prev_right_ = right;
  if (frozen) return RightImageState::kFrozen;
  if (subsampledIntensityStd(right) < kMinIntensityStd) return RightImageState::kUniform;
  return RightImageState::kUsable;
}

}  // namespace dsvio::frontend
