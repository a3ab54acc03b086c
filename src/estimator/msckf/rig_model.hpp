// What the stage-2 estimator knows of the sensors, apart from its settings (MsckfConfig): the IMU's
// noise densities, the camera extrinsics, cam0's focal length and the camera-IMU time shift. The
// pipeline derives it from the rig calibration (pipeline/odometry_config.hpp, rigModelFor); no
// field here is a user setting of the estimator, and no setting is written over by it. Settings
// given in pixels (MsckfConfig::feature_sigma_px, ...) become normalized image units through
// focal_px, inside the estimator.
#pragma once

#include <Eigen/Geometry>
#include <optional>

#include "camera/camera_model.hpp"

#include "core/status.hpp"
#include "core/types.hpp"

namespace dsvio::estimator {

struct RigModel {
  ImuNoise imu_noise;  // Kalibr's continuous-time densities, the propagation's
  Eigen::Isometry3d T_C0toI = Eigen::Isometry3d::Identity();   // p_I = T_C0toI * p_C0
  Eigen::Isometry3d T_C0toC1 = Eigen::Isometry3d::Identity();  // p_C1 = T_C0toC1 * p_C0
  // Pixels per normalized image unit of cam0 (the mean of fx and fy); 1: the pixel settings are
  // read as normalized units.
  double focal_px = 1.0;
  // The lenses the frontend undistorted with (the written calibration); needed to estimate the
  // intrinsics (calib.intrinsic_*; without them those states are not estimated).
  std::optional<CameraIntrinsics> cam0, cam1;
  // Kalibr's timeshift_cam_imu the frames were moved by before they reach the estimator (t_imu =
  // t_cam + shift); online time calibration estimates the correction to it.
  double prior_timeshift_s = 0.0;
  // How far the input can support a time shift: the pipeline keeps this span of IMU around a frame
  // (its buffer.max_imu_buffer_s). A prior, or prior plus correction, beyond it is not estimated.
  // It follows the buffer setting, so it is passed with the rig rather than set twice.
  double max_abs_timeshift_s = 1.0;

  // A length in cam0 pixels in normalized image units.
  double normalized(double length_px) const { return length_px / focal_px; }
  Status validate() const;
};

}  // namespace dsvio::estimator
