// Which online-calibration corrections say the written calibration is off: a correction warns
// when its prior makes it unlikely, outside the prior's 99.7 % range (3σ for one parameter,
// 3.76σ for the norm of a 3-vector with σ per axis: χ² with 3 dof). At 1σ a correct calibration
// warned on a third of its intrinsics and on most stereo extrinsics. `dsvio run` prints the
// warnings and writes them to the JSON.
#pragma once

#include <string>
#include <vector>

#include "camera/rig_calibration.hpp"
#include "estimator/calib/calib_state.hpp"

namespace dsvio::pipeline {

inline constexpr double kCalibWarnSigmas = 3.0;
inline constexpr double kCalibWarnSigmas3d = 3.76;

// Name of the i-th intrinsic parameter of the estimate: fx fy cx cy k1 k2 p1 p2.
const char* intrinsicName(int i);

// How far the estimated stereo extrinsic moved from the written one.
struct StereoChange {
  double rotation_deg = 0.0;
  double translation_m = 0.0;
};
StereoChange stereoChange(const StereoRigCalibration& prior_rig,
                          const estimator::CameraCalibEstimate& e);

// One line per part of the cameras' calibration (intrinsics, stereo rotation, stereo translation)
// corrected beyond its prior's range, against the written rig `prior_rig`.
std::vector<std::string> cameraCalibrationWarnings(const StereoRigCalibration& prior_rig,
                                                   const estimator::CameraCalibEstimate& e);

}  // namespace dsvio::pipeline
