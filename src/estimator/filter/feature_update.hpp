// From feature tracks to one EKF update: per feature, stack its stereo residuals and Jacobians over
// the clones that observed it, project onto the left nullspace of H_f (Householder QR of H_f; the
// feature position drops out), gate by the Mahalanobis distance at the χ² quantile with
// dof = rows after projection (its H P Hᵀ from the system before the projection:
// innovation_covariance.hpp); then stack all accepted features and, when the rows exceed the
// columns, compress them to the information a QR of the stack keeps (Mourikis & Roumeliotis 2007).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "estimator/filter/calib_measurement.hpp"
#include "estimator/filter/feature_map.hpp"
#include "estimator/filter/innovation_covariance.hpp"
#include "estimator/state/msckf_state.hpp"

namespace dsvio::estimator {

struct ProjectedFeature {
  FeatureId id = 0;
  std::vector<CloneId> clones;  // column blocks of H_x (6 each), in this order
  Eigen::MatrixXd H_x;          // (4M - 3) × 6M
  Eigen::VectorXd r;            // 4M - 3
  // With camera calibration states: their columns (rows × calib.cols()) and variables; else empty.
  Eigen::MatrixXd H_c;
  VariableList calib_vars;
  UnprojectedFeature unprojected;  // the same rows before the projection, for the gate
  // The 3 rows the projection drops (the feature's: Q1ᵀ of the system), over the columns of
  // [H_x H_c]: the projected rows' Hᵀ H is the unprojected system's less theirs (Q orthogonal).
  Eigen::MatrixXd removed;  // 3 × (6M + calib columns)
};

struct FeatureJacobianOptions {
  Eigen::Isometry3d T_C0toC1 = Eigen::Isometry3d::Identity();
  bool observability_constraint = true;
  Eigen::Vector3d g_G = Eigen::Vector3d(0, 0, -9.81);
  // The cameras' calibration states (calib_measurement.hpp; T_C0toC1 above is their stereo
  // estimate then); nullptr: the calibration is fixed and the model is as before.
  const MeasurementCalib* calib = nullptr;
};

// The track's stacked stereo system over `clones` at p_FinG (OC-modified when options say so),
// rotated by Qᵀ of H_f = Q [R_f; 0]: its first 3 rows hold the feature (R_f, upper triangular),
// the other 4M - 3 do not (the left nullspace projection). False as projectFeature.
struct FeatureSystem {
  std::vector<CloneId> clones;  // column blocks of H_x (6 each), in this order
  Eigen::MatrixXd H_x;          // 4M × 6M
  Eigen::VectorXd r;            // 4M
  Eigen::Matrix3d R_f = Eigen::Matrix3d::Zero();
  Eigen::MatrixXd H_c;             // 4M × calib.cols() with calibration states, else empty
  UnprojectedFeature unprojected;  // the system before the rotation and the QR of H_f
};
bool featureSystem(const MsckfState& state, const FeatureTrack& track,
                   const std::vector<CloneId>& clones, const Eigen::Vector3d& p_FinG,
                   const FeatureJacobianOptions& options, FeatureSystem* out);

// The feature's rows after the projection (the last 4M - 3 of sys) and what it removed; moves
// sys.unprojected.
void splitProjection(FeatureId id, const FeatureJacobianOptions& options, FeatureSystem& sys,
                     ProjectedFeature* out);

// Uses the track's observations in `clones` (all must be in the state and in the track) at the
// feature position p_FinG. False when a point is behind a camera or fewer than 2 clones remain.
bool projectFeature(const MsckfState& state, const FeatureTrack& track,
                    const std::vector<CloneId>& clones, const Eigen::Vector3d& p_FinG,
                    const FeatureJacobianOptions& options, ProjectedFeature* out);

// rᵀ (HPHt + σ² I)⁻¹ r.
double mahalanobisDistance(const Eigen::MatrixXd& HPHt, const Eigen::VectorXd& r, double sigma2);

struct StackedMeasurement {
  std::vector<CloneId> clones;  // column blocks of H (6 each), increasing id
  VariableList calib_vars;      // the calibration states' columns, after the clones'
  Eigen::MatrixXd H;
  Eigen::VectorXd r;
};

// All features in one system over the union of their clones (then the calibration states). With
// more rows than columns, compressed to a square upper-triangular H' and r' with H'ᵀ H' = Hᵀ H and
// H'ᵀ r' = Hᵀ r (the R and Q1ᵀ r of a QR of the stack; zero rows where it has no information), so
// noise σ² I before is σ² I after. The features are projectFeature's or splitProjection's (their
// rows before the projection and the removed rows are read).
StackedMeasurement stackAndCompress(const std::vector<ProjectedFeature>& features);

}  // namespace dsvio::estimator
