// MsckfEstimator's online calibration (calib/online_calibration.hpp): the prior at initialization,
// the clone augmentation through the calibration states, the time-shift bound and the report.
#include <cmath>

#include "core/log.hpp"
#include "estimator/calib/calib_jacobians.hpp"
#include "estimator/msckf/msckf_estimator.hpp"

namespace dsvio::estimator {
namespace {
constexpr double kNominalImuPeriod_s = 0.005;  // 200 Hz (EuRoC); only scales the rest threshold
}  // namespace

Status MsckfEstimator::initializeCalibration() {
  const CalibConfig& c = config_.calib;
  if (c.mode == OnlineCalib::kNone) return Status::ok();
  calib_note_.clear();
  bool time = estimatesTime(c.mode);
  const bool extrinsics = estimatesExtrinsics(c.mode);
  if (time && std::abs(rig_.prior_timeshift_s) > rig_.max_abs_timeshift_s) {
    calib_note_ = "prior time shift " + std::to_string(rig_.prior_timeshift_s) +
                  " s exceeds the IMU buffer (" + std::to_string(rig_.max_abs_timeshift_s) +
                  " s): not estimated, prior kept";
    logger()->warn("estimator: {}", calib_note_);
    time = false;
  }
  if (!time && !extrinsics) return attachCameraCalibration();
  Eigen::VectorXd sigma(time * kCalibTimeDim + extrinsics * kCalibExtrinsicDim);
  int i = 0;
  if (time) sigma(i++) = c.sigma_timeshift_s;
  if (extrinsics) {
    sigma.segment<3>(i).setConstant(c.sigmaRotationRad());
    sigma.segment<3>(i + 3).setConstant(c.sigma_translation_m);
  }
  const Eigen::MatrixXd P = sigma.cwiseProduct(sigma).asDiagonal();
  DSVIO_RETURN_IF_ERROR(calib_.attach(&state_, CalibState::fromExtrinsic(rig_.T_C0toI), time,
                                      extrinsics, P, c.rebase_clone_nulls));
  return attachCameraCalibration();
}

Status MsckfEstimator::attachCameraCalibration() {
  const CalibConfig& c = config_.calib;
  if (!estimatesIntrinsics(c.mode)) return Status::ok();
  const bool lenses = rig_.cam0.has_value() && rig_.cam1.has_value();
  if (!lenses) {
    calib_note_ = "no camera intrinsics in the rig model: intrinsics not estimated";
    logger()->warn("estimator: {}", calib_note_);
  }
  const bool distortion = lenses && c.intrinsic_distortion &&
                          rig_.cam0->distortion == DistortionModel::kRadtan &&
                          rig_.cam1->distortion == DistortionModel::kRadtan;
  if (lenses && c.intrinsic_distortion && !distortion) {
    calib_note_ = "distortion states need radtan lenses: focal lengths and centres only";
    logger()->warn("estimator: {}", calib_note_);
  }
  return camera_calib_.attach(&state_, lenses, distortion, c.stereo_extrinsic, rig_.T_C0toC1, c);
}

CameraCalibEstimate MsckfEstimator::cameraCalibration() const {
  return camera_calib_.estimate(state_, rig_.T_C0toC1, config_.calib);
}

Status MsckfEstimator::augmentCurrentClone(CloneId id) {
  // Without online calibration: the fixed-extrinsic path exactly as before (bit-identical runs).
  if (!calib_.estimatesAny()) return state_.augmentClone(id, rig_.T_C0toI);
  // The body rate at the clone, minus the bias estimate: the held gyro sample (default), or with
  // calib.rate_fit_window_s a line through the recent samples at the clone's time (calib_state.hpp
  // says when each is right). Its white noise (σ_c / √dt per sample, less after a fit) would make
  // the time shift look observable at rest, where its effect is nothing but noise: a rate below
  // three such sigmas counts as no rotation.
  double var_factor = 1.0;
  Eigen::Vector3d w_IinI = Eigen::Vector3d::Zero();
  if (have_last_sample_) {
    const Eigen::Vector3d w_m = config_.calib.rate_fit_window_s > 0
                                    ? fitBodyRate(recent_imu_, state_.imu().t_ns,
                                                  config_.calib.rate_fit_window_s, &var_factor)
                                    : last_sample_.w_radps;
    w_IinI = w_m - state_.imu().b_g;
  }
  const double sigma_w =
      rig_.imu_noise.gyro_noise_density / std::sqrt(kNominalImuPeriod_s) * std::sqrt(var_factor);
  if (w_IinI.norm() < 3.0 * std::sqrt(3.0) * sigma_w) w_IinI.setZero();
  return calib_.augmentClone(&state_, id, w_IinI);
}

void MsckfEstimator::keepForRateFit(const ImuSample& sample) {
  if (!calib_.estimatesTime() || config_.calib.rate_fit_window_s <= 0) return;
  recent_imu_.push_back(sample);
  while (nsToSec(sample.t_ns - recent_imu_.front().t_ns) > config_.calib.rate_fit_window_s) {
    recent_imu_.pop_front();
  }
}

void MsckfEstimator::checkTimeShiftBound() {
  if (!calib_.estimatesTime()) return;
  const CalibConfig& c = config_.calib;
  const double dt = calib_.mean().dt_s;
  if (std::abs(dt) <= c.max_timeshift_correction_s &&
      std::abs(rig_.prior_timeshift_s + dt) <= rig_.max_abs_timeshift_s) {
    return;
  }
  calib_note_ = "time-shift correction " + std::to_string(dt) + " s beyond " +
                std::to_string(c.max_timeshift_correction_s) +
                " s (or past the IMU buffer): not estimated, prior kept";
  logger()->warn("estimator: {}", calib_note_);
  const Status dropped = calib_.dropTimeShift(&state_);
  if (!dropped.isOk()) logger()->warn("estimator: {}", dropped.message());
}

TimeNs MsckfEstimator::imuTimeOf(TimeNs frame_t_ns) const {
  if (!state_.initialized() || !calib_.estimatesTime()) return frame_t_ns;
  return frame_t_ns + static_cast<TimeNs>(std::llround(calib_.mean().dt_s * 1e9));
}

CalibEstimate MsckfEstimator::calibration() const {
  const CalibConfig& c = config_.calib;
  CalibEstimate e;
  e.note = calib_note_;
  e.camera = cameraCalibration();
  const bool on = state_.initialized() && calib_.estimatesAny();
  const CalibState x = on ? calib_.mean() : CalibState::fromExtrinsic(rig_.T_C0toI);
  e.dt_s = x.dt_s;
  e.timeshift_cam_imu_s = rig_.prior_timeshift_s + x.dt_s;
  e.T_C0toI = x.T_C0toI();
  e.sigma_dt_s = estimatesTime(c.mode) ? c.sigma_timeshift_s : 0.0;
  if (estimatesExtrinsics(c.mode)) {
    const double sigma_rotation_rad = c.sigmaRotationRad();
    e.sigma_rotation_rad.setConstant(sigma_rotation_rad);
    Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Zero();
    P.topLeftCorner<3, 3>().diagonal().setConstant(sigma_rotation_rad * sigma_rotation_rad);
    P.bottomRightCorner<3, 3>().diagonal().setConstant(c.sigma_translation_m *
                                                       c.sigma_translation_m);
    const Eigen::Matrix<double, 3, 6> J = kalibrTranslationJacobian(x);
    e.sigma_p_IinC0_m = (J * P * J.transpose()).diagonal().cwiseSqrt();
  }
  if (!on) return e;
  e.time_estimated = calib_.estimatesTime();
  e.extrinsics_estimated = calib_.estimatesExtrinsics();
  if (e.time_estimated) {
    e.sigma_dt_s =
        std::sqrt(std::max(0.0, state_.marginalCovariance({calib_.timeVariable()})(0, 0)));
  }
  if (e.extrinsics_estimated) {
    const Eigen::MatrixXd P = state_.marginalCovariance({calib_.extrinsicVariable()});
    e.sigma_rotation_rad = P.topLeftCorner<3, 3>().diagonal().cwiseMax(0.0).cwiseSqrt();
    const Eigen::Matrix<double, 3, 6> J = kalibrTranslationJacobian(x);
    e.sigma_p_IinC0_m = (J * P * J.transpose()).diagonal().cwiseMax(0.0).cwiseSqrt();
  }
  return e;
}

}  // namespace dsvio::estimator
