// Photometric preprocessing before KLT. The V2_03 failure of S-MSCKF comes from the right camera
// seeing the scene brighter than the left: plain SSD-based KLT then drifts or fails on stereo
// matching. Matching the right image's histogram to the left one removes a global gain/offset (and
// monotone nonlinearities such as saturation) while leaving the left image, and therefore temporal
// tracking, untouched.
#pragma once

#include <opencv2/core.hpp>

#include "frontend/tracker_config.hpp"

namespace dsvio::frontend {

// 256-entry CV_8U lookup table mapping `source` intensities so that the mapped histogram follows
// the one of `reference` (monotone CDF matching). Histograms are computed on every `stride`-th row
// and column. Uniform images map to themselves.
cv::Mat histogramMatchingLut(const cv::Mat& source, const cv::Mat& reference, int stride = 2);

// Applies config.photometric to a raw stereo pair. Outputs may share data with the inputs when the
// mode leaves an image unchanged.
void preprocessStereo(const cv::Mat& left_raw, const cv::Mat& right_raw,
                      const TrackerConfig& config, cv::Mat& left_out, cv::Mat& right_out);

}  // namespace dsvio::frontend
