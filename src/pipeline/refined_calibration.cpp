#include "pipeline/refined_calibration.hpp"

#include <cmath>
#include <utility>

namespace dsvio::pipeline {

StereoRigCalibration refinedCalibration(const StereoRigCalibration& rig,
                                        const estimator::CalibEstimate& estimate) {
  StereoRigCalibration out = rig;
  const estimator::CameraCalibEstimate& cam = estimate.camera;
  const Eigen::Isometry3d T_C0toC1 = cam.stereo_estimated ? cam.T_C0toC1 : rig.T_C0toC1();
  if (cam.intrinsics_estimated) {
    for (auto [K, dk] : {std::pair{&out.cam0, &cam.dk0}, std::pair{&out.cam1, &cam.dk1}}) {
      K->fx += (*dk)(0);
      K->fy += (*dk)(1);
      K->cx += (*dk)(2);
      K->cy += (*dk)(3);
      for (int i = 4; i < dk->size(); ++i) K->coeffs[i - 4] += (*dk)(i);
    }
  }
  out.T_C0toI = estimate.T_C0toI;
  out.T_C1toI = estimate.T_C0toI * T_C0toC1.inverse();
  out.timeshift_cam_imu_ns = static_cast<TimeNs>(std::llround(estimate.timeshift_cam_imu_s * 1e9));
  return out;
}

}  // namespace dsvio::pipeline
