// Airframe vibration for the synthetic IMU. A real EuRoC IMU rides on a vibrating frame: its
// samples carry band-limited motion that no ground-truth spline (0.1 s knots follow the motion
// to ~5 Hz) reproduces, and that the datasheet white noise is far too small to stand in for. On
// the real MH_01 clip it dominates the sample-to-sample differences of both sensors.
//
// Model: per axis, a sum of bands, each white noise through a two-pole resonator (centre
// frequency, bandwidth) scaled so that the band adds a given std of successive differences. The
// default bands are fitted to the real MH_01 clip (0-10 s) against the spline-fitted motion of its
// own ground truth (see imu_vibration.cpp). Vibration is zero-mean and not part of the ground
// truth (like noise, it is what the filter must tolerate). Deterministic from the seed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"

namespace dsvio::sim {

struct VibrationBand {
  double centre_hz = 0.0;
  double bandwidth_hz = 0.0;  // -3 dB width of the resonance
  Eigen::Vector3d gyro_diff_std =
      Eigen::Vector3d::Zero();  // std of successive differences added [rad/s]
  Eigen::Vector3d accel_diff_std = Eigen::Vector3d::Zero();  // [m/s²]
};

struct ImuVibrationConfig {
  std::vector<VibrationBand> bands;  // empty: no vibration
  double scale = 1.0;                // multiplies every band
  std::uint64_t seed = 0;
};

// The bands fitted to the real MH_01 clip.
ImuVibrationConfig eurocMavVibration();

// Adds vibration to samples at a uniform rate (rate_hz). Errors on a band at or above Nyquist,
// a non-positive bandwidth or non-finite values.
// axis_scale (optional, one per sample): multiplies each axis's vibration at that sample (an
// envelope that follows the motion, vibration_envelope.hpp); it must vary slowly against the
// bands' frequencies. Errors on a size other than the samples'.
Status addVibration(const ImuVibrationConfig& config, double rate_hz, std::vector<ImuSample>* imu,
                    const std::vector<Eigen::Matrix<double, 6, 1>>* axis_scale = nullptr);

// Std of successive differences per axis (gyro x y z, accel x y z) of samples [begin, end): the
// statistic the vibration is fitted to.
Eigen::Matrix<double, 6, 1> successiveDifferenceStd(const std::vector<ImuSample>& imu,
                                                    std::size_t begin = 0,
                                                    std::size_t end = static_cast<std::size_t>(-1));

}  // namespace dsvio::sim
