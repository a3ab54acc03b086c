// The stage-2 MSCKF state: IMU mean, the sliding window of left-camera clones, and THE covariance.
// The covariance is private to this class (DESIGN.md §2): propagation hands in Φ and Q_d, updaters
// hand in a small Jacobian over a list of state blocks (OpenVINS' StateHelper idea); no index
// arithmetic exists outside this class.
//
// Covariance layout: [IMU (15) | calibration (0, 1, 6 or 7; calib_state.hpp) | landmarks (3 each,
// in the order added; landmark_state.hpp) | clone_0 (6) | clone_1 (6) | ...], clones in increasing
// id order. Clones stay last so that augmentation appends (bit-identical without landmarks).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/status.hpp"
#include "estimator/state/calib_state.hpp"
#include "estimator/state/landmark_state.hpp"
#include "estimator/state/msckf_types.hpp"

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
  // Sets the IMU mean and its 15×15 covariance, drops all clones and calibration states; the null
  // point is the mean.
  Status initialize(const ImuState& imu, const Mat15& P_imu);
  // Online calibration (right after initialize, before any clone): the calibration mean (the
  // extrinsic used by augmentClone(id, w) even when not estimated) and, for the estimated parts,
  // their prior covariance over [δt | δθ_ext, p̃_C0inI] (1, 6 or 7 square; uncorrelated with the
  // IMU).
  Status setCalibration(const CalibState& mean, bool estimate_time, bool estimate_extrinsics,
                        const Eigen::MatrixXd& P_calib);
  // Whether clone null points follow the extrinsic estimate (rebaseCloneNulls; default on).
  void setRebaseCloneNulls(bool on) { rebase_clone_nulls_ = on; }
  // Marginalizes the time-shift state and sets its correction back to 0 (the prior).
  void dropTimeShift();
  const CalibState& calib() const { return calib_; }
  bool estimatesTime() const { return calib_time_; }
  bool estimatesExtrinsics() const { return calib_extrinsics_; }
  int calibDim() const {
    return (calib_time_ ? kCalibTimeDim : 0) + (calib_extrinsics_ ? kCalibExtrinsicDim : 0);
  }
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
  // covariance [P, P Jᵀ; J P, J P Jᵀ] (J = cloneJacobian over the IMU block). Without calibration
  // states only (an error otherwise).
  Status augmentClone(CloneId id, const Eigen::Isometry3d& T_C0toI);
  // Same through the calibration mean; J also has the time and extrinsic columns of the estimated
  // calibration states (calib_jacobians.hpp). w_IinI: body rate at the clone (ω_m - b̂_g).
  Status augmentClone(CloneId id, const Eigen::Vector3d& w_IinI);
  // Marginalizes a clone: drops its mean and its rows/columns of P.
  Status removeClone(CloneId id);

  // SLAM landmarks (msckf_state_landmarks.cpp). Adds a landmark from the invertible part of a
  // linearized measurement r = H_x x̃_B + H_f p̃_F + n, n ~ N(0, σ² I) (H_f 3×3 invertible, H_x over
  // `blocks`): p_F ← p̂_F + H_f⁻¹ r, P_FF = H_f⁻¹ (H_x P_BB H_xᵀ + σ² I) H_f⁻ᵀ,
  // P_Fx = -H_f⁻¹ H_x P_Bx (the delayed initialization: the rest of the rows go to an update).
  Status addLandmark(const LandmarkState& landmark, const std::vector<StateBlock>& blocks,
                     const Eigen::MatrixXd& H_x, const Eigen::Matrix3d& H_f,
                     const Eigen::Vector3d& r, double sigma2);
  // Marginalizes a landmark.
  Status removeLandmark(LandmarkId id);
  const std::vector<LandmarkState>& landmarks() const { return landmarks_; }
  const LandmarkState* findLandmark(LandmarkId id) const;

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
  // Same with R = sigma2 · I, as P - K S Kᵀ (equal to the Joseph form for the optimal gain; a
  // third of its products; ekf_update_isotropic.cpp).
  Status ekfUpdate(const std::vector<StateBlock>& blocks, const Eigen::MatrixXd& H,
                   const Eigen::VectorXd& r, double sigma2);

 private:
  // Offset of a block in P, or -1 when the block does not exist.
  int offsetOf(const StateBlock& block) const;
  Status blockOffsets(const std::vector<StateBlock>& blocks, std::vector<int>* offsets,
                      int* total_dim) const;
  void applyCorrection(const Eigen::VectorXd& dx);
  int landmarkOffset0() const { return kImuErrorDim + calibDim(); }
  int cloneOffset0() const {
    return landmarkOffset0() + kLandmarkErrorDim * static_cast<int>(landmarks_.size());
  }
  // J over the first landmarkOffset0() columns (IMU and calibration).
  Status augmentWith(CloneId id, const Eigen::Isometry3d& T_C0toI, const Eigen::MatrixXd& J);

  bool initialized_ = false;
  ImuState imu_;
  ImuNullState imu_null_;
  std::vector<CloneState> clones_;
  std::vector<LandmarkState> landmarks_;
  CalibState calib_;
  bool calib_time_ = false, calib_extrinsics_ = false;
  bool rebase_clone_nulls_ = true;  // calib_jacobians.hpp
  Eigen::MatrixXd P_;
};

}  // namespace dsvio::estimator
