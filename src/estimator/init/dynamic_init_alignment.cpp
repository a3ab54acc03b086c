#include "estimator/init/dynamic_init_alignment.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "core/rotation.hpp"
#include "estimator/init/preintegration.hpp"

namespace dsvio::estimator {
namespace {

constexpr const char* kWhere = "estimator/dynamic_init_alignment";

Eigen::Matrix<double, 3, 2> tangentBasis(const Eigen::Vector3d& n) {
  const Eigen::Vector3d a =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = n.cross(a).normalized();
  B.col(1) = n.cross(B.col(0));
  return B;
}

Expected<std::vector<Preintegrated>> integrateAll(const AlignmentInput& in,
                                                  const Eigen::Vector3d& b_g,
                                                  const ImuNoise& noise) {
  std::vector<Preintegrated> out;
  for (size_t k = 0; k + 1 < in.t_ns.size(); ++k) {
    auto p = preintegrate(in.imu, in.t_ns[k], in.t_ns[k + 1], b_g, Eigen::Vector3d::Zero(), noise);
    if (!p) return p.error();
    out.push_back(std::move(*p));
  }
  return out;
}

// Whitening of a symmetric positive definite covariance: L⁻¹ with Σ = L Lᵀ.
template <int N>
Eigen::Matrix<double, N, N> whitener(const Eigen::Matrix<double, N, N>& S) {
  const Eigen::Matrix<double, N, N> L = S.llt().matrixL();
  return L.inverse();
}

}  // namespace

Expected<AlignmentResult> alignVisualInertial(const AlignmentInput& in,
                                              const AlignmentConfig& cfg) {
  const size_t n = in.t_ns.size();
  if (n < 3 || in.R_C0toV.size() != n || in.p_C0inV.size() != n || in.relative.size() + 1 != n) {
    return makeError(kWhere, "need at least 3 frames with poses and relative poses");
  }
  AlignmentResult res;
  const Eigen::Matrix3d R_C0toI = cfg.T_C0toI.linear();
  const Eigen::Vector3d p_IinC0 = -R_C0toI.transpose() * cfg.T_C0toI.translation();
  for (size_t k = 0; k < n; ++k) {
    res.R_ItoV.push_back(in.R_C0toV[k] * R_C0toI.transpose());
    res.p_IinV.push_back(in.p_C0inV[k] + in.R_C0toV[k] * p_IinC0);
  }
  const size_t m = n - 1;  // frame pairs

  // 1. Gyro bias.
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  std::vector<Preintegrated> pre;
  for (int it = 0; it < cfg.gyro_iterations; ++it) {
    auto p = integrateAll(in, b_g, cfg.noise);
    if (!p) return p.error();
    pre = std::move(*p);
    Eigen::Matrix3d H = Eigen::Matrix3d::Identity() / std::pow(cfg.sigma_gyro_bias_prior_radps, 2);
    Eigen::Vector3d g = -H * b_g;  // prior on the total bias, at zero
    double chi2 = b_g.dot(H * b_g);
    for (size_t k = 0; k < m; ++k) {
      const Eigen::Matrix3d R_vis = res.R_ItoV[k].transpose() * res.R_ItoV[k + 1];
      const Eigen::Vector3d r = logSO3(pre[k].dR.transpose() * R_vis);
      const double var_vis = in.relative[k].cov.topLeftCorner<3, 3>().trace() / 3.0;
      const Eigen::Matrix3d W =
          (pre[k].cov.topLeftCorner<3, 3>() + var_vis * Eigen::Matrix3d::Identity()).inverse();
      const Eigen::Matrix3d& J = pre[k].dR_dbg;
      H += J.transpose() * W * J;
      g += J.transpose() * W * r;
      chi2 += r.dot(W * r);
    }
    const Eigen::Vector3d dbg = H.ldlt().solve(g);
    if (!dbg.allFinite()) return makeError(kWhere, "gyro bias: singular system");
    b_g += dbg;
    res.cov_bg = H.inverse();
    res.gyro_chi2_per_dof = chi2 / static_cast<double>(3 * m);
  }
  auto p = integrateAll(in, b_g, cfg.noise);
  if (!p) return p.error();
  pre = std::move(*p);
  res.b_g = b_g;
  res.cov_bg *= std::max(1.0, res.gyro_chi2_per_dof);

  // 2. Velocities, gravity, accelerometer bias. Unknowns y = [v_0..v_{n-1}, g (3 free | 2 w),
  // b_a]; residuals per pair [r_v; r_p] in I_k, whitened.
  const int nv = static_cast<int>(3 * n);
  std::vector<Eigen::Vector3d> v(n, Eigen::Vector3d::Zero());
  Eigen::Vector3d g_V = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, 2> B = Eigen::Matrix<double, 3, 2>::Zero();
  std::vector<Eigen::Matrix<double, 6, 6>> Wk(m);
  for (size_t k = 0; k < m; ++k) {
    Eigen::Matrix<double, 6, 6> S = Eigen::Matrix<double, 6, 6>::Zero();
    S.topLeftCorner<3, 3>() = pre[k].cov.block<3, 3>(3, 3);
    S.topRightCorner<3, 3>() = pre[k].cov.block<3, 3>(3, 6);
    S.bottomLeftCorner<3, 3>() = pre[k].cov.block<3, 3>(6, 3);
    S.bottomRightCorner<3, 3>() = pre[k].cov.block<3, 3>(6, 6);
    const auto& C = in.relative[k].cov;
    const double var_t = C.bottomRightCorner<3, 3>().trace() / 3.0 +
                         C.topLeftCorner<3, 3>().trace() / 3.0 * p_IinC0.squaredNorm();
    S.bottomRightCorner<3, 3>() += var_t * Eigen::Matrix3d::Identity();
    S += 1e-12 * Eigen::Matrix<double, 6, 6>::Identity();
    Wk[k] = whitener<6>(S);
  }
  const double var_ba = std::pow(cfg.sigma_accel_bias_prior_mps2, 2);
  Eigen::MatrixXd Hfinal;
  double chi2 = 0.0;
  int dof = 1;
  for (int it = 0; it <= cfg.gravity_iterations; ++it) {
    const bool free_g = it == 0;
    const int ng = free_g ? 3 : 2;
    const int ny = nv + ng + 3;
    const int ia = nv + ng;
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(6 * m + 3), ny);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(J.rows());
    for (size_t k = 0; k < m; ++k) {
      const Eigen::Matrix3d Rt = res.R_ItoV[k].transpose();
      const double dt = pre[k].dt_s;
      const Eigen::Vector3d dba = b_a - pre[k].b_a;
      Eigen::Matrix<double, 6, 1> rk;
      rk.head<3>() =
          Rt * (v[k + 1] - v[k] - g_V * dt) - correctedBeta(pre[k], Eigen::Vector3d::Zero(), dba);
      rk.tail<3>() = Rt * (res.p_IinV[k + 1] - res.p_IinV[k] - v[k] * dt - 0.5 * g_V * dt * dt) -
                     correctedAlpha(pre[k], Eigen::Vector3d::Zero(), dba);
      Eigen::Matrix<double, 6, Eigen::Dynamic> Jk = Eigen::MatrixXd::Zero(6, ny);
      Jk.block<3, 3>(0, static_cast<Eigen::Index>(3 * k)) = -Rt;
      Jk.block<3, 3>(0, static_cast<Eigen::Index>(3 * k + 3)) = Rt;
      Jk.block<3, 3>(3, static_cast<Eigen::Index>(3 * k)) = -Rt * dt;
      const Eigen::Matrix3d dgv = -Rt * dt, dgp = -0.5 * Rt * dt * dt;
      if (free_g) {
        Jk.block<3, 3>(0, nv) = dgv;
        Jk.block<3, 3>(3, nv) = dgp;
      } else {
        Jk.block<3, 2>(0, nv) = dgv * cfg.gravity_mps2 * B;
        Jk.block<3, 2>(3, nv) = dgp * cfg.gravity_mps2 * B;
      }
      Jk.block<3, 3>(0, ia) = -pre[k].dbeta_dba;
      Jk.block<3, 3>(3, ia) = -pre[k].dalpha_dba;
      J.middleRows(static_cast<Eigen::Index>(6 * k), 6) = Wk[k] * Jk;
      r.segment<6>(static_cast<Eigen::Index>(6 * k)) = Wk[k] * rk;
    }
    const double sba = std::sqrt(var_ba);
    J.bottomRows(3).block<3, 3>(0, ia) = Eigen::Matrix3d::Identity() / sba;
    r.tail<3>() = b_a / sba;
    const Eigen::MatrixXd H = J.transpose() * J;
    const Eigen::VectorXd dy = H.ldlt().solve(-J.transpose() * r);
    if (!dy.allFinite()) return makeError(kWhere, "gravity/velocity: singular system");
    for (size_t k = 0; k < n; ++k) v[k] += dy.segment<3>(static_cast<Eigen::Index>(3 * k));
    b_a += dy.segment<3>(ia);
    if (free_g) {
      g_V += dy.segment<3>(nv);
      res.g_V_free = g_V;
      if (g_V.norm() < 1e-3) return makeError(kWhere, "gravity estimate vanishes");
      g_V = cfg.gravity_mps2 * g_V.normalized();
    } else {
      g_V = cfg.gravity_mps2 * (g_V / cfg.gravity_mps2 + B * dy.segment<2>(nv)).normalized();
    }
    B = tangentBasis(g_V.normalized());
    // The covariance and χ² of the last iteration (at a converged point the step is tiny).
    Hfinal = H;
    chi2 = (r + J * dy).squaredNorm();
    dof = std::max(1, static_cast<int>(J.rows()) - ny);
  }
  res.chi2_per_dof = chi2 / dof;
  const Eigen::MatrixXd cov = Hfinal.inverse() * std::max(1.0, res.chi2_per_dof);
  const int iv = static_cast<int>(3 * (n - 1));
  const int idx[8] = {iv, iv + 1, iv + 2, nv, nv + 1, nv + 2, nv + 3, nv + 4};
  for (int a = 0; a < 8; ++a) {
    for (int b = 0; b < 8; ++b) res.cov_v_w_ba(a, b) = cov(idx[a], idx[b]);
  }
  res.v_IinV = v;
  res.g_V = g_V;
  res.b_a = b_a;
  res.B = B;  // the basis of the last linearization is the one the covariance refers to
  return res;
}

}  // namespace dsvio::estimator
