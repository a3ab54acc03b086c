// Debug images of the tracker: left and right images side by side, each feature drawn at its
// current position with its recent trail (left) and a line to its stereo match (right); colour
// encodes track age. Written as PNG by `dsvio track --video DIR`.
#pragma once

#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <opencv2/core.hpp>

#include "camera/rig_calibration.hpp"
#include "core/feature_measurements.hpp"
#include "core/status.hpp"
#include "core/types.hpp"

namespace dsvio::frontend {

class TrackDrawer {
 public:
  explicit TrackDrawer(const StereoRigCalibration& rig, int trail_frames = 10);
  // Adds the frame to the trail history and returns the BGR side-by-side image.
  cv::Mat draw(const StereoImages& images, const FeatureMeasurements& measurements);

 private:
  StereoRigCalibration rig_;
  int trail_frames_;
  std::map<std::uint64_t, std::deque<cv::Point2f>> trails_;  // left pixels, newest last
  std::map<std::uint64_t, int> age_;
};

// Writes an 8-bit image as PNG ("FILE: cannot write" on failure).
Status writePng(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace dsvio::frontend
