#include "estimator/filter/innovation_covariance.hpp"

namespace dsvio::estimator {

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
  const int m = calib0 + k;
  using ObsRows =
      Eigen::Matrix<double, Eigen::Dynamic, kCloneErrorDim, Eigen::ColMajor, 4, kCloneErrorDim>;
  // A's lower block triangle, column block by column block (observation i): with
  // U_i = P H_iᵀ (from clone i's rows down: the rows the blocks A_ji, j >= i, read),
  // A_ji = J_j U_i[clone j] + C_j U_i[calibration]. The upper blocks are never read.
  Eigen::MatrixXd A(n, n);
  Eigen::MatrixXd U(m, 4);
  for (int i = 0, a = 0; i < n_obs; a += f.obs_rows[i], ++i) {
    const int r = f.obs_rows[i], c = kCloneErrorDim * i, len = m - c;
    const ObsRows J_i = f.H_clone.middleRows(a, r);
    auto U_i = U.topLeftCorner(len, r);
    U_i.noalias() = P.block(c, c, len, kCloneErrorDim) * J_i.transpose();
    if (k > 0) U_i.noalias() += P.block(c, calib0, len, k) * f.H_c.middleRows(a, r).transpose();
    for (int j = i, b = a; j < n_obs; b += f.obs_rows[j], ++j) {
      A.block(b, a, f.obs_rows[j], r).noalias() =
          f.H_clone.middleRows(b, f.obs_rows[j]) *
          U_i.middleRows<kCloneErrorDim>(kCloneErrorDim * (j - i));
    }
    if (k > 0) A.block(a, a, n - a, r).noalias() += f.H_c.bottomRows(n - a) * U_i.bottomRows(k);
  }
  // Qᵀ A Q with Q = H_0 H_1 H_2, H_h = I - τ v vᵀ acting on rows (and columns) h..: for the
  // block B they touch, H B H = B - v wᵀ - w vᵀ with p = τ B v, w = p - (τ/2)(vᵀp) v. The rows
  // above h stay the feature's and are dropped, so only B is carried.
  const Eigen::MatrixXd& qr = f.H_f.matrixQR();
  Eigen::VectorXd v, p;
  for (int h = 0; h < 3; ++h) {
    const int len = n - h;
    const double tau = f.H_f.hCoeffs()(h);
    if (tau == 0.0) continue;  // H_h = I
    v.resize(len);
    v(0) = 1.0;
    v.tail(len - 1) = qr.col(h).tail(len - 1);
    auto B = A.bottomRightCorner(len, len);
    p.noalias() = tau * (B.selfadjointView<Eigen::Lower>() * v);
    p -= (0.5 * tau * v.dot(p)) * v;
    B.selfadjointView<Eigen::Lower>().rankUpdate(v, p, -1.0);
  }
  return A.bottomRightCorner(n - 3, n - 3).selfadjointView<Eigen::Lower>();
}

}  // namespace dsvio::estimator
