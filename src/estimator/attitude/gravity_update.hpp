// The accelerometer-as-gravity-sensor measurement shared by the stage-1 AttitudeFilter and the
// `joint` coupling mode (the same measurement applied inside the stage-2 MSCKF), DESIGN.md §4.
//
// Model (our convention): a_m = R_GtoI (a - g_G) + b_a + n_a with g_G = (0, 0, -g). When the body
// does not accelerate (a ≈ 0) the accelerometer reads gravity's reaction, "up" in the body:
//     ẑ = R̂_GtoI g_up + b̂_a,   g_up = (0, 0, +g)        (b̂_a = 0 in stage 1, which has no b_a).
// We use the full specific-force vector, not its unit direction: its noise is then the sensor's
// own (plus an inflation), and the norm deviation is what gates it.
// With R = (I - [δθ]×) R̂ (JPL, δq ⊗ q̂): R g_up = R̂ g_up + [R̂ g_up]× δθ, hence
//     H_δθ = [R̂_GtoI g_up]×,   H_b̃a = I (joint form),   every other block 0.
// H_δθ (R̂ g_up) = 0: a rotation about gravity (yaw, δθ ∝ R̂ g_up) is unobservable here.
//
// Gate and noise: under linear acceleration the accelerometer is not a gravity sensor. With
// d = ‖a_m‖ - g, the sample is skipped when |d| > gate_mps2; below it the per-axis variance is
//     σ² = σ_sensor² + σ_motion² + inflation · |‖a_m‖² - g²|,
// where |‖a_m‖² - g²| = |2 g a_z + ‖a‖²| is the squared magnitude of an acceleration
// perpendicular to gravity that would produce this norm (a horizontal acceleration barely changes
// the norm: ‖a_m‖ ≈ g + a_h²/2g), and σ_sensor² = accel_noise_density² · rate (white noise of one
// sample). σ_motion covers accelerations the norm cannot reveal.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"
#include "estimator/state/msckf_types.hpp"

namespace dsvio::estimator {

struct GravityUpdateConfig {
  double gate_mps2 = 0.5;          // skip samples with | ‖a_m‖ - g | above this
  double motion_sigma_mps2 = 0.1;  // per-axis, added to the sensor noise
  double inflation = 1.0;          // σ² += inflation · | ‖a_m‖² - g² |
  // Update with every n-th IMU sample (1: all). AttitudeFilter::processImu applies it; joint-mode
  // callers of applyJointGravityUpdate decimate themselves (one stage-2 update costs O(n²)).
  int every_n_samples = 1;
  // Windowed measurement (gravity_window.hpp): the accelerometer averaged over window_s, its
  // noise from the previous history_s of window deviations, windows within correlation_s counting
  // as one measurement. 0: the single-sample form above (the paper's: every sample, fixed noise).
  // In the windowed form the gate applies to the window mean and motion_sigma_mps2 / inflation /
  // every_n_samples are not used.
  double window_s = 0.05;
  double history_s = 2.0;
  double correlation_s = 0.5;

  Status validate() const;
};

// Per-axis measurement variance of a_m, or nullopt when the sample is gated out.
std::optional<double> gravityMeasurementVariance(const Eigen::Vector3d& a_m, double gravity_mps2,
                                                 double sensor_sigma2,
                                                 const GravityUpdateConfig& config);
// ẑ without bias: R_GtoI (0, 0, g).
Eigen::Vector3d predictedGravityReading(const Eigen::Matrix3d& R_GtoI, double gravity_mps2);
// ∂ẑ/∂δθ = [R̂_GtoI (0, 0, g)]×.
Eigen::Matrix3d gravityReadingJacobian(const Eigen::Matrix3d& R_GtoI, double gravity_mps2);

// The joint-mode measurement over the IMU error state: r = a_m - (R̂ g_up + b̂_a), H (3×15) with
// [R̂ g_up]× at δθ and I at b̃_a.
struct GravityMeasurement {
  Eigen::MatrixXd H;
  Eigen::VectorXd r;
  Eigen::MatrixXd R;
};
// nullopt when gated out.
std::optional<GravityMeasurement> jointGravityMeasurement(const ImuState& imu,
                                                          const Eigen::Vector3d& a_m,
                                                          double gravity_mps2, double sensor_sigma2,
                                                          const GravityUpdateConfig& config);

// White-noise variance of one accelerometer sample at the given rate: density² · rate.
inline double sensorVarianceFor(const ImuNoise& noise, double rate_hz) {
  return noise.accel_noise_density * noise.accel_noise_density * rate_hz;
}

}  // namespace dsvio::estimator
