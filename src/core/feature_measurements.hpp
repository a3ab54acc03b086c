// The seam between frontend and estimator (DESIGN.md §2): per stereo frame, the tracked features as
// rays (core/feature_ray.hpp: a pinhole lens's (x, y, 1) on the normalized plane within 60° of the
// axis, unit bearings beyond and for the wide lenses) in the left (C0) and right (C1) cameras. The frontend produces it from images;
// tests produce it from simulated geometry; the estimator consumes it.
// A frame whose right image is absent or unusable carries left-only observations (has_ray1 false:
// ray1 is meaningless), which the estimator uses as monocular cam0 measurements.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/time.hpp"

namespace dsvio {

struct FeatureObservation {
  std::uint64_t id = 0;                             // stable across frames while the track lives
  Eigen::Vector3d ray0 = Eigen::Vector3d::UnitZ();  // direction in C0
  Eigen::Vector3d ray1 = Eigen::Vector3d::UnitZ();  // direction in C1, when has_ray1
  bool has_ray1 = true;                             // false: seen in C0 only
};

struct FeatureMeasurements {
  TimeNs t_ns = 0;  // image time on the IMU clock (camera time + timeshift)
  std::vector<FeatureObservation> features;
};

}  // namespace dsvio
