// IMU preintegration between two times (Lupton & Sukkarieh; Forster et al. 2017), for the motion
// initializer: the IMU's relative rotation ΔR, velocity change β and position change α expressed in
// the first IMU frame I_i, independent of the unknown global state:
//   R_ItoV(t_j) = R_ItoV(t_i) ΔR
//   v_j = v_i + g_V Δt + R_ItoV(t_i) β
//   p_j = p_i + v_i Δt + ½ g_V Δt² + R_ItoV(t_i) α
// with first-order Jacobians of ΔR, β, α in the biases used (so a bias change need not re-integrate
// for a linear solve) and the covariance of [δθ, δβ, δα] from the white IMU noise.
//
// Inputs are linear between samples; the ends are interpolated (or the nearest sample held when the
// data stop just short of an end, up to max_hold_s).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"

namespace dsvio::estimator {

struct Preintegrated {
  double dt_s = 0.0;
  Eigen::Matrix3d dR = Eigen::Matrix3d::Identity();  // R_{I_j}to{I_i}
  Eigen::Vector3d beta = Eigen::Vector3d::Zero();    // Δv in I_i [m/s]
  Eigen::Vector3d alpha = Eigen::Vector3d::Zero();   // Δp in I_i [m]
  // Jacobians in the biases: ΔR(b_g + δ) ≈ ΔR Exp(dR_dbg δ), β(b + δ) ≈ β + dbeta_db* δ, ...
  Eigen::Matrix3d dR_dbg = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dbeta_dbg = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dbeta_dba = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dalpha_dbg = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dalpha_dba = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 9, 9> cov = Eigen::Matrix<double, 9, 9>::Zero();  // [δθ, δβ, δα]
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();  // the biases integrated with
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
};

// Integrates `imu` (time-ordered) over [t0_ns, t1_ns] with biases b_g, b_a.
Expected<Preintegrated> preintegrate(const std::vector<ImuSample>& imu, TimeNs t0_ns, TimeNs t1_ns,
                                     const Eigen::Vector3d& b_g, const Eigen::Vector3d& b_a,
                                     const ImuNoise& noise, double max_hold_s = 0.02);

// The first-order bias correction of ΔR, β, α (for b_g + dbg, b_a + dba).
Eigen::Matrix3d correctedDeltaR(const Preintegrated& p, const Eigen::Vector3d& dbg);
Eigen::Vector3d correctedBeta(const Preintegrated& p, const Eigen::Vector3d& dbg,
                              const Eigen::Vector3d& dba);
Eigen::Vector3d correctedAlpha(const Preintegrated& p, const Eigen::Vector3d& dbg,
                               const Eigen::Vector3d& dba);

}  // namespace dsvio::estimator
