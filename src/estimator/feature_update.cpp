#include "estimator/feature_update.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <limits>
#include <map>

#include "estimator/stereo_measurement.hpp"

namespace dsvio::estimator {

bool projectFeature(const MsckfState& state, const FeatureTrack& track,
                    const std::vector<CloneId>& clones, const Eigen::Vector3d& p_FinG,
                    const FeatureJacobianOptions& options, ProjectedFeature* out) {
  const int m = static_cast<int>(clones.size());
  if (m < 2) return false;
  Eigen::MatrixXd H_x = Eigen::MatrixXd::Zero(4 * m, 6 * m);
  Eigen::MatrixXd H_f(4 * m, 3);
  Eigen::VectorXd r(4 * m);
  for (int i = 0; i < m; ++i) {
    const CloneState* clone = state.findClone(clones[i]);
    const auto obs = track.observations.find(clones[i]);
    if (clone == nullptr || obs == track.observations.end()) return false;
    StereoJacobians J;
    if (!stereoJacobians(*clone, p_FinG, obs->second.xy0, obs->second.xy1, options.T_C0toC1, &J)) {
      return false;
    }
    if (options.observability_constraint) {
      constrainMeasurementJacobian(*clone, p_FinG, options.g_G, &J);
    }
    H_x.block<4, 6>(4 * i, 6 * i) = J.H_x;
    H_f.middleRows<4>(4 * i) = J.H_f;
    r.segment<4>(4 * i) = J.residual;
  }
  // Left nullspace of H_f: with H_f = Q [R; 0], the last 4m-3 columns of Q span it. Apply Qᵀ by
  // its 3 Householder reflectors (never forming Q).
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(H_f);
  H_x.applyOnTheLeft(qr.householderQ().adjoint());
  r.applyOnTheLeft(qr.householderQ().adjoint());
  const int rows = 4 * m - 3;
  out->id = track.id;
  out->clones = clones;
  out->H_x = H_x.bottomRows(rows);
  out->r = r.tail(rows);
  return true;
}

double mahalanobisDistance(const MsckfState& state, const ProjectedFeature& f, double sigma2) {
  std::vector<StateBlock> blocks;
  for (CloneId id : f.clones) blocks.push_back(StateBlock::clone(id));
  const Eigen::MatrixXd P = state.marginalCovariance(blocks);
  // With P = L Lᵀ, S = (H L)(H L)ᵀ + σ² I: a triangular product and a symmetric rank update cost
  // two thirds of the dense H P Hᵀ (issue 14: this gating was a fifth of the estimator).
  const Eigen::LLT<Eigen::MatrixXd> llt_P(P);
  const Eigen::Index k = f.H_x.rows();
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(k, k);
  if (llt_P.info() == Eigen::Success) {
    Eigen::MatrixXd G(k, P.cols());
    G.noalias() = f.H_x * llt_P.matrixL();
    S.selfadjointView<Eigen::Lower>().rankUpdate(G);
  } else {  // a singular marginal (never seen in practice): the dense product
    S.noalias() = f.H_x * P * f.H_x.transpose();
  }
  S.diagonal().array() += sigma2;
  const Eigen::LLT<Eigen::MatrixXd, Eigen::Lower> llt_S(S);
  if (llt_S.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return f.r.dot(llt_S.solve(f.r));
}

StackedMeasurement stackAndCompress(const std::vector<ProjectedFeature>& features) {
  StackedMeasurement out;
  std::map<CloneId, int> col_of;
  int rows = 0;
  for (const ProjectedFeature& f : features) {
    for (CloneId id : f.clones) col_of[id] = 0;
    rows += static_cast<int>(f.r.size());
  }
  int cols = 0;
  for (auto& [id, col] : col_of) {
    col = cols;
    cols += kCloneErrorDim;
    out.blocks.push_back(StateBlock::clone(id));
  }
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(rows, cols);
  Eigen::VectorXd r(rows);
  int row = 0;
  for (const ProjectedFeature& f : features) {
    const int fr = static_cast<int>(f.r.size());
    for (size_t i = 0; i < f.clones.size(); ++i) {
      H.block(row, col_of[f.clones[i]], fr, kCloneErrorDim) =
          f.H_x.middleCols(kCloneErrorDim * static_cast<int>(i), kCloneErrorDim);
    }
    r.segment(row, fr) = f.r;
    row += fr;
  }
  if (rows <= cols) {
    out.H = std::move(H);
    out.r = std::move(r);
    return out;
  }
  // H = Q [T; 0]: the update with (T, Q1ᵀ r) carries the same information.
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(H);
  r.applyOnTheLeft(qr.householderQ().adjoint());
  out.H = qr.matrixQR().topRows(cols).triangularView<Eigen::Upper>();
  out.r = r.head(cols);
  return out;
}

}  // namespace dsvio::estimator
