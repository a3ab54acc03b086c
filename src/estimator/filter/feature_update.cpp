#include "estimator/filter/feature_update.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cassert>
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

void splitProjection(FeatureId id, const FeatureJacobianOptions& options, FeatureSystem& sys,
                     ProjectedFeature* out) {
  const int rows = static_cast<int>(sys.r.size()) - 3;
  const int clone_cols = static_cast<int>(sys.H_x.cols());
  const int calib_cols = options.calib != nullptr ? static_cast<int>(sys.H_c.cols()) : 0;
  out->id = id;
  out->clones = sys.clones;
  out->H_x = sys.H_x.bottomRows(rows);
  out->r = sys.r.tail(rows);
  out->removed.resize(3, clone_cols + calib_cols);
  out->removed.leftCols(clone_cols) = sys.H_x.topRows<3>();
  if (options.calib != nullptr) {
    out->H_c = sys.H_c.bottomRows(rows);
    out->calib_vars = options.calib->vars;
    out->removed.rightCols(calib_cols) = sys.H_c.topRows<3>();
  } else {
    out->H_c.resize(0, 0);
    out->calib_vars.clear();
  }
  out->unprojected = std::move(sys.unprojected);
}

bool projectFeature(const MsckfState& state, const FeatureTrack& track,
                    const std::vector<CloneId>& clones, const Eigen::Vector3d& p_FinG,
                    const FeatureJacobianOptions& options, ProjectedFeature* out) {
  FeatureSystem sys;
  if (!featureSystem(state, track, clones, p_FinG, options, &sys)) return false;
  splitProjection(track.id, options, sys, out);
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

// A pivot of the normal equations at or below this fraction of its column's own HᵀH entry carries
// no information above rounding: the stack's exact nullspace (a common translation of all clones,
// and yaw with the observability constraint) leaves such pivots, of either sign.
constexpr double kRankTolerance = 1e-10;

// Adds one feature's Hᵀ H and Hᵀ r (its projected rows) to the stack's upper triangle G and g.
// Its columns are its clones' blocks (6 each, at `col` in the stack) then the calibration's (at
// the end, in order). Hᵀ H is the unprojected system's, whose rows each touch one clone's block
// and the calibration's, less that of the 3 rows the projection removed: a few times fewer
// products than Hᵀ H of the projected rows, which are dense over all the feature's columns.
void addNormalEquations(const ProjectedFeature& f, const std::vector<int>& col, int calib_col,
                        Eigen::MatrixXd& Gf, Eigen::MatrixXd& G, Eigen::VectorXd& g) {
  const UnprojectedFeature& u = f.unprojected;
  const int blocks = static_cast<int>(f.clones.size());
  const int clone_cols = kCloneErrorDim * blocks;
  const int calib_cols = static_cast<int>(f.H_c.cols());
  assert(f.removed.rows() == 3 && f.removed.cols() == clone_cols + calib_cols &&
         u.H_clone.rows() == f.r.size() + 3 && "a feature from projectFeature / splitProjection");
  Gf.noalias() = -f.removed.transpose() * f.removed;
  for (int i = 0, row = 0; i < blocks; row += u.obs_rows[i], ++i) {
    const auto H_i = u.H_clone.middleRows(row, u.obs_rows[i]);
    Gf.block<kCloneErrorDim, kCloneErrorDim>(kCloneErrorDim * i, kCloneErrorDim * i).noalias() +=
        H_i.transpose() * H_i;
    if (calib_cols > 0) {
      Gf.block(kCloneErrorDim * i, clone_cols, kCloneErrorDim, calib_cols).noalias() +=
          H_i.transpose() * u.H_c.middleRows(row, u.obs_rows[i]);
    }
  }
  Eigen::VectorXd gf(clone_cols + calib_cols);
  gf.head(clone_cols).noalias() = f.H_x.transpose() * f.r;
  if (calib_cols > 0) {
    Gf.bottomRightCorner(calib_cols, calib_cols).noalias() += u.H_c.transpose() * u.H_c;
    gf.tail(calib_cols).noalias() = f.H_c.transpose() * f.r;
  }
  const auto global = [&](int b) { return b < blocks ? col[b] : calib_col; };
  const auto width = [&](int b) { return b < blocks ? kCloneErrorDim : calib_cols; };
  const int all = calib_cols > 0 ? blocks + 1 : blocks;
  for (int a = 0; a < all; ++a) {
    const int la = kCloneErrorDim * a;
    g.segment(global(a), width(a)) += gf.segment(la, width(a));
    G.block(global(a), global(a), width(a), width(a)) += Gf.block(la, la, width(a), width(a));
    for (int b = a + 1; b < all; ++b) {
      const int lb = kCloneErrorDim * b;
      if (global(a) < global(b)) {
        G.block(global(a), global(b), width(a), width(b)) += Gf.block(la, lb, width(a), width(b));
      } else {
        G.block(global(b), global(a), width(b), width(a)) +=
            Gf.block(la, lb, width(a), width(b)).transpose();
      }
    }
  }
}

// Upper-triangular R with Rᵀ R = G (G's upper triangle is read) and z with Rᵀ z = g, row by row;
// a pivot without information (kRankTolerance) leaves its row of R and its z zero, as a QR of the
// stack leaves a zero row there, so a rank-deficient stack gains no information from rounding.
void choleskyOfNormalEquations(const Eigen::MatrixXd& G, const Eigen::VectorXd& g, RowMatrix& R,
                               Eigen::VectorXd& z) {
  const int n = static_cast<int>(G.cols());
  R.setZero(n, n);
  z.setZero(n);
  for (int k = 0; k < n; ++k) {
    const double pivot = G(k, k) - R.col(k).head(k).squaredNorm();
    if (!(pivot > kRankTolerance * G(k, k))) continue;
    const double rkk = std::sqrt(pivot);
    R(k, k) = rkk;
    z(k) = (g(k) - R.col(k).head(k).dot(z.head(k))) / rkk;
    const int rest = n - k - 1;
    if (rest == 0) continue;
    R.row(k).tail(rest) = G.row(k).tail(rest);
    R.row(k).tail(rest).noalias() -= R.col(k).head(k).transpose() * R.topRightCorner(k, rest);
    R.row(k).tail(rest) /= rkk;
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
  // H = Q [R; 0] carries the information of (R, Q1ᵀ r): R is the Cholesky factor of Hᵀ H and
  // Q1ᵀ r solves Rᵀ z = Hᵀ r. Built from the normal equations feature by feature, each touching its
  // own clones' and the calibration's blocks; a QR of the stack (even folded feature by feature)
  // spans every column after a feature's first.
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(cols, cols);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(cols);
  Eigen::MatrixXd Gf;
  std::vector<int> col;
  for (const ProjectedFeature& f : features) {
    col.clear();
    for (CloneId id : f.clones) col.push_back(col_of[id]);
    addNormalEquations(f, col, clone_cols, Gf, G, g);
  }
  RowMatrix R;
  Eigen::VectorXd z;
  choleskyOfNormalEquations(G, g, R, z);
  out.H = R;
  out.r = z;
  return out;
}

}  // namespace dsvio::estimator
