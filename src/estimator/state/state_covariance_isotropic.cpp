// StateCovariance's EKF update for isotropic measurement noise R = σ² I (every visual update): the
// general Joseph form (state_covariance.cpp) spends about two thirds of its products on terms that
// cancel when K is the optimal gain, and its K R Kᵀ on a d × d identity. Here, with S = H P_BB Hᵀ +
// σ² I = L Lᵀ and W = L⁻¹ H P_Bx:
//   δx = Wᵀ L⁻¹ r,   P <- P - Wᵀ W,
// which is P - K S Kᵀ exactly (K = P_xB Hᵀ S⁻¹ = Wᵀ L⁻¹), in about a third of the products; Wᵀ W is
// formed as one symmetric rank-d update, so P stays exactly symmetric without a separate pass.
#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "estimator/state/covariance_blocks.hpp"
#include "estimator/state/state_covariance.hpp"

namespace dsvio::estimator {

Status StateCovariance::update(const VariableList& vars, const Eigen::MatrixXd& H,
                               const Eigen::VectorXd& r, double sigma2) {
  constexpr const char* kWhere = "estimator/state";
  std::vector<int> offsets;
  int m = 0;
  DSVIO_RETURN_IF_ERROR(offsetsOf(vars, &offsets, &m));
  const int d = static_cast<int>(r.size());
  if (H.cols() != m || H.rows() != d) {
    return makeError(kWhere, "update: H " + std::to_string(H.rows()) + "x" +
                                 std::to_string(H.cols()) + ", r " + std::to_string(d) +
                                 ", variables " + std::to_string(m) + " do not match");
  }
  if (d == 0) return Status::ok();
  if (!H.allFinite() || !r.allFinite() || !std::isfinite(sigma2)) {
    return makeError(kWhere, "update: non-finite Jacobian, residual or noise");
  }
  const int n = dim();
  // P_Bx: the rows of the variables H is over (P is symmetric, so rows serve as columns).
  const Eigen::MatrixXd P_Bx = gatherRows(P_, offsets, vars, m);
  // A compressed H (stackAndCompress) is square upper triangular: half the products.
  const bool triangular = d == m && H.isUpperTriangular(0.0);
  Eigen::MatrixXd HP(d, n);  // H P_Bx
  if (triangular) {
    HP.noalias() = H.triangularView<Eigen::Upper>() * P_Bx;
  } else {
    HP.noalias() = H * P_Bx;
  }
  const Eigen::MatrixXd HP_B = gatherCols(HP, offsets, vars, m);  // H P_BB
  Eigen::MatrixXd S(d, d);
  if (triangular) {
    S.noalias() = HP_B * H.transpose().triangularView<Eigen::Lower>();
  } else {
    S.noalias() = HP_B * H.transpose();
  }
  S = 0.5 * (S + S.transpose());
  S.diagonal().array() += sigma2;
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) {
    return makeError(kWhere, "update: innovation covariance is not positive definite");
  }
  llt.matrixL().solveInPlace(HP);  // now W = L⁻¹ H P_Bx
  Eigen::VectorXd v = r;
  llt.matrixL().solveInPlace(v);
  Eigen::VectorXd dx(n);
  dx.noalias() = HP.transpose() * v;
  if (!dx.allFinite()) return makeError(kWhere, "update: non-finite correction");
  P_.selfadjointView<Eigen::Lower>().rankUpdate(HP.transpose(), -1.0);
  for (int j = 1; j < n; ++j) P_.col(j).head(j) = P_.row(j).head(j).transpose();
  applyCorrection(dx);
  return Status::ok();
}

}  // namespace dsvio::estimator
