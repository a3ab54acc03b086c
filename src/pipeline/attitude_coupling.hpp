// How DS-VIO's stage 1 (estimator::AttitudeFilter, gyro + accelerometer-gravity) couples to the
// stage-2 MSCKF (DESIGN.md §4):
//   - off: S-MSCKF baseline, no stage 1;
//   - cascade: stage 1 runs on every IMU sample and its attitude drives stage 2's propagation;
//     after each visual update stage 2's orientation, gyro bias and their covariance are written
//     back into stage 1;
//   - joint: the gated accelerometer-gravity update applied inside stage 2.
// pipeline::Odometry calls the hooks below; with `off` they do nothing.
#pragma once

#include <string>
#include <string_view>

#include "core/status.hpp"
#include "core/types.hpp"
#include "estimator/gravity_update.hpp"
#include "estimator/msckf_estimator.hpp"

namespace dsvio::pipeline {

enum class AttitudeMode { kOff, kCascade, kJoint };
std::string toString(AttitudeMode mode);  // "off", "cascade", "joint"
Expected<AttitudeMode> parseAttitudeMode(std::string_view name);

struct AttitudeCouplingConfig {
  AttitudeMode mode = AttitudeMode::kOff;
  estimator::GravityUpdateConfig gravity;  // gate and noise of the accelerometer-gravity update
};

class AttitudeCoupling {
 public:
  AttitudeCoupling(const AttitudeCouplingConfig& config, const ImuNoise& imu_noise,
                   double gravity_mps2);
  AttitudeMode mode() const { return config_.mode; }

  // The estimator was (re)initialized at its current time.
  void onInitialized(const estimator::MsckfEstimator& estimator);
  // After estimator.propagate(sample) succeeded (initialized filter only).
  void afterImu(estimator::MsckfEstimator& estimator, const ImuSample& sample);
  // After the frame's visual update.
  void afterFrame(estimator::MsckfEstimator& estimator);
  // The estimator was reset.
  void onReset();

 private:
  AttitudeCouplingConfig config_;
  ImuNoise imu_noise_;
  double gravity_mps2_;
};

}  // namespace dsvio::pipeline
