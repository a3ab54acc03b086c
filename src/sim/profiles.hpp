// Built-in motion profiles for the simulator: smooth analytic poses (sums of sinusoids with seeded
// phases and slightly seeded frequencies, smootherstep ramps) sampled at 200 Hz from t = 0, to be
// fitted with Trajectory::fit like a recorded TUM file.
//
// The IMU frame I is mounted like EuRoC's: x up, y right, z forward, so that the EuRoC camera
// extrinsics (optical axis ≈ z_I) look forward and level and a resting accelerometer reads ≈
// (+9.81, 0, 0) as on the real MAV. Orientation is R_ItoG = Rz(yaw)·Ry(pitch)·Rx(roll)·R_mount with
// the vehicle frame x forward, y left, z up.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"

namespace dsvio::sim {

struct ProfileInfo {
  std::string name;
  std::string description;
  // Stated bounds over the whole profile (by construction for aggressive, with a wide margin for
  // the others; tests check them on the fitted spline).
  double max_speed_mps = 0.0;
  double max_accel_mps2 = 0.0;  // kinematic acceleration, without gravity
  double max_rate_radps = 0.0;
  // Airframe vibration the platform puts on its IMU (sim::ImuVibration; 0: none).
  double imu_vibration_accel_mps2 = 0.0;
  double imu_vibration_gyro_radps = 0.0;
};

// All built-in profiles, in a fixed order (for the CLI's help).
const std::vector<ProfileInfo>& profileInfos();
std::vector<std::string> profileNames();

// Seconds the static-start profile holds its pose exactly before the ramp into flight begins;
// a spline with knots <= 0.125 s apart is exactly still for the first 2 s.
constexpr double kStaticStartHoldS = 2.5;
constexpr double kProfileRateHz = 200.0;
// Seconds the handheld-still profile is held by hand (jitter only) before it eases into a walk.
constexpr double kHandheldStillHoldS = 5.0;

// Poses at 200 Hz over [0, duration_s] (t_ns = k · 5 ms). Errors on an unknown name or a
// duration that is not finite or outside [1 s, 24 h].
Expected<std::vector<StampedPose>> makeProfile(const std::string& name, double duration_s,
                                               std::uint64_t seed);

}  // namespace dsvio::sim
