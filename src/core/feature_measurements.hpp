// The seam between frontend and estimator (DESIGN.md §2): per stereo frame, the tracked features in
// normalized undistorted coordinates of the left (C0) and right (C1) cameras. The frontend produces
// it from images; tests produce it from simulated geometry; the estimator consumes it.
// A frame whose right image is absent or unusable carries left-only observations (has_xy1 false:
// xy1 is meaningless), which the estimator uses as monocular cam0 measurements.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/time.hpp"

namespace dsvio {

struct FeatureObservation {
  std::uint64_t id = 0;                           // stable across frames while the track lives
  Eigen::Vector2d xy0 = Eigen::Vector2d::Zero();  // (X/Z, Y/Z) in C0
  Eigen::Vector2d xy1 = Eigen::Vector2d::Zero();  // (X/Z, Y/Z) in C1, when has_xy1
  bool has_xy1 = true;                            // false: seen in C0 only
};

struct FeatureMeasurements {
  TimeNs t_ns = 0;  // image time on the IMU clock (camera time + timeshift)
  std::vector<FeatureObservation> features;
};

}  // namespace dsvio
