// Initialization in motion (DS-VIO issue 6): from a short window of stereo frames and the IMU
// between them, estimate gravity's direction (roll/pitch), velocity, gyro bias (and, where
// observable, accelerometer bias) at the newest frame, so the filter can start while the rig moves
// (S-MSCKF's static initializer cannot). Stereo depth gives metric scale; the frames' relative
// poses are compared against IMU preintegration.
//
// Interface used by pipeline::Odometry: addImu for every IMU sample, addFrame for every tracked
// frame (IMU clock), then tryInitialize after each frame: the state at that frame's time, or an
// error saying why not yet.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "core/feature_measurements.hpp"
#include "core/status.hpp"
#include "core/types.hpp"
#include "estimator/msckf_types.hpp"

namespace dsvio::estimator {

struct DynamicInitConfig {
  double window_s = 1.0;  // data used (frames spanning at least this)
};

// What the initializer needs of the rig and sensors.
struct DynamicInitRig {
  Eigen::Isometry3d T_C0toI = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_C0toC1 = Eigen::Isometry3d::Identity();
  ImuNoise imu_noise;
  double gravity_mps2 = kDefaultGravity_mps2;
};

struct DynamicInitResult {
  TimeNs t_ns = 0;  // the newest frame's time: start the filter here
  QuatJpl q_GtoI = QuatJpl(0, 0, 0, 1);
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_IinG = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_IinG = Eigen::Vector3d::Zero();
  Mat15 P0 = Mat15::Identity();  // suggested initial covariance
  double window_s = 0.0;         // span of the data used
  std::string summary;           // one line for logs (frames used, residuals)
};

class DynamicInitializer {
 public:
  DynamicInitializer(const DynamicInitConfig& config, const DynamicInitRig& rig);
  // Rejects non-finite samples and times not after the previous sample.
  Status addImu(const ImuSample& sample);
  void addFrame(const FeatureMeasurements& frame);
  Expected<DynamicInitResult> tryInitialize();
  void clear();

 private:
  DynamicInitConfig config_;
  DynamicInitRig rig_;
};

}  // namespace dsvio::estimator
