// Online camera-IMU calibration in the stage-2 MSCKF: the time shift between the camera and IMU
// clocks and the extrinsics of cam0 (the stereo extrinsics T_C0toC1 stay fixed).
//
// Conventions (src/estimator/README.md, "Online calibration"):
//   - time: the frames reach the estimator on the IMU clock with the calibration's prior shift
//     already applied (t = t_cam + timeshift_prior). The state `dt_s` is the correction to it: the
//     image was taken at IMU time t + dt_s. Kalibr's timeshift_cam_imu = prior + dt_s.
//   - extrinsics: q_ItoC0 (JPL, R_ItoC0 = jplToRot(q_ItoC0)) and p_C0inI, with errors
//     R_ItoC0 = (I - [δθ_ext]×) R̂_ItoC0 and p_C0inI = p̂ + p̃ (Kalibr's T_cam_imu = [R_ItoC0,
//     p_IinC0 = -R_ItoC0 p_C0inI]).
//   - error-state layout after the IMU block: [δt (1) if time is estimated | δθ_ext, p̃_C0inI (6)
//     if the extrinsics are]; clones follow.
// The states enter only where a clone is created (calib_jacobians.hpp): clones are left-camera
// poses, so the measurement model is unchanged and the calibration is corrected through the
// clones' cross-covariances.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <string_view>

#include "core/rotation.hpp"
#include "core/status.hpp"

namespace dsvio::estimator {

// What is estimated: time (the time shift), extrinsics (cam0-IMU), intrinsics (both cameras'
// intrinsics, and the stereo extrinsic with calib.stereo_extrinsic; camera_calibration.hpp),
// time_extrinsics (both of the first), all (everything).
enum class OnlineCalib { kNone, kTime, kExtrinsics, kAll, kIntrinsics, kTimeExtrinsics };
// "none", "time", "extrinsics", "all", "intrinsics", "time_extrinsics" (enum order)
std::string toString(OnlineCalib mode);
Expected<OnlineCalib> parseOnlineCalib(std::string_view name);
inline bool estimatesTime(OnlineCalib m) {
  return m == OnlineCalib::kTime || m == OnlineCalib::kTimeExtrinsics || m == OnlineCalib::kAll;
}
inline bool estimatesExtrinsics(OnlineCalib m) {
  return m == OnlineCalib::kExtrinsics || m == OnlineCalib::kTimeExtrinsics ||
         m == OnlineCalib::kAll;
}
inline bool estimatesIntrinsics(OnlineCalib m) {
  return m == OnlineCalib::kIntrinsics || m == OnlineCalib::kAll;
}

struct CalibConfig {
  OnlineCalib mode = OnlineCalib::kNone;
  // Prior 1σ: a few ms, a degree, a centimetre (a Kalibr calibration's size, generously).
  double sigma_timeshift_s = 0.005;
  double sigma_rotation_deg = 1.0;
  double sigma_translation_m = 0.01;
  // A time-shift correction beyond this is not believed (no IMU to support it, or divergence):
  // the time state is dropped and reported at its prior with its prior uncertainty.
  double max_timeshift_correction_s = 0.05;
  // With extrinsics estimated, each clone's first estimate (the OC-EKF null point) follows the
  // extrinsic estimate: the IMU's first estimate composed with the current extrinsics
  // (calib_jacobians.hpp, rebaseCloneNull). Off: the camera pose at augmentation, kept.
  bool rebase_clone_nulls = true;
  // The body rate in the time column: a line fitted through the gyro samples of this window up to
  // the frame (calib_jacobians.hpp, fitBodyRate). 0: the held sample alone, the default: with
  // white gyro noise (the simulator's) the fit is what is consistent (Monte-Carlo time NEES), but
  // on the real-IMU replays the held sample gives the better trajectory and time shift
  // (docs/online_calibration.md).
  double rate_fit_window_s = 0.0;
  // The cameras' own calibration (intrinsics modes; camera_calibration.hpp). Priors of a Kalibr
  // calibration's size: its reported σ of focal length and centre are a few tenths of a pixel,
  // of the stereo extrinsic a few hundredths of a degree and a fraction of a millimetre.
  double sigma_focal_px = 0.5;
  double sigma_center_px = 0.5;
  bool intrinsic_distortion = false;  // radtan k1 k2 p1 p2 too (8 per camera instead of 4)
  double sigma_radial = 5e-4;         // k1, k2
  double sigma_tangential = 5e-5;     // p1, p2
  // cam1 relative to cam0 too (`--mode dsvio` turns it on). Its prior is what a stereo
  // calibration is good to: a looser one lets the state take up other errors of the rig and
  // wander on exactly calibrated ones (docs/online_calibration.md).
  bool stereo_extrinsic = false;
  double sigma_stereo_rotation_deg = 0.01;
  double sigma_stereo_translation_m = 0.0001;
  // The prior time shift and the span the input supports are the rig's (msckf/rig_model.hpp).
  double sigmaRotationRad() const { return sigma_rotation_deg * kDegToRad; }
  Status validate() const;
};

struct CalibState {
  double dt_s = 0.0;  // correction to the prior time shift
  QuatJpl q_ItoC0 = QuatJpl(0, 0, 0, 1);
  Eigen::Vector3d p_C0inI = Eigen::Vector3d::Zero();

