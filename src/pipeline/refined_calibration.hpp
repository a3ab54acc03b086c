// The rig calibration refined by the filter's online calibration (estimator/calib_state.hpp): the
// cam0 extrinsic and the camera-IMU time shift replaced by the estimates, both cameras'
// intrinsics corrected where estimated, cam1 placed by the estimated stereo extrinsic (or moved
// rigidly with cam0 when it is not estimated), IMU noise unchanged. Written as a Kalibr camchain
// by `dsvio run --write-calib` (io::writeKalibrCamchain).
#pragma once

#include "camera/rig_calibration.hpp"
#include "estimator/calib/calib_state.hpp"

namespace dsvio::pipeline {

StereoRigCalibration refinedCalibration(const StereoRigCalibration& rig,
                                        const estimator::CalibEstimate& estimate);

}  // namespace dsvio::pipeline
