#include "estimator/msckf/rig_model.hpp"

#include <cmath>

namespace dsvio::estimator {
namespace {

bool isRigid(const Eigen::Isometry3d& T) {
  return T.matrix().allFinite() &&
         (T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
         std::abs(T.linear().determinant() - 1.0) < 1e-6;
}

}  // namespace

Status RigModel::validate() const {
  const char* where = "estimator rig";
  const ImuNoise& n = imu_noise;
  if (!(n.gyro_noise_density > 0 && n.gyro_random_walk > 0 && n.accel_noise_density > 0 &&
        n.accel_random_walk > 0)) {
    return makeError(where, "IMU noise densities must be positive");
  }
  if (!isRigid(T_C0toI) || !isRigid(T_C0toC1)) {
    return makeError(where, "T_C0toI and T_C0toC1 must be finite rigid transforms");
  }
  if (!(focal_px > 0) || !std::isfinite(focal_px)) {
    return makeError(where, "focal_px must be positive and finite");
  }
  if (!std::isfinite(prior_timeshift_s) || !(max_abs_timeshift_s > 0)) {
    return makeError(where, "prior_timeshift_s must be finite and max_abs_timeshift_s positive");
  }
  return Status::ok();
}

}  // namespace dsvio::estimator
