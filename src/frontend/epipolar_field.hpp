// Splits the epipolar error of stereo matches into its two causes, so that a user (or the realism
// benchmark) can tell a calibration error from noisy matching:
//   - the field: the part that is a smooth function of where the match lies in the left image.
//     Errors of intrinsics, distortion and stereo extrinsics all move the epipolar lines smoothly
//     over the image, so they show up here;
//   - the per-match part: what is left, each match's own error (image noise, blur, patches that
//     differ between the two views at depth edges or on shiny surfaces).
// The field is a bivariate cubic in the normalized left coordinates, fitted to the signed errors
// by iteratively reweighted least squares (Huber, then Tukey weights; scale from the median
// absolute deviation), so gross mismatches do not bend it. Deterministic (no sampling). It needs
// matches that motion spreads over the image: at rest the same hundred features repeat, and their
// own lasting errors are fitted as a field, so at rest the field overstates the calibration's part
// (docs/realism.md).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace dsvio::frontend {

struct EpipolarSample {
  Eigen::Vector2d xy0 = Eigen::Vector2d::Zero();  // normalized left coordinates of the match
  double signed_px = 0.0;                         // signed distance to the epipolar line [px]
};

struct EpipolarField {
  bool fitted = false;  // false with under kMinEpipolarFieldSamples samples or a non-finite one
  std::size_t samples = 0;
  double field_rms_px = 0.0;         // RMS of the fitted field over the samples
  double per_match_median_px = 0.0;  // median |signed error - field|
};

// Ten cubic coefficients need many more samples than that to be told from the noise.
constexpr std::size_t kMinEpipolarFieldSamples = 100;

EpipolarField fitEpipolarField(const std::vector<EpipolarSample>& samples);

}  // namespace dsvio::frontend
