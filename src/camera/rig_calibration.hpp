// Calibration of a stereo camera + IMU rig, the way the estimator needs it, independent of the file
// format it came from (EuRoC sensor.yaml or Kalibr camchain-imucam.yaml, parsed in src/io).
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "camera/camera_model.hpp"
#include "core/status.hpp"
#include "core/time.hpp"
#include "core/types.hpp"

namespace dsvio {

struct StereoRigCalibration {
  CameraIntrinsics cam0;
  CameraIntrinsics cam1;
  Eigen::Isometry3d T_C0toI = Eigen::Isometry3d::Identity();  // p_I = T_C0toI * p_C0
  Eigen::Isometry3d T_C1toI = Eigen::Isometry3d::Identity();
  // Kalibr's timeshift_cam_imu: t_imu = t_cam + shift.
  TimeNs timeshift_cam_imu_ns = 0;
  ImuNoise imu_noise;
  double imu_rate_hz = 200.0;

  // p_C1 = T_C0toC1 * p_C0
  Eigen::Isometry3d T_C0toC1() const { return T_C1toI.inverse() * T_C0toI; }
};

// Consistency checks a wrong file would fail: both cameras valid and of equal resolution, rotations
// orthonormal to 1e-4 (printed files carry rounding), a stereo baseline
// between 1 mm and 2 m, positive finite noise densities and IMU rate. `where` names the source
// file.
Status validate(const StereoRigCalibration& rig, const std::string& where);

}  // namespace dsvio
