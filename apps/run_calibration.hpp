// `dsvio run`'s online-calibration outputs (header-only, used by cmd_run.cpp): the JSON block in
// Kalibr's conventions (timeshift_cam_imu: t_imu = t_cam + shift; cam0.T_cam_imu maps IMU points
// into cam0, 4x4 row-major), the --calib-log CSV of the estimates over time and the --write-calib
// Kalibr camchain.
#pragma once

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/rotation.hpp"
#include "core/text_file.hpp"
#include "estimator/calib/calib_state.hpp"
#include "io/calibration_yaml.hpp"
#include "pipeline/calibration_warnings.hpp"
#include "pipeline/odometry_config.hpp"
#include "pipeline/refined_calibration.hpp"

namespace dsvio::app {

inline nlohmann::ordered_json rowMajor16(const Eigen::Matrix4d& T) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.push_back(T(r, c));
  return a;
}

inline nlohmann::ordered_json vec3Json(const Eigen::Vector3d& v) {
  return nlohmann::ordered_json::array({v.x(), v.y(), v.z()});
}

inline nlohmann::ordered_json vecJson(const Eigen::VectorXd& v) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

// The cameras' intrinsics and stereo extrinsic (intrinsics modes): estimate, correction to the
// written calibration and σ, and a warning for each part corrected beyond its prior (the written
// calibration is off by more than the filter was told; pipeline/calibration_warnings.hpp).
inline nlohmann::ordered_json cameraCalibrationJson(const StereoRigCalibration& prior_rig,
                                                    const estimator::CameraCalibEstimate& e,
                                                    std::vector<std::string>* warnings) {
  nlohmann::ordered_json j;
  j["intrinsics_estimated"] = e.intrinsics_estimated;
  j["stereo_estimated"] = e.stereo_estimated;
  const CameraIntrinsics* lenses[] = {&prior_rig.cam0, &prior_rig.cam1};
  const Eigen::VectorXd* dks[] = {&e.dk0, &e.dk1};
  const Eigen::VectorXd* sigmas[] = {&e.sigma_dk0, &e.sigma_dk1};
  for (int c = 0; c < 2; ++c) {
    const CameraIntrinsics& K = *lenses[c];
    const Eigen::VectorXd& dk = *dks[c];
    Eigen::VectorXd written(8);
    written << K.fx, K.fy, K.cx, K.cy, K.coeffs[0], K.coeffs[1], K.coeffs[2], K.coeffs[3];
    nlohmann::ordered_json cam;
    const int n = static_cast<int>(dk.size());
    cam["parameters"] = nlohmann::ordered_json::array();
    for (int i = 0; i < n; ++i) cam["parameters"].push_back(pipeline::intrinsicName(i));
    cam["written"] = vecJson(written.head(n));
    cam["estimate"] = vecJson(written.head(n) + dk);
    cam["correction"] = vecJson(dk);
    cam["std"] = vecJson(*sigmas[c]);
    cam["prior_std"] = vecJson(e.prior_sigma_dk);
    j[c == 0 ? "cam0_intrinsics" : "cam1_intrinsics"] = cam;
  }
  const pipeline::StereoChange change = pipeline::stereoChange(prior_rig, e);
  nlohmann::ordered_json st;
  st["T_cn_cnm1"] = rowMajor16(e.T_C0toC1.matrix());
  st["T_cn_cnm1_prior"] = rowMajor16(prior_rig.T_C0toC1().matrix());
  st["change_rotation_deg"] = change.rotation_deg;
  st["change_translation_m"] = change.translation_m;
  st["rotation_std_deg"] = vec3Json(kRadToDeg * e.sigma_stereo_rotation_rad);
  st["translation_std_m"] = vec3Json(e.sigma_stereo_translation_m);
  j["stereo"] = st;
  for (std::string& w : pipeline::cameraCalibrationWarnings(prior_rig, e)) {
    warnings->push_back(std::move(w));
  }
  return j;
}

