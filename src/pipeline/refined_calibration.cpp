#include "pipeline/refined_calibration.hpp"

#include <cmath>

namespace dsvio::pipeline {

StereoRigCalibration refinedCalibration(const StereoRigCalibration& rig,
                                        const estimator::CalibEstimate& estimate) {
  StereoRigCalibration out = rig;
  const Eigen::Isometry3d T_C0toC1 = rig.T_C0toC1();
  out.T_C0toI = estimate.T_C0toI;
  out.T_C1toI = estimate.T_C0toI * T_C0toC1.inverse();
  out.timeshift_cam_imu_ns = static_cast<TimeNs>(std::llround(estimate.timeshift_cam_imu_s * 1e9));
  return out;
}

}  // namespace dsvio::pipeline
