#include "estimator/calib/calib_state.hpp"

#include <cmath>

namespace dsvio::estimator {

std::string toString(OnlineCalib mode) {
  switch (mode) {
    case OnlineCalib::kNone:
      return "none";
    case OnlineCalib::kTime:
      return "time";
    case OnlineCalib::kExtrinsics:
      return "extrinsics";
    case OnlineCalib::kAll:
      return "all";
    case OnlineCalib::kIntrinsics:
      return "intrinsics";
    case OnlineCalib::kTimeExtrinsics:
      return "time_extrinsics";
  }
  return "none";
}

Expected<OnlineCalib> parseOnlineCalib(std::string_view name) {
  for (OnlineCalib m :
       {OnlineCalib::kNone, OnlineCalib::kTime, OnlineCalib::kExtrinsics, OnlineCalib::kAll,
        OnlineCalib::kIntrinsics, OnlineCalib::kTimeExtrinsics}) {
    if (name == toString(m)) return m;
  }
  return makeError("--online-calib",
                   "unknown online calibration '" + std::string(name) +
                       "' (none, time, extrinsics, intrinsics, time_extrinsics, all)");
}

Status CalibConfig::validate() const {
  if (!(sigma_timeshift_s > 0) || !(sigma_rotation_deg > 0) || !(sigma_translation_m > 0) ||
      !std::isfinite(sigma_timeshift_s) || !std::isfinite(sigma_rotation_deg) ||
      !std::isfinite(sigma_translation_m)) {
    return makeError("estimator config", "calibration prior sigmas must be positive and finite");
  }
  if (!(max_timeshift_correction_s > 0) || !std::isfinite(max_timeshift_correction_s)) {
    return makeError("estimator config", "calib.max_timeshift_correction_s must be positive");
  }
  for (double v : {sigma_focal_px, sigma_center_px, sigma_radial, sigma_tangential,
                   sigma_stereo_rotation_deg, sigma_stereo_translation_m}) {
    if (!(v > 0) || !std::isfinite(v)) {
      return makeError("estimator config",
                       "calib intrinsic and stereo prior sigmas must be positive and finite");
    }
  }
  if (!(rate_fit_window_s >= 0) || !std::isfinite(rate_fit_window_s)) {
    return makeError("estimator config", "calib.rate_fit_window_s must be >= 0 and finite");
  }
  return Status::ok();
}

CalibState CalibState::fromExtrinsic(const Eigen::Isometry3d& T_C0toI) {
  CalibState c;
  c.q_ItoC0 = rotToJpl(T_C0toI.linear().transpose());
  c.p_C0inI = T_C0toI.translation();
  return c;
}

Eigen::Isometry3d CalibState::T_C0toI() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = jplToRot(q_ItoC0).transpose();
  T.translation() = p_C0inI;
  return T;
}

Eigen::Matrix<double, 3, 6> kalibrTranslationJacobian(const CalibState& calib) {
  const Eigen::Matrix3d R_ItoC0 = jplToRot(calib.q_ItoC0);
  const Eigen::Vector3d p_IinC0 = -R_ItoC0 * calib.p_C0inI;
  Eigen::Matrix<double, 3, 6> J;
  J.leftCols<3>() = skew(p_IinC0);
  J.rightCols<3>() = -R_ItoC0;
  return J;
}

}  // namespace dsvio::estimator