// The final calibration of a run: the estimate with its standard deviations (0: held fixed).
inline nlohmann::ordered_json calibrationJson(const std::string& source,
                                              const pipeline::OdometryConfig& config,
                                              const StereoRigCalibration& prior_rig,
                                              const estimator::CalibEstimate& e) {
  nlohmann::ordered_json j;
  j["source"] = source;
  j["online_calib"] = estimator::toString(config.msckf.calib.mode);
  j["timeshift_cam_imu_s"] = e.timeshift_cam_imu_s;
  j["timeshift_cam_imu_std_s"] = e.sigma_dt_s;
  j["timeshift_cam_imu_prior_s"] = nsToSec(prior_rig.timeshift_cam_imu_ns);
  nlohmann::ordered_json cam0;
  cam0["T_cam_imu"] = rowMajor16(e.T_cam_imu());
  cam0["rotation_std_deg"] = vec3Json(kRadToDeg * e.sigma_rotation_rad);
  cam0["translation_std_m"] = vec3Json(e.sigma_p_IinC0_m);
  cam0["T_cam_imu_prior"] = rowMajor16(prior_rig.T_C0toI.inverse().matrix());
  const Eigen::Isometry3d d = prior_rig.T_C0toI.inverse() * e.T_C0toI;
  cam0["change_rotation_deg"] = kRadToDeg * logSO3(d.linear()).norm();
  cam0["change_translation_m"] = (e.T_C0toI.translation() - prior_rig.T_C0toI.translation()).norm();
  j["cam0"] = cam0;
  j["estimated"] = {{"timeshift", e.time_estimated},
                    {"extrinsics", e.extrinsics_estimated},
                    {"intrinsics", e.camera.intrinsics_estimated},
                    {"stereo", e.camera.stereo_estimated}};
  if (estimator::estimatesIntrinsics(config.msckf.calib.mode)) {
    std::vector<std::string> warnings;
    j["cameras"] = cameraCalibrationJson(prior_rig, e.camera, &warnings);
    j["warnings"] = warnings;
  }
  j["std_note"] =
      "rotation std of the left-multiplied error of R_cam_imu (in cam0), translation std of "
      "T_cam_imu's translation; 0 where held fixed";
  if (!e.note.empty()) j["note"] = e.note;
  return j;
}

// The console lines of the cameras' calibration (intrinsics modes): corrections, σ and warnings.
inline void printCameraCalibration(const nlohmann::ordered_json& c) {
  const auto& k = c.at("cameras");
  const auto row = [](const nlohmann::ordered_json& v) {
    std::string t;
    for (const auto& x : v) t += (t.empty() ? "" : " ") + std::to_string(x.get<double>());
    return t;
  };
  std::printf("cam0 intrinsics correction [%s] (std [%s])\n",
              row(k.at("cam0_intrinsics").at("correction")).c_str(),
              row(k.at("cam0_intrinsics").at("std")).c_str());
  std::printf("cam1 intrinsics correction [%s] (std [%s])\n",
              row(k.at("cam1_intrinsics").at("correction")).c_str(),
              row(k.at("cam1_intrinsics").at("std")).c_str());
  std::printf("stereo moved %.4f deg / %.3f mm from the prior\n",
              k.at("stereo").at("change_rotation_deg").get<double>(),
              1e3 * k.at("stereo").at("change_translation_m").get<double>());
  for (const auto& w : c.at("warnings")) {
    std::printf("warning: the written calibration is off: %s\n", w.get<std::string>().c_str());
  }
}

// One row per frame: time, Kalibr time shift and its std, T_cam_imu as quaternion (Hamilton,
// x y z w) and translation, and the standard deviations.
inline std::string calibLogCsv(
    const std::vector<std::pair<TimeNs, estimator::CalibEstimate>>& rows) {
  std::string s =
      "#t_s,timeshift_cam_imu_s,timeshift_std_s,qx,qy,qz,qw,tx_m,ty_m,tz_m,rot_std_x_deg,"
      "rot_std_y_deg,rot_std_z_deg,t_std_x_m,t_std_y_m,t_std_z_m\n";
  char buf[512];
  for (const auto& [t_ns, e] : rows) {
    const Eigen::Matrix4d T = e.T_cam_imu();
    const Eigen::Quaterniond q(Eigen::Matrix3d(T.topLeftCorner<3, 3>()));
    const Eigen::Vector3d sr = kRadToDeg * e.sigma_rotation_rad;
    std::snprintf(buf, sizeof buf,
                  "%s,%.9f,%.3e,%.9f,%.9f,%.9f,%.9f,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f,%.6f,%.6f,%.6f\n",
                  formatNsAsSeconds(t_ns).c_str(), e.timeshift_cam_imu_s, e.sigma_dt_s, q.x(),
                  q.y(), q.z(), q.w(), T(0, 3), T(1, 3), T(2, 3), sr.x(), sr.y(), sr.z(),
                  e.sigma_p_IinC0_m.x(), e.sigma_p_IinC0_m.y(), e.sigma_p_IinC0_m.z());
    s += buf;
  }
  return s;
}

inline Status writeRefinedCalibration(const std::filesystem::path& path,
                                      const StereoRigCalibration& rig,
                                      const estimator::CalibEstimate& e) {
  return io::writeKalibrCamchain(path, pipeline::refinedCalibration(rig, e));
}

}  // namespace dsvio::app
