// How DS-VIO's stage 1 (estimator::AttitudeFilter, gyro + accelerometer-gravity) couples to the
// stage-2 MSCKF (DESIGN.md §4). pipeline::Odometry calls the hooks below; with `off` they do
// nothing.
//
//   - off: S-MSCKF baseline, no stage 1.
//   - cascade (the paper as written): stage 1 runs on every IMU sample (gyro propagation, then
//     the gated accelerometer-gravity update on every every_n_samples-th sample); after each
//     sample stage 2's orientation mean is replaced by stage 1's, so stage 2's next propagation
//     step integrates velocity and position with stage 1's attitude. After each frame's visual
//     update stage 2's orientation, gyro bias and their 6×6 covariance are written back into
//     stage 1 (estimator::writeBackFromStage2).
//     Double counting, our choice: stage 2 receives only stage 1's *mean*
//     (MsckfEstimator::overrideOrientation leaves stage 2's covariance untouched); importing stage
//     1's covariance too would count the gyro and visual information twice, since stage 1 started
//     from stage 2's covariance at the last write-back. Each accelerometer sample is thus used
//     once, by stage 1. What this cannot avoid (measured:
//     tests/pipeline/attitude_coupling_test.cpp, 4 runs x 12 s: ANEES orientation 44, position 6.2,
//     band [1.1, 5.8]; off 3.6 / 3.6 and joint 4.3 / 3.3 are in it): stage 2's covariance never
//     learns that the accelerometer has already moved the tilt, so after every write-back stage 1
//     weighs the next samples against a prior that ignores all earlier ones, and the shifted
//     orientation's cross-covariances with velocity, position and the clones are not corrected. The
//     accelerometer is over-weighted, and its error under acceleration (the norm gate cannot see
//     horizontal acceleration) goes into the tilt while the covariance claims the visual precision.
//     The consistent form of the same measurement is joint.
//   - joint: the same gated measurement applied inside stage 2 (estimator::applyJointGravityUpdate:
//     H over δθ and b̃_a, cross-covariances kept), on every every_n_samples-th IMU sample (one
//     stage-2 update costs O(n²) in the state size). The statistically consistent form of the idea;
//     the measurement's white-noise model ignores that the acceleration the gate lets through is
//     correlated over time, which decimation also tempers.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/status.hpp"
#include "core/types.hpp"
#include "estimator/attitude_filter.hpp"
#include "estimator/gravity_update.hpp"
#include "estimator/gravity_window.hpp"
#include "estimator/msckf_estimator.hpp"

namespace dsvio::pipeline {

enum class AttitudeMode { kOff, kCascade, kJoint };
std::string toString(AttitudeMode mode);  // "off", "cascade", "joint"
Expected<AttitudeMode> parseAttitudeMode(std::string_view name);

struct AttitudeCouplingConfig {
  AttitudeMode mode = AttitudeMode::kOff;
  estimator::GravityUpdateConfig gravity;  // gate and noise of the accelerometer-gravity update
  // Cascade with the windowed measurement: stage 2 is conditioned on each of stage 1's
  // accelerometer updates (see "consistent cascade" above). false: the paper's mean-only hand-over.
  bool cascade_consistent = true;
};

struct AttitudeCouplingStats {
  std::uint64_t gravity_updates = 0;  // applied (stage 1 in cascade, stage 2 in joint)
  std::uint64_t gravity_gated = 0;    // samples the gate skipped
  std::uint64_t write_backs = 0;      // cascade: stage 2 -> stage 1 after a frame
  std::uint64_t failures = 0;         // stage-1 or update errors (logged at debug level)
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

  const AttitudeCouplingStats& stats() const { return stats_; }
  // Stage 1 (cascade only; nullptr otherwise or before initialization).
  const estimator::AttitudeFilter* stage1() const { return stage1_ ? &*stage1_ : nullptr; }

 private:
  void cascadeImu(estimator::MsckfEstimator& estimator, const ImuSample& sample);
  void cascadeImuConsistent(estimator::MsckfEstimator& estimator, const ImuSample& sample);
  void jointImu(estimator::MsckfEstimator& estimator, const ImuSample& sample);

  AttitudeCouplingConfig config_;
  ImuNoise imu_noise_;
  double gravity_mps2_;
  std::optional<estimator::AttitudeFilter> stage1_;
  std::optional<estimator::GravityWindow> joint_window_;  // joint with window_s > 0
  std::optional<ImuSample> last_sample_;  // joint: for the sample interval (sensor noise)
  std::uint64_t samples_ = 0;             // joint: decimation counter since initialization
  AttitudeCouplingStats stats_;
};

}  // namespace dsvio::pipeline