  static CalibState fromExtrinsic(const Eigen::Isometry3d& T_C0toI);
  Eigen::Isometry3d T_C0toI() const;
};

// The cameras' calibration for reports (camera_calibration.hpp): corrections to the written one and
// their standard deviations (the prior's where the part is not estimated now).
struct CameraCalibEstimate {
  bool intrinsics_estimated = false;
  bool stereo_estimated = false;
  int intrinsic_dim = 0;                           // 4 (fx fy cx cy) or 8 (and k1 k2 p1 p2)
  Eigen::VectorXd dk0, dk1, sigma_dk0, sigma_dk1;  // [px | radtan] correction and σ per camera
  Eigen::VectorXd prior_sigma_dk;                  // the prior's σ of each entry
  Eigen::Isometry3d T_C0toC1 = Eigen::Isometry3d::Identity();
  Eigen::Vector3d sigma_stereo_rotation_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_stereo_translation_m = Eigen::Vector3d::Zero();
  double prior_sigma_stereo_rotation_rad = 0.0, prior_sigma_stereo_translation_m = 0.0;
};

// The estimate in Kalibr's conventions, for reports. Standard deviations are of the error-state
// components: time [s]; rotation δθ_ext [rad] (in C0); translation of T_cam_imu, p_IinC0 [m].
struct CalibEstimate {
  bool time_estimated = false;        // a time state exists now
  bool extrinsics_estimated = false;  // an extrinsic state exists now
  double dt_s = 0.0;                  // correction to the prior shift
  double timeshift_cam_imu_s = 0.0;   // Kalibr's: prior + correction (t_imu = t_cam + shift)
  double sigma_dt_s = 0.0;
  Eigen::Isometry3d T_C0toI = Eigen::Isometry3d::Identity();
  Eigen::Vector3d sigma_rotation_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_p_IinC0_m = Eigen::Vector3d::Zero();
  std::string note;            // why a state is not estimated (empty when all is well)
  CameraCalibEstimate camera;  // the cameras' intrinsics and stereo extrinsic

  Eigen::Matrix4d T_cam_imu() const { return T_C0toI.inverse().matrix(); }
};

// The covariance of Kalibr's translation p_IinC0 = -R_ItoC0 p_C0inI from the 6×6 covariance of
// [δθ_ext, p̃_C0inI]: p̃_IinC0 = [p̂_IinC0]× δθ_ext - R̂_ItoC0 p̃_C0inI.
Eigen::Matrix<double, 3, 6> kalibrTranslationJacobian(const CalibState& calib);

}  // namespace dsvio::estimator
