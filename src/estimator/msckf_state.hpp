// The stage-2 MSCKF state: IMU mean, the sliding window of left-camera clones, and THE covariance.
// The covariance is private to this class (DESIGN.md §2): propagation hands in Φ and Q_d, updaters
// hand in a small Jacobian over a list of state blocks (OpenVINS' StateHelper idea); no index
// arithmetic exists outside this class.
//
// Covariance layout: [IMU (15) | clone_0 (6) | clone_1 (6) | ...], clones in increasing id order.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/status.hpp"
#include "estimator/msckf_types.hpp"

namespace dsvio::estimator {

// The Jacobian of a new left-camera clone w.r.t. the IMU error state, through the fixed extrinsic:
// δθ_C0 = R_ItoC0 δθ_I,  p̃_C0inG = p̃_IinG - R̂_GtoIᵀ [p_C0inI]× δθ_I.
Eigen::Matrix<double, 6, kImuErrorDim> cloneJacobian(const ImuState& imu,
                                                     const Eigen::Isometry3d& T_C0toI);
// The left-camera pose of an IMU state.
void cameraPoseFromImu(const ImuState& imu, const Eigen::Isometry3d& T_C0toI, QuatJpl* q_GtoC0,
                       Eigen::Vector3d* p_C0inG);

class MsckfState {
 public:
  // Sets the IMU mean and its 15×15 covariance, drops all clones; the null point is the mean.
  Status initialize(const ImuState& imu, const Mat15& P_imu);
  bool initialized() const { return initialized_; }

  const ImuState& imu() const { return imu_; }
  const ImuNullState& imuNull() const { return imu_null_; }
  const std::vector<CloneState>& clones() const { return clones_; }  // increasing id
  const CloneState* findClone(CloneId id) const;
  int dim() const { return static_cast<int>(P_.rows()); }

  // Propagation: the IMU mean becomes new_imu (and the new null point), P_II <- Φ P_II Φᵀ + Q,
  // P_IC <- Φ P_IC.
  void propagate(const ImuState& new_imu, const Mat15& Phi, const Mat15& Q);

  // Appends the current left-camera pose as clone `id` (must exceed every existing id), with
  // covariance [P, P Jᵀ; J P, J P Jᵀ] (J = cloneJacobian over the IMU block).
  Status augmentClone(CloneId id, const Eigen::Isometry3d& T_C0toI);
  // Marginalizes a clone: drops its mean and its rows/columns of P.
  Status removeClone(CloneId id);

  // Covariance of the listed blocks, stacked in the given order.
  Eigen::MatrixXd marginalCovariance(const std::vector<StateBlock>& blocks) const;
  // Covariance of the IMU pose [δθ, p̃_IinG] (6×6) and of the velocity (3×3).
  Mat6 imuPoseCovariance() const;
  Eigen::Matrix3d velocityCovariance() const;
  const Eigen::MatrixXd& covariance() const { return P_; }  // read-only (tests, diagnostics)

  // EKF update with r ≈ H [x̃_b1; x̃_b2; ...] + n, n ~ N(0, R), H over `blocks` (columns in that
  // order). Joseph form P <- (I-KH) P (I-KH)ᵀ + K R Kᵀ, evaluated in O(n² rows) using the sparsity
  // of H; then symmetrized. The correction is applied as δq ⊗ q̂ for orientations, + for vectors.
  // Errors (state unchanged) on size mismatch, unknown blocks, S not PD or non-finite correction.
  Status ekfUpdate(const std::vector<StateBlock>& blocks, const Eigen::MatrixXd& H,
                   const Eigen::VectorXd& r, const Eigen::MatrixXd& R);
  // Same with R = sigma2 · I.
  Status ekfUpdate(const std::vector<StateBlock>& blocks, const Eigen::MatrixXd& H,
                   const Eigen::VectorXd& r, double sigma2);

 private:
  // Offset of a block in P, or -1 when the block does not exist.
  int offsetOf(const StateBlock& block) const;
  Status blockOffsets(const std::vector<StateBlock>& blocks, std::vector<int>* offsets,
                      int* total_dim) const;
  void applyCorrection(const Eigen::VectorXd& dx);

  bool initialized_ = false;
  ImuState imu_;
  ImuNullState imu_null_;
  std::vector<CloneState> clones_;
  Eigen::MatrixXd P_;
};

}  // namespace dsvio::estimator
