// A visual veto for static initialization. An IMU cannot tell rest from constant velocity (nor,
// with variance-based tests, from a steady turn), but the images can: at rest tracked features do
// not move. Per frame we take the median image displacement of the features tracked from the
// previous frame (by id, in cam0 pixels through the mean focal length). The window is visually
// still when every frame in it with enough matched features moved less than the threshold; frames
// with too few features (no texture) cannot veto, so the IMU decides alone there.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "core/feature_measurements.hpp"
#include "core/time.hpp"

namespace dsvio::pipeline {

struct VisualStillnessConfig {
  double max_image_motion_px = 1.5;  // median displacement over span_frames; <= 0: no veto
  int span_frames = 5;
  int min_features = 10;  // common features a pair needs to count
};

struct StillnessVerdict {
  bool still = true;
  int frames_judged = 0;        // frame pairs in the window with enough common features
  double max_median_px = 0.0;   // largest median displacement among them
  std::string message() const;  // for the init-status line
};

class VisualStillness {
 public:
  VisualStillness(const VisualStillnessConfig& config, double focal_px)
      : config_(config), focal_px_(focal_px) {}

  void addFrame(const FeatureMeasurements& frame);
  // Pairs whose later frame has t_ns in [t_from_ns, t_to_ns].
  StillnessVerdict judge(TimeNs t_from_ns, TimeNs t_to_ns) const;
  void clear();

 private:
  using Points = std::vector<std::pair<std::uint64_t, Eigen::Vector2d>>;  // sorted by id
  struct PairMotion {
    TimeNs t_ns = 0;  // the later frame
    int common = 0;
    double median_px = 0.0;
  };
  VisualStillnessConfig config_;
  double focal_px_;
  std::deque<Points> recent_;  // the last span_frames frames
  std::deque<PairMotion> history_;
};

}  // namespace dsvio::pipeline
