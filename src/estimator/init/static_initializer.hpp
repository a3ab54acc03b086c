// Static initialization from the IMU: detect a still period (not assume it), then take gravity's
// direction for roll/pitch and the mean gyro reading as the gyro bias.
//
// Stillness: over the last window_s, the IMU signal averaged in blocks of block_s (the averaging
// removes engine/propeller vibration, which is zero-mean at high frequency, but keeps real motion)
// must have a per-axis gyro std <= max_gyro_std_radps and an accel-norm std
// <= max_accel_norm_std_mps2, and |mean accel| within max_gravity_error_mps2 of g. The estimate
// uses the longest still stretch ending at the newest sample (extended backwards window by window,
// up to max_window_s).
//
// Orientation: yaw is unobservable; we fix it by taking the rotation of least angle that maps the
// measured "up" direction in I (mean specific force / |.|, each sample turned into the newest
// sample's frame with the bias-free gyro, so a hand's wobble does not blur it) onto G's z axis.
// Nearly still is not still: the velocity stays zero, but its covariance adds the jitter measured
// by integrating the specific force about its mean over the newest window, and the tilt's adds the
// mean's error from the measured spread (vibration), so that P0 covers a hand-held or hovering
// start that passes the stillness test. The accelerometer bias
// cannot be separated from tilt at rest and is set to zero (its uncertainty is in the suggested
// covariance); velocity and position are zero.
#pragma once

#include <deque>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"
#include "estimator/state/msckf_types.hpp"

namespace dsvio::estimator {

struct StaticInitConfig {
  double window_s = 1.0;       // shortest still period accepted
  double max_window_s = 30.0;  // longest stretch kept and averaged
  double block_s = 0.05;       // averaging block against vibration
  double max_gyro_std_radps = 0.02;
  double max_accel_norm_std_mps2 = 0.1;
  double max_gravity_error_mps2 = 0.5;  // | |a| - gravity | of a still window
  // Suggested initial 1σ uncertainties.
  double sigma_accel_bias_mps2 = 0.1;
  double sigma_velocity_mps = 0.01;
  double sigma_position_m = 1e-3;
  double sigma_yaw_rad = 1e-3;
};

struct StaticInitResult {
  TimeNs t_ns = 0;  // the newest sample used: start the filter here
  QuatJpl q_GtoI = QuatJpl(0, 0, 0, 1);
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_IinG = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_IinG = Eigen::Vector3d::Zero();
  Mat15 P0 = Mat15::Identity();  // suggested initial covariance
  double still_s = 0.0;          // length of the still stretch used
  double gyro_std_radps = 0.0;   // stillness statistics of the newest window
  double accel_norm_std_mps2 = 0.0;
  double velocity_jitter_mps = 0.0;  // RMS velocity about its mean over the newest window (in σ_v)
};

// Estimate from samples that are all taken as one still stretch (checked window by window).
// gravity_mps2 is the site's |g| (the filter's, not a setting of the initializer's own).
Expected<StaticInitResult> staticInitialize(const std::vector<ImuSample>& samples,
                                            const StaticInitConfig& config,
                                            double gravity_mps2 = kDefaultGravity_mps2);

// Buffers IMU samples and initializes once the newest window is still.
class StaticInitializer {
 public:
  explicit StaticInitializer(const StaticInitConfig& config,
                             double gravity_mps2 = kDefaultGravity_mps2)
      : config_(config), gravity_mps2_(gravity_mps2) {}
  // Rejects non-finite samples and times not after the previous sample.
  Status addImu(const ImuSample& sample);
  // The estimate, or an error saying why not yet (too little data, moving: with the statistics).
  Expected<StaticInitResult> tryInitialize() const;
  void clear() { buffer_.clear(); }
  size_t size() const { return buffer_.size(); }

 private:
  StaticInitConfig config_;
  double gravity_mps2_;
  std::deque<ImuSample> buffer_;
};

}  // namespace dsvio::estimator
