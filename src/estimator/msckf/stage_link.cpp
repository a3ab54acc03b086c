#include "estimator/msckf/stage_link.hpp"

#include "core/rotation.hpp"

namespace dsvio::estimator {
namespace {

constexpr const char* kWhere = "attitude filter";

}  // namespace

Expected<bool> applyJointGravityUpdate(MsckfEstimator& estimator, const ImuSample& sample,
                                       double sensor_sigma2, const GravityUpdateConfig& config) {
  const char* where = "joint gravity update";
  if (!estimator.initialized()) return makeError(where, "estimator not initialized");
  if (estimator.timeNs() != sample.t_ns) {
    return makeError(where, "estimator time differs from the sample's (propagate first)");
  }
  const std::optional<GravityMeasurement> m = jointGravityMeasurement(
      estimator.imuState(), sample.a_mps2, estimator.config().gravity_mps2, sensor_sigma2, config);
  if (!m) return false;
  DSVIO_RETURN_IF_ERROR(estimator.applyUpdate({estimator.state().imuVariable()}, m->H, m->r, m->R));
  return true;
}

Status applyWindowedGravityUpdate(MsckfEstimator& estimator, const WindowedGravity& m) {
  const char* where = "windowed gravity update";
  if (!estimator.initialized()) return makeError(where, "estimator not initialized");
  if (estimator.timeNs() != m.t_ns) {
    return makeError(where, "estimator time differs from the window's end (propagate first)");
  }
  const ImuState& imu = estimator.imuState();
  const double g = estimator.config().gravity_mps2;
  const Eigen::Matrix3d R_GtoI = jplToRot(imu.q_GtoI);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3, kImuErrorDim);
  H.block<3, 3>(0, kOffTheta) = gravityReadingJacobian(R_GtoI, g);
  H.block<3, 3>(0, kOffBa) = Eigen::Matrix3d::Identity();
  const Eigen::VectorXd r = m.z_mps2 - predictedGravityReading(R_GtoI, g) - imu.b_a;
  return estimator.applyUpdate({estimator.state().imuVariable()}, H, r, m.R);
}

Status writeBackFromStage2(const MsckfEstimator& stage2, AttitudeFilter* stage1) {
  if (!stage2.initialized() || !stage1->initialized()) {
    return makeError(kWhere, "write-back: both stages must be initialized");
  }
  if (stage2.timeNs() < stage1->timeNs()) {
    return makeError(kWhere, "write-back: stage 2 is behind stage 1");
  }
  const Mat6 P =
      stage2.state().marginalCovariance({stage2.state().imuVariable()}).topLeftCorner<6, 6>();
  return stage1->setStateAt(stage2.timeNs(), stage2.imuState().q_GtoI, stage2.imuState().b_g, P);
}

}  // namespace dsvio::estimator
