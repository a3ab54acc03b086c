// Stage 1 of DS-VIO (paper §III): a small attitude EKF over [q_GtoI, b_g], propagated with the
// gyroscope at every IMU sample and corrected by the accelerometer's reading of gravity
// (gravity_update.hpp: gated and noise-inflated by | ‖a_m‖ - g |). Alone it is a tilt estimator
// (roll/pitch + the gyro bias about the horizontal body axes; yaw is unobservable and only
// propagated). In `cascade` coupling stage 2 writes its orientation, gyro bias and their
// covariance back with setState after each visual update.
//
// Error state (6): [δθ, b̃_g], R_GtoI = (I - [δθ]×) R̂_GtoI (JPL, q = δq ⊗ q̂), b_g = b̂_g + b̃_g.
// The paper's 7-state form propagates the quaternion with Φ_q ≈ I + (h/2) Ω(ω̂), h = t_{k+1} - t_k,
// and Φ_b = I₃ (DESIGN.md errata); its 4×4 quaternion covariance is singular along the unit-norm
// constraint. The error state is the same filter in minimal coordinates: the vector part of
// δq = q ⊗ q̂⁻¹ (= δθ/2) evolves with the same first-order map, giving
//     Φ_θθ = exp(-[ω̂]× h) (≈ I - h [ω̂]×),  Φ_θb = -∫₀ʰ exp(-[ω̂]× τ) dτ (≈ -h I),  Φ_bθ = 0,
//     Φ_bb = I₃
// from δθ̇ = -[ω̂]× δθ - b̃_g - n_g, ḃ_g = n_wg; the coupling Φ_θb is what makes b_g observable.
// Discrete noise from Kalibr's densities σ_g [rad/s/√Hz], σ_wg [rad/s²/√Hz] (the per-sample rate
// noise is σ_g² · rate; over h it integrates to an angle variance σ_g² h):
//     Q_θθ = (σ_g² h + σ_wg² h³/3) I,  Q_θb = -σ_wg² h²/2 I,  Q_bb = σ_wg² h I.
// Mean: ω̂ = (ω_m,k + ω_m,k+1)/2 - b̂_g held over h, R_{k+1} = exp(-[ω̂ h]×) R_k (closed form).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "core/rotation.hpp"
#include "core/status.hpp"
#include "core/types.hpp"
#include "estimator/attitude/gravity_update.hpp"
#include "estimator/attitude/gravity_window.hpp"

namespace dsvio::estimator {

struct AttitudeFilterConfig {
  ImuNoise imu_noise;
  double gravity_mps2 = kDefaultGravity_mps2;
  GravityUpdateConfig gravity;
  Status validate() const;
};

struct AttitudeFilterStats {
  std::uint64_t propagations = 0;
  std::uint64_t updates = 0;
  std::uint64_t gated = 0;     // samples skipped by the gate
  std::uint64_t rejected = 0;  // non-finite samples, times not after the state
};

// Φ and Q_d of one interval (see the header comment), exposed for tests and stage-2 wiring.
void attitudeTransition(const Eigen::Vector3d& omega_hat_radps, double h_s, const ImuNoise& noise,
                        Mat6* Phi, Mat6* Q);

class AttitudeFilter {
 public:
  explicit AttitudeFilter(const AttitudeFilterConfig& config)
      : config_(config),
        window_(config.gravity, config.imu_noise.accel_noise_density, config.gravity_mps2) {}

  // Starts at t_ns with the given mean and 6×6 covariance over [δθ, b̃_g].
  Status initialize(TimeNs t_ns, const QuatJpl& q_GtoI, const Eigen::Vector3d& b_g, const Mat6& P);
  bool initialized() const { return initialized_; }

  // propagate(sample), then the gravity update: with GravityUpdateConfig::window_s > 0 the
  // windowed measurement (gravity_window.hpp) when a window completes, else
  // updateGravity(sample.a_mps2) on every n-th sample (every_n_samples). True when applied.
  Expected<bool> processImu(const ImuSample& sample);
  // propagate(sample) and the sample into the window; the completed window's measurement, not
  // applied (the consistent cascade applies it to stage 2 and writes the result back).
  Expected<std::optional<WindowedGravity>> propagateAndMeasure(const ImuSample& sample);
  // The windowed measurement at the current time: r = z̄ - R̂ g_up - b̂_a, H over δθ.
  Status updateWindowed(const WindowedGravity& m);
  // The accelerometer bias the windowed measurement subtracts (stage 2's estimate in cascade;
  // zero by default: the paper's stage 1 has none).
  void setAccelBias(const Eigen::Vector3d& b_a) { b_a_ = b_a; }
  const Eigen::Vector3d& accelBias() const { return b_a_; }
  // Gyro propagation to sample.t_ns (must be after the state time, except the first sample after
  // initialize, which may be at the state time and only records the rate).
  Status propagate(const ImuSample& sample);
  // Accelerometer update at the current time; false when gated out.
  Expected<bool> updateGravity(const Eigen::Vector3d& a_m_mps2);

  // Stage 2 writes back (cascade): orientation, gyro bias and their 6×6 covariance.
  Status setState(const QuatJpl& q_GtoI, const Eigen::Vector3d& b_g, const Mat6& P);
  // The same, valid at t_ns (not before the filter time), which becomes the filter time: the next
  // propagation integrates from there.
  Status setStateAt(TimeNs t_ns, const QuatJpl& q_GtoI, const Eigen::Vector3d& b_g, const Mat6& P);

  TimeNs timeNs() const { return t_ns_; }
  const QuatJpl& qGtoI() const { return q_GtoI_; }
  Eigen::Matrix3d rGtoI() const { return jplToRot(q_GtoI_); }
  const Eigen::Vector3d& gyroBias() const { return b_g_; }
  const Mat6& covariance() const { return P_; }
  // The bias-corrected body rate of the last propagation interval.
  const Eigen::Vector3d& lastOmegaHat() const { return omega_hat_; }
  const AttitudeFilterStats& stats() const { return stats_; }
  const AttitudeFilterConfig& config() const { return config_; }

 private:
  // EKF correction with the gravity residual r (3) and its covariance R; H over δθ.
  Status correct(const Eigen::Vector3d& r, const Eigen::Matrix3d& R);

  AttitudeFilterConfig config_;
  bool initialized_ = false;
  bool have_rate_ = false;
  TimeNs t_ns_ = 0;
  QuatJpl q_GtoI_ = QuatJpl(0, 0, 0, 1);
  Eigen::Vector3d b_g_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_a_ = Eigen::Vector3d::Zero();
  GravityWindow window_;
  Eigen::Vector3d last_w_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_hat_ = Eigen::Vector3d::Zero();
  double last_dt_s_ = 0.005;
  std::uint64_t samples_seen_ = 0;  // for GravityUpdateConfig::every_n_samples
  Mat6 P_ = Mat6::Identity();
  AttitudeFilterStats stats_;
};

}  // namespace dsvio::estimator
