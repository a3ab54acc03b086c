#include "estimator/filter/innovation_covariance.hpp"

namespace dsvio::estimator {

namespace {

using CloneRows = Eigen::Matrix<double, Eigen::Dynamic, kCloneErrorDim>;
using ObsRows =
    Eigen::Matrix<double, Eigen::Dynamic, kCloneErrorDim, Eigen::ColMajor, 4, kCloneErrorDim>;

// A_ji = J_j P_ji J_iᵀ for observation j (Rj rows from b) and i (Ri rows from a), with
// P_ji = P[clone j, clone i]: fixed sizes, 2 (mono) or 4 (stereo) rows.
template <int Rj, int Ri>
void clonePair(const CloneRows& H_clone, int b, int a, const Eigen::MatrixXd& P, int cj, int ci,
               Eigen::MatrixXd& A) {
  const Eigen::Matrix<double, kCloneErrorDim, Ri> X =
      P.block<kCloneErrorDim, kCloneErrorDim>(cj, ci) * H_clone.middleRows<Ri>(a).transpose();
  A.block<Rj, Ri>(b, a).noalias() = H_clone.middleRows<Rj>(b) * X;
}

template <int Rj>
void clonePair(const CloneRows& H_clone, int b, int a, int ri, const Eigen::MatrixXd& P, int cj,
               int ci, Eigen::MatrixXd& A) {
  if (ri == 4) {
    clonePair<Rj, 4>(H_clone, b, a, P, cj, ci, A);
  } else {
    clonePair<Rj, 2>(H_clone, b, a, P, cj, ci, A);
  }
}

// B ← H B H for B the lower triangle of a symmetric matrix and H = I - τ v vᵀ (v(0) = 1, the
// rest `essential`): H B H = B - v wᵀ - w vᵀ with p = τ B v, w = p - (τ/2)(vᵀp) v.
void reflectBothSides(double tau, const Eigen::Ref<const Eigen::VectorXd>& essential,
                      Eigen::Block<Eigen::MatrixXd> B) {
  if (tau == 0.0) return;  // H = I
  const int n = static_cast<int>(B.rows());
  Eigen::VectorXd v(n);
  v(0) = 1.0;
  v.tail(n - 1) = essential;
  Eigen::VectorXd p(n);
  p.noalias() = tau * (B.selfadjointView<Eigen::Lower>() * v);
  p -= (0.5 * tau * v.dot(p)) * v;
  B.selfadjointView<Eigen::Lower>().rankUpdate(v, p, -1.0);
}

}  // namespace

Eigen::MatrixXd innovationCovarianceWithoutNoise(const MsckfState& state,
                                                 const std::vector<CloneId>& clones,
                                                 const VariableList& calib_vars,
                                                 const UnprojectedFeature& f) {
  VariableList vars = state.cloneVariables(clones);
  vars.insert(vars.end(), calib_vars.begin(), calib_vars.end());
  const Eigen::MatrixXd P = state.marginalCovariance(vars);  // [clones | calibration]
  const int n_obs = static_cast<int>(clones.size());
  const int n = static_cast<int>(f.H_clone.rows());
  const int k = static_cast<int>(f.H_c.cols());
  const int calib0 = kCloneErrorDim * n_obs;  // first calibration column
  // The clones' part, lower block triangle (j >= i); the upper blocks are never read.
  Eigen::MatrixXd A(n, n);
  for (int i = 0, a = 0; i < n_obs; a += f.obs_rows[i], ++i) {
    for (int j = i, b = a; j < n_obs; b += f.obs_rows[j], ++j) {
      const int cj = kCloneErrorDim * j, ci = kCloneErrorDim * i;
      if (f.obs_rows[j] == 4) {
        clonePair<4>(f.H_clone, b, a, f.obs_rows[i], P, cj, ci, A);
      } else {
        clonePair<2>(f.H_clone, b, a, f.obs_rows[i], P, cj, ci, A);
      }
    }
  }
  // The calibration's part, H_x P_xc H_cᵀ + H_c P_cx H_xᵀ + H_c P_cc H_cᵀ = Z H_cᵀ + H_c Zᵀ with
  // Z = H_x P_xc + ½ H_c P_cc: one product with the dense H_c instead of three.
  if (k > 0) {
    Eigen::MatrixXd Z(n, k);
    Z.noalias() = 0.5 * f.H_c * P.bottomRightCorner(k, k);
    for (int i = 0, a = 0; i < n_obs; a += f.obs_rows[i], ++i) {
      const ObsRows J_i = f.H_clone.middleRows(a, f.obs_rows[i]);
      Z.middleRows(a, f.obs_rows[i]).noalias() +=
          J_i * P.block(kCloneErrorDim * i, calib0, kCloneErrorDim, k);
    }
    const Eigen::MatrixXd G = Z * f.H_c.transpose();
    A.triangularView<Eigen::Lower>() += G + G.transpose();
  }
  // Qᵀ A Q with Q = H_0 H_1 H_2, reflector h acting on rows and columns h..: the rows above it
  // stay the feature's and are dropped, so only the block it touches is carried.
  const Eigen::MatrixXd& qr = f.H_f.matrixQR();
  for (int h = 0; h < 3; ++h) {
    reflectBothSides(f.H_f.hCoeffs()(h), qr.col(h).tail(n - h - 1),
                     A.bottomRightCorner(n - h, n - h));
  }
  return A.bottomRightCorner(n - 3, n - 3).selfadjointView<Eigen::Lower>();
}

}  // namespace dsvio::estimator
