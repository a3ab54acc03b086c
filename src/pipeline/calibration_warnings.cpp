#include "pipeline/calibration_warnings.hpp"

#include <algorithm>
#include <cmath>

#include "core/rotation.hpp"

namespace dsvio::pipeline {
const char* intrinsicName(int i) {
  static const char* const kNames[] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2"};
  return i >= 0 && i < 8 ? kNames[i] : "?";
}

StereoChange stereoChange(const StereoRigCalibration& prior_rig,
                          const estimator::CameraCalibEstimate& e) {
  const Eigen::Isometry3d prior = prior_rig.T_C0toC1();
  return {kRadToDeg * logSO3((prior.inverse() * e.T_C0toC1).linear()).norm(),
          (e.T_C0toC1.translation() - prior.translation()).norm()};
}

std::vector<std::string> cameraCalibrationWarnings(const StereoRigCalibration& prior_rig,
                                                   const estimator::CameraCalibEstimate& e) {
  std::vector<std::string> out;
  if (e.intrinsics_estimated) {
    const Eigen::VectorXd* dks[] = {&e.dk0, &e.dk1};
    for (int c = 0; c < 2; ++c) {
      const Eigen::VectorXd& dk = *dks[c];
      const int n = static_cast<int>(std::min<Eigen::Index>(dk.size(), e.prior_sigma_dk.size()));
      for (int i = 0; i < n; ++i) {
        const double sigma = e.prior_sigma_dk(i);
        if (std::abs(dk(i)) <= kCalibWarnSigmas * sigma) continue;
        out.push_back(std::string(c == 0 ? "cam0 " : "cam1 ") + intrinsicName(i) +
                      " corrected by " + std::to_string(dk(i)) + ", beyond 3x its prior std " +
                      std::to_string(sigma));
      }
    }
  }
  if (!e.stereo_estimated) return out;
  const StereoChange change = stereoChange(prior_rig, e);
  const double rot_bound_deg = kCalibWarnSigmas3d * kRadToDeg * e.prior_sigma_stereo_rotation_rad;
  const double trans_bound_m = kCalibWarnSigmas3d * e.prior_sigma_stereo_translation_m;
  if (change.rotation_deg > rot_bound_deg) {
    out.push_back("stereo rotation corrected by " + std::to_string(change.rotation_deg) +
                  " deg, beyond its prior's 99.7% bound " + std::to_string(rot_bound_deg));
  }
  if (change.translation_m > trans_bound_m) {
    out.push_back("stereo translation corrected by " + std::to_string(change.translation_m * 1e3) +
                  " mm, beyond its prior's 99.7% bound " + std::to_string(trans_bound_m * 1e3));
  }
  return out;
}

}  // namespace dsvio::pipeline
