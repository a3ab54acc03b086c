// Exact IMU synthesis along a Trajectory, plus the ground-truth rows that go with it.
//
// Measurement model (DESIGN.md §4), per sample k at t_k = t0 + k·period on an integer-ns clock:
//   w_m = w_IinI + b_g + n_g
//   a_m = R_GtoI (a_IinG - g_G) + b_a + n_a,  g_G = (0, 0, -9.81): at rest a_m = +9.81 along up.
// Kalibr's continuous densities are discretized per sample: white noise std = density·√rate,
// bias random-walk step std = random_walk·√dt; the biases reported for sample k are the ones in
// its measurement, then the walk steps. Deterministic: one std::mt19937_64 seeded with `seed`.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/status.hpp"
#include "core/time.hpp"
#include "core/types.hpp"
#include "sim/trajectory.hpp"

namespace dsvio::sim {

// Airframe vibration (propellers, motors) on top of the white noise: per axis a sum of three
// sinusoids at seeded frequencies in [40, 95] Hz (blade-pass harmonics, below the 100 Hz Nyquist of
// a 200 Hz IMU) with seeded phases, scaled to the given RMS. Zero-mean over a few cycles, so block
// averages remove it, but sample for sample it is far above the datasheet noise.
struct ImuVibration {
  double accel_rms_mps2 = 0.0;  // per axis
  double gyro_rms_radps = 0.0;  // per axis
};

struct ImuSynthConfig {
  double rate_hz = 200.0;    // sample period rounded to whole ns (200 Hz: exactly 5 ms)
  ImuNoise noise;            // EuRoC datasheet (Kalibr) densities by default
  double noise_scale = 1.0;  // multiplies white noise and random walk; 0 = noise-free
  Eigen::Vector3d gravity_G = Eigen::Vector3d(0.0, 0.0, -kDefaultGravity_mps2);
  // Initial biases: the given values plus, when the std is > 0, a seeded normal draw per axis.
  Eigen::Vector3d initial_b_g = Eigen::Vector3d::Zero();  // [rad/s]
  Eigen::Vector3d initial_b_a = Eigen::Vector3d::Zero();  // [m/s²]
  double initial_b_g_std = 0.0;                           // [rad/s]
  double initial_b_a_std = 0.0;                           // [m/s²]
  ImuVibration vibration;  // none by default; drawn from its own stream (noise draws unchanged)
  std::uint64_t seed = 0;
};

struct SynthesizedImu {
  std::vector<ImuSample> imu;
  std::vector<Eigen::Vector3d> b_g;  // true gyro bias of each sample [rad/s]
  std::vector<Eigen::Vector3d> b_a;  // true accel bias of each sample [m/s²]
};

// Noise-free measurement of the kinematic state (no bias): the model above with b = n = 0.
ImuSample idealImu(const KinematicState& state, const Eigen::Vector3d& gravity_G);

// Samples at t0, t0 + period, ... <= t1. Errors when [t0, t1] is not inside the trajectory's
// span, t1 < t0, or the configuration is not finite/positive.
Expected<SynthesizedImu> synthesizeImu(const Trajectory& traj, TimeNs t0_ns, TimeNs t1_ns,
                                       const ImuSynthConfig& config);

// Ground truth (pose, v_IinG, b_g, b_a) at each IMU sample: EuRoC's 17-column form.
std::vector<GroundTruthState> groundTruthAtImu(const Trajectory& traj, const SynthesizedImu& imu);

// Ground truth at arbitrary times inside the IMU's span; biases linearly interpolated between
// the neighbouring samples. Errors on a time outside [first, last] IMU sample.
Expected<std::vector<GroundTruthState>> groundTruthAt(const Trajectory& traj,
                                                      const SynthesizedImu& imu,
                                                      const std::vector<TimeNs>& times_ns);

}  // namespace dsvio::sim
