// How DS-VIO's stage 1 (estimator::AttitudeFilter, gyro + accelerometer-gravity) couples to the
// stage-2 MSCKF (DESIGN.md §4). pipeline::Odometry calls the hooks below; with `off` they do
// nothing.
//
//   - off: S-MSCKF baseline, no stage 1.
//   - cascade: stage 1 runs on every IMU sample (gyro propagation, accelerometer-gravity update);
//     after each sample stage 2's orientation mean is replaced by stage 1's, so stage 2's next
//     propagation step integrates velocity and position with stage 1's attitude. After each
//     frame's visual update stage 2's orientation, gyro bias and their 6×6 covariance are written
//     back into stage 1 (estimator::writeBackFromStage2).
//     Why the paper's form left the track on real data (docs/paper_method.md): its accelerometer
//     update takes every sample of a vibrating airframe IMU at datasheet noise. On EuRoC's
//     ADIS16448 one sample's error is tens of times the datasheet's, and the norm gate
//     passes errors perpendicular to gravity (gravity_window.hpp has the measurements); 200 such
//     updates a second pull the tilt by degrees while stage 2's covariance, which never sees
//     them, claims the visual precision. The same cascade with the single-sample noise set to the
//     measured 1 m/s² stays on the track: the noise model, not the structure, was the
//     cause. Two fixes, both on by default:
//       * the measurement (GravityUpdateConfig::window_s > 0, gravity_window.hpp): the
//         accelerometer averaged over 50 ms, its covariance from the previous 2 s of window
//         deviations, windows within the 0.5 s correlation time of the motion counting as one;
//       * the double counting (cascade_consistent): stage 1's prior is stage 2's marginal since
//         the last hand-over, and a measurement of the attitude alone conditions the attitude
//         marginal the same way whether or not the other states are carried along; so stage 1's
//         update is performed on stage 2's joint covariance (H over δθ and b̃_a, cross-covariances
//         kept) and stage 1 continues from the result. Stage 2 then knows that the accelerometer
//         moved its tilt. This is the joint update at window rate, reached through stage 1.
//     A third fault showed only with real stamps (cameras off the IMU's 5 ms grid): the
//     write-back gave stage 1 stage 2's attitude at the frame time, extrapolated up to 4 ms past
//     the last IMU sample, while stage 1 kept that sample's time, so every frame added ω·4 ms of
//     rotation, with or without the accelerometer. The write-back now moves stage 1 to stage 2's
//     time.
//     cascade_consistent = false with window_s = 0 is the paper's mean-only hand-over
//     (`--mode paper`): stage 2 receives only stage 1's mean (MsckfEstimator::overrideOrientation
//     leaves its covariance untouched), and is overconfident (measured:
//     tests/pipeline/attitude_coupling_test.cpp, 4 runs x 12 s: ANEES orientation 44).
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
#include "estimator/attitude/attitude_filter.hpp"
#include "estimator/attitude/gravity_update.hpp"
#include "estimator/attitude/gravity_window.hpp"
#include "estimator/msckf/msckf_estimator.hpp"
#include "estimator/msckf/stage_link.hpp"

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
