#include "camera/rig_calibration.hpp"

#include <cmath>

namespace dsvio {
namespace {

Status validateTransform(const Eigen::Isometry3d& T, const std::string& where,
                         const std::string& name) {
  if (!T.matrix().allFinite()) return makeError(where, name + " is not finite");
  const Eigen::Matrix3d R = T.linear();
  const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (err > 1e-4 || R.determinant() < 0) {
    return makeError(
        where, name + " rotation is not orthonormal (|R^T R - I| = " + std::to_string(err) + ")");
  }
  return Status::ok();
}

}  // namespace

Status validate(const StereoRigCalibration& rig, const std::string& where) {
  DSVIO_RETURN_IF_ERROR(validate(rig.cam0, where + " (cam0)"));
  DSVIO_RETURN_IF_ERROR(validate(rig.cam1, where + " (cam1)"));
  if (rig.cam0.width != rig.cam1.width || rig.cam0.height != rig.cam1.height) {
    return makeError(where, "cam0 and cam1 resolutions differ");
  }
  DSVIO_RETURN_IF_ERROR(validateTransform(rig.T_C0toI, where, "cam0 extrinsic"));
  DSVIO_RETURN_IF_ERROR(validateTransform(rig.T_C1toI, where, "cam1 extrinsic"));
  const double baseline_m = rig.T_C0toC1().translation().norm();
  if (baseline_m < 1e-3 || baseline_m > 2.0) {
    return makeError(where, "stereo baseline " + std::to_string(baseline_m) +
                                " m is outside [0.001, 2] m: inconsistent extrinsics");
  }
  const ImuNoise& n = rig.imu_noise;
  for (double v : {n.gyro_noise_density, n.gyro_random_walk, n.accel_noise_density,
                   n.accel_random_walk, rig.imu_rate_hz}) {
    if (!std::isfinite(v) || v <= 0) {
      return makeError(where, "IMU noise densities and rate must be positive and finite");
    }
  }
  return Status::ok();
}

}  // namespace dsvio
