#include "estimator/attitude/gravity_update.hpp"

#include <cmath>

#include "core/rotation.hpp"

namespace dsvio::estimator {

Status GravityUpdateConfig::validate() const {
  const char* where = "gravity update config";
  if (!(gate_mps2 > 0)) return makeError(where, "gate_mps2 must be positive");
  if (!(motion_sigma_mps2 >= 0)) return makeError(where, "motion_sigma_mps2 must be >= 0");
  if (!(inflation >= 0)) return makeError(where, "inflation must be >= 0");
  if (every_n_samples < 1) return makeError(where, "every_n_samples must be at least 1");
  if (!(window_s >= 0) || !(history_s > 0) || !(correlation_s >= 0)) {
    return makeError(where, "window_s and correlation_s must be >= 0, history_s positive");
  }
  return Status::ok();
}

std::optional<double> gravityMeasurementVariance(const Eigen::Vector3d& a_m, double gravity_mps2,
                                                 double sensor_sigma2,
                                                 const GravityUpdateConfig& config) {
  if (!a_m.allFinite()) return std::nullopt;
  const double norm = a_m.norm();
  if (std::abs(norm - gravity_mps2) > config.gate_mps2) return std::nullopt;
  const double perpendicular2 = std::abs(norm * norm - gravity_mps2 * gravity_mps2);
  return sensor_sigma2 + config.motion_sigma_mps2 * config.motion_sigma_mps2 +
         config.inflation * perpendicular2;
}

Eigen::Vector3d predictedGravityReading(const Eigen::Matrix3d& R_GtoI, double gravity_mps2) {
  return R_GtoI.col(2) * gravity_mps2;
}

Eigen::Matrix3d gravityReadingJacobian(const Eigen::Matrix3d& R_GtoI, double gravity_mps2) {
  return skew(predictedGravityReading(R_GtoI, gravity_mps2));
}

std::optional<GravityMeasurement> jointGravityMeasurement(const ImuState& imu,
                                                          const Eigen::Vector3d& a_m,
                                                          double gravity_mps2, double sensor_sigma2,
                                                          const GravityUpdateConfig& config) {
  const std::optional<double> sigma2 =
      gravityMeasurementVariance(a_m, gravity_mps2, sensor_sigma2, config);
  if (!sigma2) return std::nullopt;
  const Eigen::Matrix3d R_GtoI = jplToRot(imu.q_GtoI);
  GravityMeasurement m;
  m.H = Eigen::MatrixXd::Zero(3, kImuErrorDim);
  m.H.block<3, 3>(0, kOffTheta) = gravityReadingJacobian(R_GtoI, gravity_mps2);
  m.H.block<3, 3>(0, kOffBa) = Eigen::Matrix3d::Identity();
  m.r = a_m - predictedGravityReading(R_GtoI, gravity_mps2) - imu.b_a;
  m.R = *sigma2 * Eigen::MatrixXd::Identity(3, 3);
  return m;
}

}  // namespace dsvio::estimator
