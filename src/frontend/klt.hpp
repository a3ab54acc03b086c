// Thin, checked wrappers around OpenCV's pyramidal Lucas-Kanade: pyramid building (kept and reused
// across frames and for the stereo step, so each image's pyramid is built once) and point tracking
// from an initial guess with an image-bounds check.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "frontend/tracker_config.hpp"

namespace dsvio::frontend {

using Pyramid = std::vector<cv::Mat>;

// Pyramid of config.pyramid_levels levels above `image`, padded for the KLT window; with
// derivatives when it will serve as the "previous" image of a KLT call (saves recomputing them).
Pyramid buildPyramid(const cv::Mat& image, const TrackerConfig& config, bool with_derivatives);

// Tracks `from` (in prev) into next using pyramid levels max_level..0 (at most the pyramids'
// levels). `to` holds the initial guesses on input and the results on output; ok[i] is 1 when KLT
// converged and the result lies at least border_px inside the image. The cost grows with the
// number of levels (each level costs about as much as the full-resolution one), so good guesses
// are tracked with few levels.
void trackKlt(const Pyramid& prev, const Pyramid& next, const std::vector<cv::Point2f>& from,
              std::vector<cv::Point2f>& to, std::vector<std::uint8_t>& ok,
              const TrackerConfig& config, const cv::Size& image_size, int max_level);

// Sets OpenCV's worker thread count (a process-wide OpenCV setting; 1 = the single-core figures).
void setOpenCvThreads(int threads);

}  // namespace dsvio::frontend
