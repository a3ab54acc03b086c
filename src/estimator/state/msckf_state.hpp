// The stage-2 MSCKF state: the IMU, the sliding window of left-camera clones, the variables other
// modules add (calibration, landmarks, ...), and their one covariance (state_covariance.hpp).
// Propagation hands in Φ and Q_d for the IMU; updaters hand in a small Jacobian over a list of
// variables. This class owns every variable; the module that added one keeps a typed pointer to
// it, valid until it is removed or the state is initialized or cleared again (and across moves:
// every variable lives on the heap).
//
// Order in the covariance: [IMU (15) | added variables, in the order added | clone_0 (6) | ...],
// clones by increasing id. Clones stay last so that augmentation appends.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <vector>

#include "core/status.hpp"
#include "estimator/state/clone_variable.hpp"
#include "estimator/state/imu_variable.hpp"
#include "estimator/state/msckf_types.hpp"
#include "estimator/state/state_covariance.hpp"
#include "estimator/state/value_list.hpp"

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
  // Runs after every update that corrected the state (e.g. a variable whose correction moves the
  // clones' first estimates).
  using AfterCorrection = std::function<void(MsckfState& state)>;

  MsckfState() = default;
  // Modules point at the variables: moved, never copied.
  MsckfState(const MsckfState&) = delete;
  MsckfState& operator=(const MsckfState&) = delete;
  MsckfState(MsckfState&&) = default;
  MsckfState& operator=(MsckfState&&) = default;

  // Sets the IMU mean and its 15×15 covariance and drops every other variable; the null point is
  // the mean.
  Status initialize(const ImuState& imu, const Mat15& P_imu);
  // Back to uninitialized, no variables.
  void clear();
  bool initialized() const { return initialized_; }

  const ImuState& imu() const { return imu_->value; }
  const StateVariable* imuVariable() const { return imu_.get(); }
  const ImuNullState& imuNull() const { return imu_null_; }
  const ValueList<CloneState>& clones() const { return clone_values_; }  // increasing id
  const CloneState* findClone(CloneId id) const;
  const StateVariable* cloneVariable(CloneId id) const;  // nullptr when not in the window
  VariableList cloneVariables(const std::vector<CloneId>& ids) const;
  int dim() const { return cov_.dim(); }

  // Propagation: the IMU mean becomes new_imu (and the new null point), P_II <- Φ P_II Φᵀ + Q,
  // P_Ix <- Φ P_Ix.
  void propagate(const ImuState& new_imu, const Mat15& Phi, const Mat15& Q);

  // Adds a variable after the IMU and the variables added before it (before the clones), with
  // its covariance with the current state `cross` (dim × dim(), in the current order) and its own
  // `self`, and what to do after each correction (optional). Returns the variable, owned here.
  template <class T>
  Expected<T*> add(std::unique_ptr<T> variable, const Eigen::MatrixXd& cross,
                   const Eigen::MatrixXd& self, AfterCorrection after_correction = {});
  // Marginalizes an added variable (not the IMU, not a clone: removeClone).
  Status remove(const StateVariable* variable);
  int addedCount() const { return static_cast<int>(added_.size()); }

  // Appends the current left-camera pose as clone `id` (must exceed every existing id), with
  // covariance [P, P Jᵀ; J P, J P Jᵀ]. J is over `from`: the IMU followed by the first variables
  // added (those a clone is a function of, e.g. the calibration), in state order.
  Status augmentClone(CloneId id, const Eigen::Isometry3d& T_C0toI, const VariableList& from,
                      const Eigen::MatrixXd& J);
  // Through a fixed extrinsic: J = cloneJacobian over the IMU.
  Status augmentClone(CloneId id, const Eigen::Isometry3d& T_C0toI);
  // Marginalizes a clone: drops its mean and its rows/columns of P.
  Status removeClone(CloneId id);
  // Moves every clone's OC-EKF null point (a calibration that moves the cameras on the IMU).
  void moveCloneNulls(
      const std::function<void(QuatJpl* q_GtoC0_null, Eigen::Vector3d* p_C0inG_null)>& move);

  // Covariance of the listed variables, stacked in the given order.
  Eigen::MatrixXd marginalCovariance(const VariableList& vars) const { return cov_.marginal(vars); }
  // P[:, vars] (dim() × their summed dimension), stacked in the given order.
  Eigen::MatrixXd covarianceColumns(const VariableList& vars) const;
  // Covariance of the IMU pose [δθ, p̃_IinG] (6×6) and of the velocity (3×3).
  Mat6 imuPoseCovariance() const;
  Eigen::Matrix3d velocityCovariance() const;
  const Eigen::MatrixXd& covariance() const { return cov_.matrix(); }  // tests, diagnostics
  // Whether every variable's mean is finite.
  bool finite() const;

  // EKF updates over `vars` (StateCovariance::update): general R, or R = sigma2 · I.
  Status ekfUpdate(const VariableList& vars, const Eigen::MatrixXd& H, const Eigen::VectorXd& r,
                   const Eigen::MatrixXd& R);
  Status ekfUpdate(const VariableList& vars, const Eigen::MatrixXd& H, const Eigen::VectorXd& r,
                   double sigma2);

 private:
  struct Added {
    std::unique_ptr<StateVariable> variable;
    AfterCorrection after_correction;
  };
  void listClones();
  void afterCorrection();

  bool initialized_ = false;
  std::unique_ptr<ImuVariable> imu_ = std::make_unique<ImuVariable>();
  ImuNullState imu_null_;
  std::vector<Added> added_;
  std::vector<std::unique_ptr<CloneVariable>> clones_;
  ValueList<CloneState> clone_values_;
  StateCovariance cov_;
};

template <class T>
Expected<T*> MsckfState::add(std::unique_ptr<T> variable, const Eigen::MatrixXd& cross,
                             const Eigen::MatrixXd& self, AfterCorrection after_correction) {
  if (!initialized_) return makeError("estimator/msckf_state", "add: state not initialized");
  if (!variable->finite() || !cross.allFinite() || !self.allFinite()) {
    return makeError("estimator/msckf_state", "add: non-finite mean or covariance");
  }
  T* raw = variable.get();
  DSVIO_RETURN_IF_ERROR(cov_.insert(raw, 1 + added_.size(), cross, self));
  added_.push_back({std::move(variable), std::move(after_correction)});
  return raw;
}

}  // namespace dsvio::estimator
