// Settings of the whole odometry pipeline (frontend tracker, stage-2 estimator, initialization,
// health checks, input buffering) and their YAML schema (config/euroc.yaml is that schema's
// defaults written out). The estimator takes its settings (msckf) and, apart from them, what the
// rig is (rigModelFor): the calibration's IMU noise (Kalibr's densities) unless the config
// overrides it, the extrinsics, the time shift and cam0's focal length, with which the estimator
// converts its pixel settings.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "camera/rig_calibration.hpp"
#include "core/status.hpp"
#include "estimator/filter/health.hpp"
#include "estimator/init/dynamic_initializer.hpp"
#include "estimator/init/static_initializer.hpp"
#include "estimator/msckf/msckf_config.hpp"
#include "estimator/msckf/rig_model.hpp"
#include "frontend/tracker_config.hpp"
#include "io/config_schema.hpp"
#include "pipeline/attitude_coupling.hpp"
#include "pipeline/output_continuity.hpp"
#include "pipeline/visual_stillness.hpp"

namespace dsvio::pipeline {

// How the filter gets its first state.
enum class InitMode {
  kStatic,       // IMU-detected still period: roll/pitch from gravity, gyro bias from the mean
  kGroundTruth,  // the dataset's ground truth at the first frame (for evaluation only)
  kDynamic,      // in motion: stereo frames against IMU preintegration (DynamicInitializer)
  kAuto,         // static when a still period is detected, else dynamic
};
std::string toString(InitMode mode);  // "static", "groundtruth", "dynamic", "auto"
Expected<InitMode> parseInitMode(std::string_view name);

// The estimator presets (`mode`; what each sets: pipeline/presets.hpp).
enum class Preset {
  kSmsckf,  // the S-MSCKF baseline (= the built-in defaults)
  kDsvio,   // DS-VIO with the settings the ablation found best
  kPaper,   // DS-VIO as the paper writes it, errata fixed
};
std::string toString(Preset preset);  // "smsckf", "dsvio", "paper"
Expected<Preset> parsePreset(std::string_view name);

struct GroundTruthInitConfig {
  // Without a velocity column, v is the central difference of positions over ±this.
  double velocity_half_window_s = 0.025;
  double sigma_theta_rad = 0.005;
  double sigma_velocity_mps = 0.02;
  double sigma_position_m = 1e-3;
  // Biases: from the ground truth when it has them, else zero with the larger uncertainty.
  double sigma_gyro_bias_radps = 0.002;
  double sigma_accel_bias_mps2 = 0.02;
  double sigma_unknown_gyro_bias_radps = 0.05;
  double sigma_unknown_accel_bias_mps2 = 0.1;
};

struct ImuNoiseOverride {  // unset: the calibration's value
  std::optional<double> gyro_noise_density, gyro_random_walk, accel_noise_density,
      accel_random_walk;
};

struct BufferConfig {
  // IMU samples older than the newest by more than this are consumed even without a frame; a frame
  // arriving later than that is refused as late.
  double max_imu_buffer_s = 1.0;
  // Frames held waiting for IMU; beyond this the oldest is processed with the IMU there is.
  int max_pending_frames = 20;
};

struct OdometryConfig {
  // The preset the settings start from (key `mode`): loading a file applies it under the file's
  // other keys (pipeline/run_config.hpp). Settings below may differ from it.
  Preset mode = Preset::kSmsckf;
  InitMode init = InitMode::kStatic;  // key init.mode
  AttitudeCouplingConfig attitude;    // DS-VIO stage 1 and how it couples to stage 2
  frontend::TrackerConfig tracker;
  estimator::MsckfConfig msckf;  // the estimator's settings; its rig model: rigModelFor
  ImuNoiseOverride imu_noise;    // replaces the calibration's densities in rigModelFor
  estimator::HealthConfig health;
  estimator::StaticInitConfig static_init;
  VisualStillnessConfig static_init_images;  // the images must agree that the rig is still
  GroundTruthInitConfig groundtruth_init;
  estimator::DynamicInitConfig dynamic_init;
  BufferConfig buffer;
  OutputContinuityConfig output;  // the published pose after an outage
};

// The YAML schema over `config`'s fields (keys as in config/euroc.yaml); `config` must outlive it.
// Reading a file through it sets keys only; loadOdometryConfig (run_config.hpp) also applies the
// file's `mode` preset and checks the values.
io::ConfigSchema configSchema(OdometryConfig* config);

// The checks a loaded configuration must pass (positive noise, buffer sizes); `where` names it.
Status checkOdometryConfig(const OdometryConfig& config, const std::string& where);

// The calibration's IMU noise densities with the set overrides in their place.
ImuNoise imuNoiseFor(const ImuNoise& calibrated, const ImuNoiseOverride& override);

// What the estimator is told of this rig: its IMU noise (imuNoiseFor with config.imu_noise), the
// extrinsics, cam0's mean focal length, the time-shift prior, and as the largest time shift the IMU
// buffer's span (config.buffer.max_imu_buffer_s). The estimator's settings stay config.msckf.
estimator::RigModel rigModelFor(const StereoRigCalibration& rig, const OdometryConfig& config);

// Mean focal length of cam0 [px] (pixel <-> normalized conversions).
double meanFocalPx(const StereoRigCalibration& rig);

}  // namespace dsvio::pipeline
