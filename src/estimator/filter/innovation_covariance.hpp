// The per-feature χ² gate's innovation covariance without image noise, S₀ = H P Hᵀ over the rows
// left after the left-nullspace projection (feature_update.hpp), computed from the feature's
// Jacobian BEFORE the projection. There each observation's rows are nonzero only in its own
// clone's 6 columns and in the calibration columns, so A = H_full P H_fullᵀ is built block by
// block; with H_f = Q [R_f; 0], S₀ is the bottom-right block of Qᵀ A Q, applied by the 3
// Householder reflectors from both sides. The same matrix as the dense product with the projected
// (dense) H up to rounding, at a few times fewer flops.
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>
#include <vector>

#include "estimator/state/msckf_state.hpp"

namespace dsvio::estimator {

// A feature's stacked system before the projection, in block form (featureSystem fills it).
struct UnprojectedFeature {
  std::vector<int> obs_rows;  // per clone, in the feature's clone order: 4 stereo, 2 mono
  // All rows × 6: each observation's rows in its own clone's columns (the rest of its row is 0).
  Eigen::Matrix<double, Eigen::Dynamic, 6> H_clone;
  Eigen::MatrixXd H_c;                        // all rows × calibration columns, or empty
  Eigen::HouseholderQR<Eigen::MatrixXd> H_f;  // H_f = Q [R_f; 0]
};

// S₀ ((rows - 3) square) over `clones` (column blocks in this order) and then calib_vars (the
// columns of f.H_c; empty without calibration states).
Eigen::MatrixXd innovationCovarianceWithoutNoise(const MsckfState& state,
                                                 const std::vector<CloneId>& clones,
                                                 const VariableList& calib_vars,
                                                 const UnprojectedFeature& f);

}  // namespace dsvio::estimator
