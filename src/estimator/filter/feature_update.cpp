#include "estimator/filter/feature_update.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "estimator/filter/mono_measurement.hpp"
#include "estimator/filter/stereo_measurement.hpp"

namespace dsvio::estimator {

bool featureSystem(const MsckfState& state, const FeatureTrack& track,
                   const std::vector<CloneId>& clones, const Eigen::Vector3d& p_FinG,
                   const FeatureJacobianOptions& options, FeatureSystem* out) {
  const int m = static_cast<int>(clones.size());
  if (m < 2) return false;
  // 4 rows per stereo observation, 2 per monocular (cam0-only) one.
  UnprojectedFeature u;
  u.obs_rows.resize(m);
  int rows = 0;
  for (int i = 0; i < m; ++i) {
    const auto obs = track.observations.find(clones[i]);
    if (obs == track.observations.end()) return false;
    u.obs_rows[i] = obs->second.has_ray1 ? 4 : 2;
    rows += u.obs_rows[i];
  }
  u.H_clone.resize(rows, kCloneErrorDim);
  Eigen::MatrixXd H_f(rows, 3);
  Eigen::VectorXd r(rows);
  const MeasurementCalib* calib = options.calib;
  Eigen::MatrixXd H_c;
  if (calib != nullptr) H_c.setZero(rows, calib->cols());
  int row = 0;
  for (int i = 0; i < m; ++i) {
    const CloneState* clone = state.findClone(clones[i]);
    const StereoObservation& obs = track.observations.find(clones[i])->second;
    if (clone == nullptr) return false;
    // With calibration states the prediction is π(p) + A δk: the residual of the observation
    // less A δk (calib_measurement.hpp).
    Eigen::Vector3d ray0 = obs.ray0, ray1 = obs.ray1;
    if (calib != nullptr) {
      const Eigen::Vector3d p_C0 = jplToRot(clone->q_GtoC0) * (p_FinG - clone->p_C0inG);
      const CalibRows c = calibRows(*calib, p_C0, obs.ray0, obs.ray1, obs.has_ray1);
      H_c.middleRows(row, c.H_c.rows()) = c.H_c;
      // The shift is on the plane (z = 1) and zero for rays off it.
      ray0.head<2>() -= c.shift.head<2>();
      ray1.head<2>() -= c.shift.tail<2>();
    }
    if (!obs.has_ray1) {
      MonoJacobians J;
      if (!monoJacobians(*clone, p_FinG, ray0, &J)) return false;
      if (options.observability_constraint) {
        constrainMonoJacobian(*clone, p_FinG, options.g_G, &J);
      }
      u.H_clone.middleRows<2>(row) = J.H_x;
      H_f.middleRows<2>(row) = J.H_f;
      r.segment<2>(row) = J.residual;
      row += 2;
      continue;
    }
    StereoJacobians J;
    if (!stereoJacobians(*clone, p_FinG, ray0, ray1, options.T_C0toC1, &J)) {
      return false;
    }
    if (options.observability_constraint) {
      constrainMeasurementJacobian(*clone, p_FinG, options.g_G, &J);
    }
    u.H_clone.middleRows<4>(row) = J.H_x;
    H_f.middleRows<4>(row) = J.H_f;
    r.segment<4>(row) = J.residual;
    row += 4;
  }
  Eigen::MatrixXd H_x = Eigen::MatrixXd::Zero(rows, 6 * m);
  for (int i = 0, a = 0; i < m; a += u.obs_rows[i], ++i) {
    H_x.block(a, 6 * i, u.obs_rows[i], 6) = u.H_clone.middleRows(a, u.obs_rows[i]);
  }
  u.H_c = H_c;
  // With H_f = Q [R; 0], the last rows-3 columns of Q span its left nullspace. Apply Qᵀ by its 3
  // Householder reflectors (never forming Q).
  u.H_f.compute(H_f);
  const auto Qt = u.H_f.householderQ().adjoint();
  H_x.applyOnTheLeft(Qt);
  r.applyOnTheLeft(Qt);
  if (calib != nullptr) H_c.applyOnTheLeft(Qt);
  out->clones = clones;
  out->H_x = std::move(H_x);
  out->r = std::move(r);
  out->H_c = std::move(H_c);
  out->R_f = u.H_f.matrixQR().topRows<3>().triangularView<Eigen::Upper>();
  out->unprojected = std::move(u);
  return true;
}

bool projectFeature(const MsckfState& state, const FeatureTrack& track,
                    const std::vector<CloneId>& clones, const Eigen::Vector3d& p_FinG,
                    const FeatureJacobianOptions& options, ProjectedFeature* out) {
  FeatureSystem sys;
  if (!featureSystem(state, track, clones, p_FinG, options, &sys)) return false;
  const int rows = static_cast<int>(sys.r.size()) - 3;
  out->id = track.id;
  out->clones = std::move(sys.clones);
  out->H_x = sys.H_x.bottomRows(rows);
  out->r = sys.r.tail(rows);
  if (options.calib != nullptr) {
    out->H_c = sys.H_c.bottomRows(rows);
    out->calib_vars = options.calib->vars;
  }
  out->unprojected = std::move(sys.unprojected);
  return true;
}

double mahalanobisDistance(const Eigen::MatrixXd& HPHt, const Eigen::VectorXd& r, double sigma2) {
  Eigen::MatrixXd S = HPHt;
  S.diagonal().array() += sigma2;
  // S is positive definite (σ² on the diagonal): |L⁻¹ r|² by Cholesky, blocked and unpivoted, is
  // cheaper than LDLᵀ; LDLᵀ only if rounding made S fail it.
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) return r.dot(S.ldlt().solve(r));
  return llt.matrixL().solve(r).squaredNorm();
}

namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Folds one feature's rows (its columns scattered into `Hf`, which spans the global columns
// first_col.. onwards) into the upper-triangular R and its right-hand side z by Householder
// reflections, one per column from first_col on: [R; Hf] = Q [R'; 0], z' the matching part of
// Qᵀ [z; rf]. Only the feature's rows and R's rows from first_col on are touched, so a feature
// costs rows × (columns it spans)², not the whole stack's rows × all columns² of a dense QR.
// Row-major, so that each reflection is a few long row operations rather than a dot product
// per column over the feature's few rows.
void foldRows(RowMatrix& Hf, Eigen::VectorXd& rf, int first_col, RowMatrix& R, Eigen::VectorXd& z) {
  const int cols = static_cast<int>(R.cols());
  Eigen::RowVectorXd w;
  for (int j = first_col; j < cols; ++j) {
    const int c = j - first_col;  // column of Hf
    const int rest = cols - j - 1;
    const double x0 = R(j, j);
    const double tail2 = Hf.col(c).squaredNorm();
    if (tail2 == 0.0) continue;
    const double beta = x0 >= 0.0 ? -std::sqrt(x0 * x0 + tail2) : std::sqrt(x0 * x0 + tail2);
    const double tau = (beta - x0) / beta;
    Hf.col(c) /= (x0 - beta);  // the reflector's essential part v (its first entry is 1)
    R(j, j) = beta;
    if (rest > 0) {
      w.noalias() = Hf.col(c).transpose() * Hf.rightCols(rest);
      w = tau * (w + R.row(j).tail(rest));
      R.row(j).tail(rest) -= w;
      Hf.rightCols(rest).noalias() -= Hf.col(c) * w;
    }
    const double wz = tau * (z(j) + Hf.col(c).dot(rf));
    z(j) -= wz;
    rf -= wz * Hf.col(c);
  }
}

}  // namespace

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
    out.clones.push_back(id);
  }
  // The calibration states' columns (the same for every feature) after the clones'.
  const int clone_cols = cols;
  const int calib_cols = features.empty() ? 0 : static_cast<int>(features.front().H_c.cols());
  if (calib_cols > 0) out.calib_vars = features.front().calib_vars;
  cols += calib_cols;
  if (rows <= cols) {  // nothing to compress: the rows as they are
    out.H = Eigen::MatrixXd::Zero(rows, cols);
    out.r.resize(rows);
    int row = 0;
    for (const ProjectedFeature& f : features) {
      const int fr = static_cast<int>(f.r.size());
      for (size_t i = 0; i < f.clones.size(); ++i) {
        out.H.block(row, col_of[f.clones[i]], fr, kCloneErrorDim) =
            f.H_x.middleCols(kCloneErrorDim * static_cast<int>(i), kCloneErrorDim);
      }
      if (calib_cols > 0) out.H.block(row, clone_cols, fr, calib_cols) = f.H_c;
      out.r.segment(row, fr) = f.r;
      row += fr;
    }
    return out;
  }
  // H = Q [R; 0]: the update with (R, Q1ᵀ r) carries the same information. Built feature by
  // feature (each spans a few clones; a dense QR of the whole stack made the heavy frames').
  RowMatrix R = RowMatrix::Zero(cols, cols);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(cols);
  RowMatrix Hf;
  Eigen::VectorXd rf;
  for (const ProjectedFeature& f : features) {
    int first = cols;
    for (CloneId id : f.clones) first = std::min(first, col_of[id]);
    const int fr = static_cast<int>(f.r.size());
    Hf.setZero(fr, cols - first);
    for (size_t i = 0; i < f.clones.size(); ++i) {
      Hf.middleCols(col_of[f.clones[i]] - first, kCloneErrorDim) =
          f.H_x.middleCols(kCloneErrorDim * static_cast<int>(i), kCloneErrorDim);
    }
    if (calib_cols > 0) Hf.rightCols(calib_cols) = f.H_c;
    rf = f.r;
    foldRows(Hf, rf, first, R, z);
  }
  out.H = R;
  out.r = z;
  return out;
}

}  // namespace dsvio::estimator
