// The cameras' own calibration in the MSCKF state: both cameras' intrinsics (as corrections to
// the written lenses) and the stereo extrinsic T_C0toC1 (camera_calib_variables.hpp for the
// conventions). Unlike the time shift and cam0's extrinsics (online_calibration.hpp) they do not
// move the clones; they enter every visual measurement (filter/calib_measurement.hpp).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/status.hpp"
#include "estimator/calib/calib_state.hpp"
#include "estimator/calib/camera_calib_variables.hpp"
#include "estimator/state/msckf_state.hpp"

namespace dsvio::estimator {

class CameraCalibration {
 public:
  // After OnlineCalibration::attach (the clones are functions of the variables added first):
  // adds cam0's and cam1's intrinsic corrections (0 at the start; `distortion` and radtan: 8
  // each, else 4) when `intrinsics`, and the stereo extrinsic at `T_C0toC1` when `stereo`, each
  // with its prior from `config` (diagonal, uncorrelated with the rest).
  Status attach(MsckfState* state, bool intrinsics, bool distortion, bool stereo,
                const Eigen::Isometry3d& T_C0toC1, const CalibConfig& config);
  void detach();

  bool estimatesAny() const { return cam0_ != nullptr || stereo_ != nullptr; }
  const IntrinsicVariable* cam0() const { return cam0_; }
  const IntrinsicVariable* cam1() const { return cam1_; }
  const StereoExtrinsicVariable* stereo() const { return stereo_; }
  // The variables in the measurement's column order: cam0, cam1, stereo (those estimated).
  VariableList variables() const;
  // The prior σ of an intrinsic correction of `dim` entries.
  static Eigen::VectorXd priorSigma(int dim, const CalibConfig& config);

  CameraCalibEstimate estimate(const MsckfState& state, const Eigen::Isometry3d& T_C0toC1_prior,
                               const CalibConfig& config) const;

 private:
  IntrinsicVariable* cam0_ = nullptr;
  IntrinsicVariable* cam1_ = nullptr;
  StereoExtrinsicVariable* stereo_ = nullptr;
};

}  // namespace dsvio::estimator
