#include "pipeline/attitude_coupling.hpp"

namespace dsvio::pipeline {

std::string toString(AttitudeMode mode) {
  switch (mode) {
    case AttitudeMode::kOff:
      return "off";
    case AttitudeMode::kCascade:
      return "cascade";
    case AttitudeMode::kJoint:
      return "joint";
  }
  return "off";
}

Expected<AttitudeMode> parseAttitudeMode(std::string_view name) {
  for (AttitudeMode m : {AttitudeMode::kOff, AttitudeMode::kCascade, AttitudeMode::kJoint}) {
    if (name == toString(m)) return m;
  }
  return makeError("attitude",
                   "unknown attitude coupling '" + std::string(name) + "' (off, cascade, joint)");
}

AttitudeCoupling::AttitudeCoupling(const AttitudeCouplingConfig& config, const ImuNoise& imu_noise,
                                   double gravity_mps2)
    : config_(config), imu_noise_(imu_noise), gravity_mps2_(gravity_mps2) {}

// Skeleton: cascade and joint are wired in by the DS-VIO coupling work; until then they act as off.
void AttitudeCoupling::onInitialized(const estimator::MsckfEstimator& estimator) {
  (void)estimator;
}
void AttitudeCoupling::afterImu(estimator::MsckfEstimator& estimator, const ImuSample& sample) {
  (void)estimator;
  (void)sample;
}
void AttitudeCoupling::afterFrame(estimator::MsckfEstimator& estimator) { (void)estimator; }
void AttitudeCoupling::onReset() {}

}  // namespace dsvio::pipeline
