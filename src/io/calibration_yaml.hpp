// Stereo + IMU rig calibration from the two file families robotics people have: EuRoC's
// per-sensor `sensor.yaml` (cam0, cam1, imu0; `T_BS` maps sensor to body) and Kalibr's
// `camchain-imucam.yaml` (`T_cam_imu` maps IMU points into the camera, `T_cn_cnm1` cam0 into cam1)
// plus `imu.yaml`. Everything ends as one StereoRigCalibration (camera/rig_calibration.hpp),
// checked with its validate(). Writers produce the same layouts (for the simulator and round
// trips).
//
// Frames: the estimator's I is the IMU. In EuRoC files the body frame B is the IMU when imu0's
// T_BS is identity; otherwise T_CtoI = T_BS(imu0)^-1 * T_BS(cam).
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <string>

#include "camera/camera_model.hpp"
#include "camera/rig_calibration.hpp"
#include "core/status.hpp"
#include "core/types.hpp"

namespace dsvio::io {

// ---- EuRoC sensor.yaml ------------------------------------------------------------------------
struct EurocCameraSensor {
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d T_BS = Eigen::Isometry3d::Identity();  // p_B = T_BS * p_S
  double rate_hz = 20.0;
  std::string comment;
};

struct EurocImuSensor {
  ImuNoise noise;
  Eigen::Isometry3d T_BS = Eigen::Isometry3d::Identity();
  double rate_hz = 200.0;
  std::string comment;
};

Expected<EurocCameraSensor> readEurocCameraSensor(const std::filesystem::path& sensor_yaml);
Expected<EurocImuSensor> readEurocImuSensor(const std::filesystem::path& sensor_yaml);
// The rig from cam0, cam1 and imu0 sensor.yaml files, validated.
Expected<StereoRigCalibration> readEurocCalibration(const std::filesystem::path& cam0_yaml,
                                                    const std::filesystem::path& cam1_yaml,
                                                    const std::filesystem::path& imu0_yaml);
// Same, from a `mav0/` folder.
Expected<StereoRigCalibration> readEurocCalibration(const std::filesystem::path& mav0_dir);

Status writeEurocSensorYaml(const std::filesystem::path& path, const EurocCameraSensor& camera);
Status writeEurocSensorYaml(const std::filesystem::path& path, const EurocImuSensor& imu);
// cam0/, cam1/, imu0/ sensor.yaml under mav0_dir (folders created), with body = IMU.
Status writeEurocCalibration(const std::filesystem::path& mav0_dir, const StereoRigCalibration& rig,
                             double camera_rate_hz = 20.0);

// ---- Kalibr -----------------------------------------------------------------------------------
struct KalibrImu {
  ImuNoise noise;
  double update_rate_hz = 200.0;
  Eigen::Isometry3d T_i_b = Eigen::Isometry3d::Identity();  // optional in the file
};

Expected<KalibrImu> readKalibrImu(const std::filesystem::path& imu_yaml);
// Cameras, extrinsics and timeshift from a camchain; IMU noise/rate keep their defaults.
// When cam1 has both T_cam_imu and T_cn_cnm1 and they disagree by more than 1 mm / 0.1 deg, the
// error says "inconsistent calibration".
Expected<StereoRigCalibration> readKalibrCamchain(const std::filesystem::path& camchain_yaml);
// Camchain + imu.yaml, validated.
Expected<StereoRigCalibration> readKalibrCalibration(const std::filesystem::path& camchain_yaml,
                                                     const std::filesystem::path& imu_yaml);

Status writeKalibrCamchain(const std::filesystem::path& path, const StereoRigCalibration& rig);
Status writeKalibrImu(const std::filesystem::path& path, const StereoRigCalibration& rig);

// ---- Which files a dataset uses ---------------------------------------------------------------
struct CalibrationFiles {
  std::filesystem::path camchain;  // Kalibr camchain-imucam.yaml; empty: use the sensor.yaml files
  std::filesystem::path imu_yaml;  // Kalibr imu.yaml; empty: look beside the camchain
};

struct LoadedCalibration {
  StereoRigCalibration rig;
  std::string source;  // human-readable: which files were used
};

// A given camchain wins (its imu.yaml given, or "<prefix>imu.yaml" / "imu.yaml" beside it, else
// the dataset's imu0/sensor.yaml noise); otherwise mav0's cam0/cam1/imu0 sensor.yaml files.
Expected<LoadedCalibration> loadCalibration(const std::filesystem::path& mav0_dir,
                                            const CalibrationFiles& files);

}  // namespace dsvio::io
