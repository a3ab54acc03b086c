// The accelerometer as a gravity sensor on a real, vibrating, moving platform: one measurement per
// window of samples, with its noise taken from the accelerometer's recent behaviour instead of the
// datasheet (used by the stage-1 AttitudeFilter and the `joint` coupling when
// GravityUpdateConfig::window_s > 0; gravity_update.hpp has the single-sample form).
//
// Why (measured on EuRoC's real ADIS16448 against ground truth, V2_01_easy / V1_03_difficult, the
// per-axis error e = a_m - R_GtoI g_up - b_a):
//   - one sample: e is 0.7-1.5 m/s² RMS (airframe vibration and motion), 25-50x the datasheet's
//     white noise at 200 Hz (0.028 m/s²); the norm gate passes only 20-30 % of the samples and
//     cannot see the rest (a horizontal acceleration barely changes the norm);
//   - the mean over 50 ms: 0.33 m/s² (V2_01) and 1.3 m/s² (V1_03) horizontally: averaging removes
//     the vibration, not the motion, whose accelerations stay correlated for about 0.5 s (window
//     means 50 ms apart: autocorrelation 0.68, falling to 0 at about 10 lags);
//   - the second moment (about zero) of the previous 2 s of window-mean deviations from gravity
//     predicts the next window's error: NEES 4.2-4.8 for 3 dof.
// Hence the model. With R̂_k the filter's R_GtoI at sample k and b̂_a its accelerometer bias, the
// window's deviation from gravity in G,
//     d = (1/N) Σ_k R̂_kᵀ (a_m,k - b̂_a) - g_up,
// is pushed into a history; the measurement is the window mean in the body frame at its end,
//     z̄ = R̂_end (1/N) Σ_k R̂_kᵀ a_m,k        (R̂_end R̂_kᵀ: the gyro's relative rotation, so a
//                                              common tilt error cancels)
// with covariance
//     R = K · R̂_end M R̂_endᵀ + σ_a² rate / N · I,   M = mean of d dᵀ over the previous history_s,
//     K = max(1, correlation_s / window_s).
// M covers the motion, the vibration, b̂_a's error and the tilt error (conservative); K makes the
// K windows within one correlation time count as one measurement (their errors are nearly fully
// correlated: K updates of variance K·σ² carry the information of one of σ²), instead of
// K times the information they hold.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <deque>
#include <optional>

#include "core/types.hpp"
#include "estimator/attitude/gravity_update.hpp"

namespace dsvio::estimator {

struct WindowedGravity {
  TimeNs t_ns = 0;         // the last sample's time (the update's time)
  Eigen::Vector3d z_mps2;  // z̄, body frame at t_ns
  Eigen::Matrix3d R;       // its covariance
  int samples = 0;         // N
};

class GravityWindow {
 public:
  GravityWindow(const GravityUpdateConfig& config, double accel_noise_density, double gravity_mps2)
      : config_(config), accel_noise_density_(accel_noise_density), gravity_mps2_(gravity_mps2) {}

  // Adds one sample with the filter's R_GtoI and b̂_a at its time (after propagation to it). When
  // the window spans window_s, returns its measurement (nullopt while filling, while the history is
  // shorter than half of history_s, or when the norm gate rejects the window mean) and starts the
  // next window.
  std::optional<WindowedGravity> add(const ImuSample& sample, const Eigen::Matrix3d& R_GtoI,
                                     const Eigen::Vector3d& b_a);
  void clear();

  std::size_t historySize() const { return history_.size(); }
  std::uint64_t gated() const { return gated_; }

 private:
  struct Deviation {
    TimeNs t_ns;
    Eigen::Vector3d d_G;
  };

  GravityUpdateConfig config_;
  double accel_noise_density_;
  double gravity_mps2_;
  // Current window.
  int n_ = 0;
  TimeNs first_ns_ = 0, last_ns_ = 0;
  Eigen::Vector3d sum_G_ = Eigen::Vector3d::Zero();    // Σ R̂_kᵀ a_m,k
  Eigen::Vector3d sum_b_G_ = Eigen::Vector3d::Zero();  // Σ R̂_kᵀ b̂_a
  std::deque<Deviation> history_;
  std::uint64_t gated_ = 0;
};

}  // namespace dsvio::estimator
