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

std::uint64_t imageHash(const ImageU8& image) {
  std::uint64_t h = 1469598103934665603ull;
  for (const std::uint8_t p : image.pixels) {
    h ^= p;
    h *= 1099511628211ull;
  }
  return h;
}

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
  const std::uint64_t left_hash = imageHash(left), right_hash = imageHash(right);
  const bool frozen = has_prev_ && right_hash == prev_right_hash_ && left_hash != prev_left_hash_;
  has_prev_ = true;
  prev_left_hash_ = left_hash;
  prev_right_hash_ = right_hash;
  if (frozen) return RightImageState::kFrozen;
  if (subsampledIntensityStd(right) < kMinIntensityStd) return RightImageState::kUniform;
  return RightImageState::kUsable;
}

}  // namespace dsvio::frontend
