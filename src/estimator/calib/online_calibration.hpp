// The online-calibration states in the MSCKF state: puts the estimated parts (time shift, cam0
// extrinsics) into the state with their prior, creates clones through them (calib_jacobians.hpp),
// drops the time shift when it is not believed, and reads the current estimate back.
#pragma once

#include <Eigen/Core>

#include "core/status.hpp"
#include "estimator/calib/calib_state.hpp"
#include "estimator/calib/calib_variables.hpp"
#include "estimator/state/msckf_state.hpp"

namespace dsvio::estimator {

class OnlineCalibration {
 public:
  // Right after state->initialize: `mean` is the calibration clones are created through (also
  // where nothing is estimated); the estimated parts enter with their prior covariance over
  // [δt | δθ_ext, p̃_C0inI] (1, 6 or 7 square; uncorrelated with the IMU). With
  // rebase_clone_nulls, each extrinsic correction carries the clones' null points along
  // (calib_jacobians.hpp).
  Status attach(MsckfState* state, const CalibState& mean, bool estimate_time,
                bool estimate_extrinsics, const Eigen::MatrixXd& P_calib, bool rebase_clone_nulls);
  // Forgets the states (after the state was initialized or cleared again).
  void detach();

  bool estimatesTime() const { return time_ != nullptr; }
  bool estimatesExtrinsics() const { return extrinsic_ != nullptr; }
  bool estimatesAny() const { return estimatesTime() || estimatesExtrinsics(); }
  // The current calibration: the estimates where estimated, the mean attached elsewhere.
  CalibState mean() const;
  const StateVariable* timeVariable() const { return time_; }
  const StateVariable* extrinsicVariable() const { return extrinsic_; }

  // Appends the current left-camera pose as clone `id`, J over [IMU | δt | extrinsics] as
  // estimated. w_IinI: the body rate at the clone (ω_m - b̂_g).
  Status augmentClone(MsckfState* state, CloneId id, const Eigen::Vector3d& w_IinI) const;
  // Marginalizes the time-shift state; its correction goes back to 0 (the prior).
  Status dropTimeShift(MsckfState* state);

 private:
  CalibState fixed_;
  TimeShiftVariable* time_ = nullptr;
  ExtrinsicVariable* extrinsic_ = nullptr;
};

}  // namespace dsvio::estimator
