// Whether the right image of a frame can be used for stereo matching, checked cheaply: absent,
// uniform (black, saturated or a lens cap: too little contrast on a pixel subsample to match on),
// or frozen (bit-identical to the previous right image while the left one changed). A frame
// failing it is tracked on cam0 alone (monocular) until the right camera delivers again.
#pragma once

#include "core/types.hpp"

namespace dsvio::frontend {

enum class RightImageState { kUsable, kAbsent, kUniform, kFrozen };
const char* toString(RightImageState state);

// Standard deviation of the intensity over a regular subsample of pixels.
double subsampledIntensityStd(const ImageU8& image);

class RightCameraCheck {
 public:
  // Images below this intensity standard deviation carry nothing to match on.
  static constexpr double kMinIntensityStd = 2.0;

  RightImageState check(const ImageU8& left, const ImageU8& right);

 private:
  // The previous pair's pixels, compared exactly: a live camera's image differs from its
  // predecessor within the first bytes, so the comparison costs next to nothing.
  bool has_prev_ = false;
  ImageU8 prev_left_, prev_right_;
};

}  // namespace dsvio::frontend
