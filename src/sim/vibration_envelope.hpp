// How loud the airframe vibration is, moment by moment, along the true motion. A real rig's IMU
// does not vibrate at one level: carried by hand its sample-to-sample differences grow with how
// hard the hand moves (jerk), a set-down jolts it, standing it is quiet, and a flying MAV's rotors
// drown all that in a loud level that barely follows the motion. The envelope gives the target
// std of successive differences per axis (gyro x y z, accel x y z) at each IMU sample; the
// vibration (imu_vibration.hpp) is then scaled to add what the white noise leaves missing.
//
// Model per axis: standing (window mean speed and angular rate under thresholds) → standing_std;
// otherwise moving_floor + gain_per_jerk · (window mean |jerk| of the true motion); a set-down
// (the first standing sample after moving) is followed by a jolt of its own level. Presets fitted
// to real EuRoC windows (docs/simulator.md). Deterministic (no random draws).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"
#include "sim/imu_vibration.hpp"
#include "sim/trajectory.hpp"

namespace dsvio::sim {

using Vector6d = Eigen::Matrix<double, 6, 1>;

struct VibrationEnvelopeConfig {
  bool enabled = true;                            // false: the bands' fixed level (no envelope)
  Vector6d standing_diff_std = Vector6d::Zero();  // [rad/s ×3, m/s² ×3]
  Vector6d moving_floor_diff_std = Vector6d::Zero();
  Vector6d gain_per_jerk = Vector6d::Zero();  // diff std per m/s³ of mean |jerk|
  // A set-down (moving, then standing) jolts the rig: this level for setdown_s after it.
  Vector6d setdown_diff_std = Vector6d::Zero();
  double setdown_s = 1.5;
  double window_s = 0.5;  // centred window of the motion measures
  // The spectrum's shape (levels are set by the envelope); empty: eurocMavVibration()'s bands.
  std::vector<VibrationBand> bands;
  double standing_speed_mps = 0.03;
  double standing_rate_radps = 0.03;
};

// Hand-held rig (the EuRoC MAV carried, motors off): fitted to the real MH_01 clip and MH_04's
// hand-held start.
VibrationEnvelopeConfig handheldEnvelope();
// Flying MAV (rotors on): fitted to V2_01, V1_03 and MH_04 in flight and standing before take-off.
VibrationEnvelopeConfig flyingEnvelope();
// "handheld", "flying" or "fixed" (disabled). Errors on another name.
Expected<VibrationEnvelopeConfig> vibrationEnvelopeByName(const std::string& name);

// Target std of successive differences per IMU sample along the motion sampled at rate_hz
// (one KinematicState per sample). Errors on a bad rate or window.
Expected<std::vector<Vector6d>> vibrationEnvelope(const VibrationEnvelopeConfig& config,
                                                  const std::vector<KinematicState>& motion,
                                                  double rate_hz);

// Per-sample, per-axis scale of the bands (imu_vibration.hpp) so that bands + white noise of
// successive-difference std base_diff_std reach the envelope: sqrt(max(e² - base², 0)) over the
// bands' own level. An axis the bands leave silent stays silent.
std::vector<Vector6d> vibrationScales(const std::vector<Vector6d>& envelope,
                                      const Vector6d& base_diff_std,
                                      const ImuVibrationConfig& bands);

// Successive-difference std of white noise of the given densities sampled at rate_hz.
Vector6d whiteNoiseDiffStd(const ImuNoise& noise, double noise_scale, double rate_hz);

}  // namespace dsvio::sim
