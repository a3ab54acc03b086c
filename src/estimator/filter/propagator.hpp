// IMU propagation of the stage-2 MSCKF: mean, transition matrix Φ, discrete noise Q_d, and the
// OC-EKF modification of Φ.
//
// Model (Mourikis & Roumeliotis 2007, Sun et al. 2018), JPL q_GtoI, g_G = (0, 0, -g):
//   q̇ = ½ Ω(ω_m - b_g) q,  ḃ_g = n_wg,  v̇ = R_GtoIᵀ (a_m - b_a) + g_G,  ḃ_a = n_wa,  ṗ = v.
// Error dynamics x̃̇ = F x̃ + G n, n = [n_g, n_wg, n_a, n_wa] (our derivation; the paper's appendix F
// has wrong b_a and p rows, DESIGN.md §4):
//   F = [ -[ω̂]×       -I   0   0      0 ]     G = [ -I  0   0     0 ]
//       [  0           0   0   0      0 ]         [  0  I   0     0 ]
//       [ -R̂ᵀ[â]×      0   0  -R̂ᵀ     0 ]         [  0  0  -R̂ᵀ    0 ]
//       [  0           0   0   0      0 ]         [  0  0   0     I ]
//       [  0           0   I   0      0 ]         [  0  0   0     0 ]
// with ω̂ = ω_m - b̂_g, â = a_m - b̂_a.
//
// Discretization, per IMU interval [t0, t1] with inputs linear between the two samples:
// - mean: classic RK4 on (q, v, p) (quaternion renormalized);
// - Φ: the same RK4 applied to the variational equation Φ̇ = F(t) Φ with F at the RK4 stages, which
//   is the Jacobian of the discrete mean map (better than msckf_vio's 3rd-order series of F·dt);
// - Q_d = ∫ Φ(t1,s) G Q_c Gᵀ Φ(t1,s)ᵀ ds, by RK4 on Ṗ = F P + P Fᵀ + G Q_c Gᵀ from P = 0, with
//   Q_c = diag(σ_g², σ_wg², σ_a², σ_wa²) from Kalibr's continuous densities (σ² per Hz).
#pragma once

#include <Eigen/Core>

#include "core/types.hpp"
#include "estimator/state/msckf_types.hpp"

namespace dsvio::estimator {

struct PropagationResult {
  ImuState state;  // at t1
  Mat15 Phi = Mat15::Identity();
  Mat15 Q = Mat15::Zero();
};

class ImuPropagator {
 public:
  ImuPropagator(const ImuNoise& noise, double gravity_mps2);

  const Eigen::Vector3d& gravity() const { return g_G_; }
  const ImuNoise& noise() const { return noise_; }
  // New densities for the following propagations (imu_noise_meter.hpp).
  void setNoise(const ImuNoise& noise);
  // White-noise densities per IMU axis (the random walks stay noise()'s): the gyro's enter δθ
  // as they are, the accelerometer's as R̂ᵀ diag(σ_a²) R̂ in ṽ, at each RK4 stage's orientation.
  void setAxisDensities(const Eigen::Vector3d& gyro_density, const Eigen::Vector3d& accel_density);

  // Continuous-time F and G at one point (exposed for tests and the observability analysis).
  static Mat15 continuousF(const Eigen::Matrix3d& R_GtoI, const Eigen::Vector3d& w_hat,
                           const Eigen::Vector3d& a_hat);
  static Eigen::Matrix<double, kImuErrorDim, 12> continuousG(const Eigen::Matrix3d& R_GtoI);
  // G Q_c Gᵀ for isotropic noises (constant); with per-axis accelerometer densities its ṽ block
  // depends on the orientation: continuousNoise(R_GtoI).
  Mat15 continuousNoise() const;
  Mat15 continuousNoise(const Eigen::Matrix3d& R_GtoI) const;

  // Propagates x (at u0.t_ns) to u1.t_ns; requires u1.t_ns > u0.t_ns. Φ is the unconstrained
  // transition; apply applyObservabilityConstraint for OC-EKF.
  PropagationResult propagate(const ImuState& x, const ImuSample& u0, const ImuSample& u1) const;

 private:
  ImuNoise noise_;
  Eigen::Vector3d gyro_var_, accel_var_;  // white-noise σ_c² per IMU axis
  bool accel_isotropic_ = true;           // ṽ block σ_a² I, independent of the orientation
  Eigen::Vector3d g_G_;
};

// The mean of ImuPropagator::propagate alone (the same RK4, bit for bit), without Φ and Q_d: for
// predictions that need no covariance (a pose at IMU rate). g_G = (0, 0, -g).
ImuState propagateMean(const ImuState& x, const ImuSample& u0, const ImuSample& u1,
                       const Eigen::Vector3d& g_G);

// The input at t_ns on the segment between samples a and b (linear; b's value held beyond b, a's
// before a): the u0 of a propagation from a state between two samples.
ImuSample imuInputAt(const ImuSample& a, const ImuSample& b, TimeNs t_ns);

// OC-EKF (Hesch et al. 2014; the form of msckf_vio's processModel): modify Φ so that it maps the
// unobservable yaw direction evaluated at the previous null point `null_k` to the one at the new
// estimate x_k1:  Φ11 = R_{k+1} R_null,kᵀ, and Φ31, Φ51 replaced by their closest matrices (in the
// Frobenius sense) satisfying Φ31 u = [v_null,k - v_{k+1}]× g and
// Φ51 u = [v_null,k dt + p_null,k - p_{k+1}]× g, with u = R_null,k g.
void applyObservabilityConstraint(const ImuNullState& null_k, const ImuState& x_k1, double dt_s,
                                  const Eigen::Vector3d& g_G, Mat15* Phi);

// The 4 unobservable directions of the IMU error state at a point (Hesch et al.): columns 0-2
// global translation [0; 0; 0; 0; I], column 3 yaw about gravity [R g; 0; -[v]× g; 0; -[p]× g].
Eigen::Matrix<double, kImuErrorDim, 4> imuNullspace(const QuatJpl& q_GtoI,
                                                    const Eigen::Vector3d& v_IinG,
                                                    const Eigen::Vector3d& p_IinG,
                                                    const Eigen::Vector3d& g_G);

}  // namespace dsvio::estimator
