#include "pipeline/odometry_config.hpp"

namespace dsvio::pipeline {
namespace {

using Choice = io::ConfigSchema::Choice;

template <typename E>
Choice enumChoice(E* value, std::vector<std::string> names) {
  return Choice{std::move(names), [value] { return static_cast<int>(*value); },
                [value](int i) { *value = static_cast<E>(i); }};
}

void addTracker(io::ConfigSchema& s, frontend::TrackerConfig* t) {
  const std::string p = "tracker.";
  s.add(p + "grid_rows", &t->grid_rows);
  s.add(p + "grid_cols", &t->grid_cols);
  s.add(p + "min_features_per_cell", &t->min_features_per_cell, "thinner cells get detections");
  s.add(p + "max_features_per_cell", &t->max_features_per_cell);
  s.add(p + "min_distance_px", &t->min_distance_px);
  s.add(p + "border_px", &t->border_px);
  s.add(p + "detection_cooldown_frames", &t->detection_cooldown_frames);
  // Order of the names = enum order (frontend/tracker_config.hpp).
  s.add(p + "detector", enumChoice(&t->detector, {"shi_tomasi", "fast"}));
  s.add(p + "shi_tomasi_quality", &t->shi_tomasi_quality);
  s.add(p + "shi_tomasi_min_eigen", &t->shi_tomasi_min_eigen);
  s.add(p + "fast_threshold", &t->fast_threshold);
  s.add(p + "pyramid_levels", &t->pyramid_levels);
  s.add(p + "predicted_levels", &t->predicted_levels);
  s.add(p + "stereo_tracked_levels", &t->stereo_tracked_levels);
  s.add(p + "patch_size_px", &t->patch_size_px, "odd");
  s.add(p + "klt_max_iterations", &t->klt_max_iterations);
  s.add(p + "klt_epsilon", &t->klt_epsilon, "px");
  s.add(p + "forward_backward_check", &t->forward_backward_check);
  s.add(p + "forward_backward_threshold_px", &t->forward_backward_threshold_px);
  s.add(p + "use_gyro_prediction", &t->use_gyro_prediction);
  s.add(p + "use_velocity_prediction", &t->use_velocity_prediction);
  s.add(p + "refine_rotation", &t->refine_rotation);
  s.add(p + "gyro_bias_gain", &t->gyro_bias_gain);
  s.add(p + "stereo_seed_depths_m", &t->stereo_seed_depths_m);
  s.add(p + "stereo_epipolar_threshold_px", &t->stereo_epipolar_threshold_px);
  s.add(p + "use_ransac", &t->use_ransac);
  s.add(p + "ransac_threshold_px", &t->ransac_threshold_px);
  s.add(p + "ransac_max_iterations", &t->ransac_max_iterations);
  s.add(p + "ransac_confidence", &t->ransac_confidence);
  s.add(p + "ransac_seed", &t->ransac_seed);
  s.add(p + "photometric",
        enumChoice(&t->photometric, {"none", "match_right_to_left", "equalize", "clahe"}));
  s.add(p + "clahe_clip_limit", &t->clahe_clip_limit);
  s.add(p + "clahe_tiles", &t->clahe_tiles);
  s.add(p + "max_track_length", &t->max_track_length, "frames; 0: no limit");
}

void addEstimator(io::ConfigSchema& s, estimator::MsckfConfig* m) {
  const std::string p = "estimator.";
  s.add(p + "window", &m->max_clones, "camera clones N");
  s.add(p + "feature_sigma_px", &m->feature_sigma_px, "image noise per coordinate");
  s.add(p + "feature_noise_from_data", &m->feature_noise_from_data.enabled,
        "image noise measured from the tracks, 0.25-2x feature_sigma_px");
  s.add(p + "feature_noise_window_frames", &m->feature_noise_from_data.window_frames);
  s.add(p + "min_track_length", &m->min_track_length);
  s.add(p + "max_track_length", &m->max_track_length, "live tracks this long are used; 0: off");
  s.add(p + "max_update_rows", &m->max_update_rows,
        "row budget of a frame's update; due tracks beyond it wait; 0: none");
  s.add(p + "slam_features", &m->slam_features,
        "long-lived tracks kept as landmarks in the state, at most; 0: none (pure MSCKF)");
  s.add(p + "observability_constraint", &m->observability_constraint, "OC-EKF");
  s.add(p + "chi2_gating", &m->chi2_gating);
  s.add(p + "chi2_probability", &m->chi2_probability);
  s.add(p + "max_frame_extrapolation_s", &m->max_frame_extrapolation_s);
  s.add(p + "max_imu_gap_s", &m->max_imu_gap_s, "longer gaps are bridged and counted");
  s.add(p + "clone_policy", enumChoice(&m->clone_policy, {"smsckf", "keyframe"}));
  s.add(p + "smsckf.rotation_threshold_rad", &m->smsckf.rotation_threshold_rad);
  s.add(p + "smsckf.translation_threshold_m", &m->smsckf.translation_threshold_m);
  s.add(p + "smsckf.tracking_rate_threshold", &m->smsckf.tracking_rate_threshold);
  estimator::KeyframePolicyConfig* k = &m->keyframe;
  s.add(p + "keyframe.min_parallax_px", &k->min_parallax_px,
        "mean parallax to the last keyframe (VINS-Mono: 10 px at focal 460)");
  s.add(p + "keyframe.min_tracked_features", &k->min_tracked_features);
  s.add(p + "keyframe.compensate_rotation", &k->compensate_rotation);
  s.add(p + "keyframe.clones_per_removal", &k->clones_per_removal);
  estimator::TriangulationConfig* t = &m->triangulation;
  s.add(p + "triangulation.min_observations", &t->min_observations, "clones");
  s.add(p + "triangulation.min_parallax_rad", &t->min_parallax_rad);
  s.add(p + "triangulation.min_depth_m", &t->min_depth_m);
  s.add(p + "triangulation.max_depth_m", &t->max_depth_m);
  s.add(p + "triangulation.max_reprojection_px", &t->max_reprojection_px);
  s.add(p + "triangulation.max_iterations", &t->max_iterations);
  estimator::CalibConfig* k2 = &m->calib;
  s.add(
      p + "online_calib",
      enumChoice(&k2->mode, {"none", "time", "extrinsics", "all", "intrinsics", "time_extrinsics"}),
      "estimated in the filter: camera-IMU time shift / cam0 extrinsics / both cameras' "
      "intrinsics and the stereo extrinsic / time_extrinsics / all of them");
  s.add(p + "calib.sigma_timeshift_s", &k2->sigma_timeshift_s, "prior 1-sigma");
  s.add(p + "calib.sigma_rotation_deg", &k2->sigma_rotation_deg);
  s.add(p + "calib.sigma_translation_m", &k2->sigma_translation_m);
  s.add(p + "calib.max_timeshift_correction_s", &k2->max_timeshift_correction_s,
        "beyond: time shift not estimated, prior kept");
  s.add(p + "calib.rebase_clone_nulls", &k2->rebase_clone_nulls,
        "with extrinsics: clone first estimates follow the extrinsic estimate");
  s.add(p + "calib.rate_fit_window_s", &k2->rate_fit_window_s,
        "time column's body rate: a line through the gyro samples of this window; 0: last sample");
  s.add(p + "calib.sigma_focal_px", &k2->sigma_focal_px, "intrinsics: prior 1-sigma of fx, fy");
  s.add(p + "calib.sigma_center_px", &k2->sigma_center_px, "of cx, cy");
  s.add(p + "calib.intrinsic_distortion", &k2->intrinsic_distortion,
        "intrinsics: radtan k1 k2 p1 p2 estimated too");
  s.add(p + "calib.sigma_radial", &k2->sigma_radial, "prior 1-sigma of k1, k2");
  s.add(p + "calib.sigma_tangential", &k2->sigma_tangential, "of p1, p2");
  s.add(p + "calib.stereo_extrinsic", &k2->stereo_extrinsic,
        "intrinsics: cam1 relative to cam0 estimated too (--mode dsvio: on)");
  s.add(p + "calib.sigma_stereo_rotation_deg", &k2->sigma_stereo_rotation_deg);
  s.add(p + "calib.sigma_stereo_translation_m", &k2->sigma_stereo_translation_m);
}

void addInit(io::ConfigSchema& s, OdometryConfig* c) {
  // Order of the names = enum order (InitMode).
  s.add("init.mode", enumChoice(&c->init, {"static", "groundtruth", "dynamic", "auto"}),
        "first state; groundtruth: the dataset's (evaluation only)");
  estimator::StaticInitConfig* st = &c->static_init;
  std::string p = "init.static.";
  s.add(p + "window_s", &st->window_s, "shortest still period");
  s.add(p + "max_window_s", &st->max_window_s);
  s.add(p + "block_s", &st->block_s, "averaging block against vibration");
  s.add(p + "max_gyro_std_radps", &st->max_gyro_std_radps);
  s.add(p + "max_accel_norm_std_mps2", &st->max_accel_norm_std_mps2);
  s.add(p + "max_gravity_error_mps2", &st->max_gravity_error_mps2);
  s.add(p + "sigma_accel_bias_mps2", &st->sigma_accel_bias_mps2);
  s.add(p + "sigma_velocity_mps", &st->sigma_velocity_mps);
  s.add(p + "sigma_position_m", &st->sigma_position_m);
  s.add(p + "sigma_yaw_rad", &st->sigma_yaw_rad);
  s.add(p + "max_image_motion_px", &c->static_init_images.max_image_motion_px,
        "median feature motion over image_span_frames; 0: IMU alone decides");
  s.add(p + "image_span_frames", &c->static_init_images.span_frames);
  s.add(p + "min_image_features", &c->static_init_images.min_features,
        "frames with fewer tracked features cannot veto");
  GroundTruthInitConfig* g = &c->groundtruth_init;
  p = "init.groundtruth.";
  s.add(p + "velocity_half_window_s", &g->velocity_half_window_s, "without a velocity column");
  s.add(p + "sigma_theta_rad", &g->sigma_theta_rad);
  s.add(p + "sigma_velocity_mps", &g->sigma_velocity_mps);
  s.add(p + "sigma_position_m", &g->sigma_position_m);
  s.add(p + "sigma_gyro_bias_radps", &g->sigma_gyro_bias_radps, "biases from ground truth");
  s.add(p + "sigma_accel_bias_mps2", &g->sigma_accel_bias_mps2);
  s.add(p + "sigma_unknown_gyro_bias_radps", &g->sigma_unknown_gyro_bias_radps, "biases zero");
  s.add(p + "sigma_unknown_accel_bias_mps2", &g->sigma_unknown_accel_bias_mps2);
  estimator::DynamicInitConfig* d = &c->dynamic_init;
  p = "init.dynamic.";
  s.add(p + "window_s", &d->window_s, "frames spanning at least this");
  s.add(p + "max_frame_gap_s", &d->max_frame_gap_s, "a longer gap restarts the window");
  s.add(p + "min_frames", &d->min_frames);
  s.add(p + "min_travel_m", &d->min_travel_m,
        "less motion: refuse; 0: none (the covariance gates decide)");
  s.add(p + "max_gravity_error_mps2", &d->max_gravity_error_mps2, "| |g fit| - g |");
  s.add(p + "max_chi2_per_dof", &d->max_chi2_per_dof);
  s.add(p + "max_tilt_sigma_rad", &d->max_tilt_sigma_rad);
  s.add(p + "max_velocity_sigma_mps", &d->max_velocity_sigma_mps);
  s.add(p + "sigma_accel_bias_prior_mps2", &d->sigma_accel_bias_prior_mps2);
  s.add(p + "sigma_gyro_bias_prior_radps", &d->sigma_gyro_bias_prior_radps);
  s.add(p + "sigma_position_m", &d->sigma_position_m);
  s.add(p + "sigma_yaw_rad", &d->sigma_yaw_rad);
  s.add(p + "covariance_inflation", &d->covariance_inflation);
  s.add(p + "seed", &d->seed, "RANSAC");
  s.add(p + "min_depth_m", &d->min_depth_m);
  s.add(p + "max_depth_m", &d->max_depth_m);
  s.add(p + "max_stereo_error_px", &d->max_stereo_error_px);
  s.add(p + "inlier_threshold_px", &d->inlier_threshold_px);
  s.add(p + "ransac_iterations", &d->ransac_iterations);
  s.add(p + "min_inliers", &d->min_inliers);
}

}  // namespace

std::string toString(InitMode mode) {
  switch (mode) {
    case InitMode::kStatic:
      return "static";
    case InitMode::kGroundTruth:
      return "groundtruth";
    case InitMode::kDynamic:
      return "dynamic";
    case InitMode::kAuto:
      return "auto";
  }
  return "static";
}

Expected<InitMode> parseInitMode(std::string_view name) {
  for (InitMode m :
       {InitMode::kStatic, InitMode::kGroundTruth, InitMode::kDynamic, InitMode::kAuto}) {
    if (name == toString(m)) return m;
  }
  return makeError("--init", "unknown initialization mode '" + std::string(name) +
                                 "' (available: static, groundtruth, dynamic, auto)");
}

std::string toString(Preset preset) {
  switch (preset) {
    case Preset::kSmsckf:
      return "smsckf";
    case Preset::kDsvio:
      return "dsvio";
    case Preset::kPaper:
      return "paper";
  }
  return "smsckf";
}

Expected<Preset> parsePreset(std::string_view name) {
  for (Preset p : {Preset::kSmsckf, Preset::kDsvio, Preset::kPaper}) {
    if (name == toString(p)) return p;
  }
  return makeError("--mode", "unknown mode '" + std::string(name) + "' (smsckf, dsvio, paper)");
}

io::ConfigSchema configSchema(OdometryConfig* c) {
  io::ConfigSchema s;
  s.add("mode", enumChoice(&c->mode, {"smsckf", "dsvio", "paper"}),
        "preset under the keys below (pipeline/presets.hpp)");
  s.add("imu.gravity_mps2", &c->msckf.gravity_mps2);
  s.add("imu.gyroscope_noise_density", &c->imu_noise.gyro_noise_density,
        "null: from the calibration (Kalibr imu.yaml / sensor.yaml)");
  s.add("imu.gyroscope_random_walk", &c->imu_noise.gyro_random_walk);
  s.add("imu.accelerometer_noise_density", &c->imu_noise.accel_noise_density);
  s.add("imu.accelerometer_random_walk", &c->imu_noise.accel_random_walk);
  s.add("imu.noise_from_data", &c->msckf.noise_from_data.enabled,
        "propagation noise measured from the IMU stream, the densities above its floor");
  s.add("imu.noise_window_s", &c->msckf.noise_from_data.window_s);
  s.add("imu.noise_per_axis", &c->msckf.noise_from_data.per_axis,
        "measured densities per IMU axis, else their RMS");
  addEstimator(s, &c->msckf);
  s.add("health.max_position_std_m", &c->health.max_position_std_m, "largest 1-sigma");
  s.add("health.max_frames_without_update", &c->health.max_frames_without_update,
        "starvation reset; 0: off (outages run on the IMU)");
  s.add("health.definiteness_every_frames", &c->health.definiteness_every_frames,
        "full covariance semidefiniteness test every N frames (and after a failed update); "
        "1: every frame");
  addInit(s, c);
  s.add("attitude.mode", enumChoice(&c->attitude.mode, {"off", "cascade", "joint"}),
        "DS-VIO stage-1 coupling");
  s.add("attitude.gate_mps2", &c->attitude.gravity.gate_mps2, "skip | |a_m| - g | above");
  s.add("attitude.motion_sigma_mps2", &c->attitude.gravity.motion_sigma_mps2);
  s.add("attitude.inflation", &c->attitude.gravity.inflation,
        "var += inflation * | |a_m|^2 - g^2 |");
  s.add("attitude.every_n_samples", &c->attitude.gravity.every_n_samples);
  s.add("attitude.window_s", &c->attitude.gravity.window_s,
        "accelerometer mean over this span, noise from its history; 0: every sample");
  s.add("attitude.history_s", &c->attitude.gravity.history_s);
  s.add("attitude.correlation_s", &c->attitude.gravity.correlation_s);
  s.add("attitude.cascade_consistent", &c->attitude.cascade_consistent,
        "cascade: stage 2 conditioned on stage 1's updates");
  s.add("buffer.max_imu_buffer_s", &c->buffer.max_imu_buffer_s);
  s.add("buffer.max_pending_frames", &c->buffer.max_pending_frames);
  s.add(
      "output.recovery_rate_mps", &c->output.max_rate_mps,
      "after an outage the published position glides onto the filter's at most this fast; 0: off");
  s.add("output.recovery_yaw_rate_dps", &c->output.max_yaw_rate_dps,
        "the same for the heading [deg/s]; 0: heading not smoothed");
  addTracker(s, &c->tracker);
  return s;
}

Status checkOdometryConfig(const OdometryConfig& config, const std::string& where) {
  if (!(config.msckf.feature_sigma_px > 0) ||
      !(config.msckf.triangulation.max_reprojection_px > 0)) {
    return makeError(where, "estimator.feature_sigma_px and max_reprojection_px must be positive");
  }
  if (config.health.definiteness_every_frames < 1) {
    return makeError(where, "health.definiteness_every_frames must be at least 1");
  }
  if (!(config.buffer.max_imu_buffer_s > 0) || config.buffer.max_pending_frames < 1) {
    return makeError(where, "buffer.max_imu_buffer_s and max_pending_frames must be positive");
  }
  if (!(config.output.max_rate_mps >= 0) || !(config.output.max_yaw_rate_dps >= 0)) {
    return makeError(where, "output.recovery_rate_mps and recovery_yaw_rate_dps must be >= 0");
  }
  return Status::ok();
}

double meanFocalPx(const StereoRigCalibration& rig) { return 0.5 * (rig.cam0.fx + rig.cam0.fy); }

ImuNoise imuNoiseFor(const ImuNoise& calibrated, const ImuNoiseOverride& override) {
  ImuNoise n = calibrated;
  if (override.gyro_noise_density) n.gyro_noise_density = *override.gyro_noise_density;
  if (override.gyro_random_walk) n.gyro_random_walk = *override.gyro_random_walk;
  if (override.accel_noise_density) n.accel_noise_density = *override.accel_noise_density;
  if (override.accel_random_walk) n.accel_random_walk = *override.accel_random_walk;
  return n;
}

estimator::RigModel rigModelFor(const StereoRigCalibration& rig, const OdometryConfig& config) {
  estimator::RigModel m;
  m.imu_noise = imuNoiseFor(rig.imu_noise, config.imu_noise);
  m.T_C0toI = rig.T_C0toI;
  m.T_C0toC1 = rig.T_C0toC1();
  m.focal_px = meanFocalPx(rig);
  m.cam0 = rig.cam0;
  m.cam1 = rig.cam1;
  m.prior_timeshift_s = nsToSec(rig.timeshift_cam_imu_ns);
  m.max_abs_timeshift_s = config.buffer.max_imu_buffer_s;
  return m;
}

}  // namespace dsvio::pipeline
