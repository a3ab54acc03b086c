# dsvio pipeline configuration for EuRoC-like rigs (752x480 global-shutter stereo at 20 Hz,
# ADIS16448-class IMU at 200 Hz). These are the built-in defaults: `dsvio run` without --config
# uses exactly these values. Copy and edit; keys you leave out take the defaults, unknown keys are
# an error (so a typo never passes silently). Units are in the key names.
#
# IMU noise: Kalibr's continuous-time densities come from the calibration (sensor.yaml or
# imu.yaml); set a value here to override it, null keeps the calibration's.
# `mode` names a preset (smsckf, dsvio, paper; src/pipeline/presets.hpp): it is applied first and
# the other keys of the file go over it, so a file reads as "this preset, with these changes".
# `dsvio run --print-config` writes this file (the defaults) or a --config file merged over them,
# each value not at its default marked with where it came from.
mode: smsckf  # preset under the keys below (pipeline/presets.hpp)
imu:
  gravity_mps2: 9.81
  gyroscope_noise_density: null  # null: from the calibration (Kalibr imu.yaml / sensor.yaml)
  gyroscope_random_walk: null
  accelerometer_noise_density: null
  accelerometer_random_walk: null
  noise_from_data: false  # propagation noise measured from the IMU stream, the densities above its floor
  noise_window_s: 2.0
  noise_per_axis: true  # measured densities per IMU axis, else their RMS
estimator:
  window: 20  # camera clones N
  feature_sigma_px: 1.0  # image noise per coordinate
  feature_noise_from_data: false  # image noise measured from the tracks, 0.25-2x feature_sigma_px
  feature_noise_window_frames: 40
  min_track_length: 3
  max_track_length: 20  # live tracks this long are used; 0: off
  max_update_rows: 500  # row budget of a frame's update; due tracks beyond it wait; 0: none
  slam_features: 0  # long-lived tracks kept as landmarks in the state, at most; 0: none (pure MSCKF)
  observability_constraint: true  # OC-EKF
  chi2_gating: true
  chi2_probability: 0.95
  max_frame_extrapolation_s: 0.02
  max_imu_gap_s: 0.05  # longer gaps are bridged and counted
  clone_policy: smsckf
  smsckf:
    rotation_threshold_rad: 0.2618
    translation_threshold_m: 0.4
    tracking_rate_threshold: 0.5
  keyframe:
    min_parallax_px: 10.0  # mean parallax to the last keyframe (VINS-Mono: 10 px at focal 460)
    min_tracked_features: 50
    compensate_rotation: true
    clones_per_removal: 2
  triangulation:
    min_observations: 2  # clones
    min_parallax_rad: 0.01
    min_depth_m: 0.1
    max_depth_m: 100.0
    max_reprojection_px: 4.58
    max_iterations: 10
  online_calib: none  # estimated in the filter: camera-IMU time shift / cam0 extrinsics / both cameras' intrinsics and the stereo extrinsic / time_extrinsics / all of them
  calib:
    sigma_timeshift_s: 0.005  # prior 1-sigma
    sigma_rotation_deg: 1.0
    sigma_translation_m: 0.01
    max_timeshift_correction_s: 0.05  # beyond: time shift not estimated, prior kept
    rebase_clone_nulls: true  # with extrinsics: clone first estimates follow the extrinsic estimate
    rate_fit_window_s: 0.0  # time column's body rate: a line through the gyro samples of this window; 0: last sample
    sigma_focal_px: 0.5  # intrinsics: prior 1-sigma of fx, fy
    sigma_center_px: 0.5  # of cx, cy
    intrinsic_distortion: false  # intrinsics: radtan k1 k2 p1 p2 estimated too
    sigma_radial: 0.0005  # prior 1-sigma of k1, k2
    sigma_tangential: 5e-05  # of p1, p2
    stereo_extrinsic: false  # intrinsics: cam1 relative to cam0 estimated too (--mode dsvio: on)
    sigma_stereo_rotation_deg: 0.01
    sigma_stereo_translation_m: 0.0001
health:
  max_position_std_m: 2.0  # largest 1-sigma
  max_frames_without_update: 0  # starvation reset; 0: off (outages run on the IMU)
  definiteness_every_frames: 4  # full semidefiniteness test every N frames; 1: every frame
init:
  mode: static  # first state; groundtruth: the dataset's (evaluation only)
  static:
    window_s: 1.0  # shortest still period
    max_window_s: 30.0
    block_s: 0.05  # averaging block against vibration
    max_gyro_std_radps: 0.02
    max_accel_norm_std_mps2: 0.1
    max_gravity_error_mps2: 0.5
    sigma_accel_bias_mps2: 0.1
    sigma_velocity_mps: 0.01
    sigma_position_m: 0.001
    sigma_yaw_rad: 0.001
    max_image_motion_px: 1.5  # median feature motion over image_span_frames; 0: IMU alone decides
    image_span_frames: 5
    min_image_features: 10  # frames with fewer tracked features cannot veto
  groundtruth:
    velocity_half_window_s: 0.025  # without a velocity column
    sigma_theta_rad: 0.005
    sigma_velocity_mps: 0.02
    sigma_position_m: 0.001
    sigma_gyro_bias_radps: 0.002  # biases from ground truth
    sigma_accel_bias_mps2: 0.02
    sigma_unknown_gyro_bias_radps: 0.05  # biases zero
    sigma_unknown_accel_bias_mps2: 0.1
  dynamic:
    window_s: 1.0  # frames spanning at least this
    max_frame_gap_s: 0.2  # a longer gap restarts the window
    min_frames: 5
    min_travel_m: 0.0  # less motion: refuse; 0: none (the covariance gates decide)
    max_gravity_error_mps2: 1.0  # | |g fit| - g |
    max_chi2_per_dof: 100.0
    max_tilt_sigma_rad: 0.035
    max_velocity_sigma_mps: 0.1
    sigma_accel_bias_prior_mps2: 0.05
    sigma_gyro_bias_prior_radps: 0.1
    sigma_position_m: 0.001
    sigma_yaw_rad: 0.001
    covariance_inflation: 1.0
    seed: 1  # RANSAC
    min_depth_m: 0.2
    max_depth_m: 30.0
    max_stereo_error_px: 2.3
    inlier_threshold_px: 2.3
    ransac_iterations: 120
    min_inliers: 15
attitude:
  mode: off  # DS-VIO stage-1 coupling
  gate_mps2: 0.5  # skip | |a_m| - g | above
  motion_sigma_mps2: 0.1
  inflation: 1.0  # var += inflation * | |a_m|^2 - g^2 |
  every_n_samples: 1
  window_s: 0.05  # accelerometer mean over this span, noise from its history; 0: every sample
  history_s: 2.0
  correlation_s: 0.5
  cascade_consistent: true  # cascade: stage 2 conditioned on stage 1's updates
buffer:
  max_imu_buffer_s: 1.0
  max_pending_frames: 20
output:
  recovery_rate_mps: 0.5  # after an outage the published position glides onto the filter's at most this fast; 0: off
  recovery_yaw_rate_dps: 2.0  # the same for the heading [deg/s]; 0: heading not smoothed
tracker:
  grid_rows: 4
  grid_cols: 5
  min_features_per_cell: 7  # thinner cells get detections
  max_features_per_cell: 10
  min_distance_px: 15.0
  border_px: 8.0
  detection_cooldown_frames: 5
  detector: fast
  shi_tomasi_quality: 0.01
  shi_tomasi_min_eigen: 0.0003
  fast_threshold: 15
  pyramid_levels: 3
  predicted_levels: 1
  stereo_tracked_levels: 0
  patch_size_px: 11  # odd
  klt_max_iterations: 30
  klt_epsilon: 0.01  # px
  forward_backward_check: true
  forward_backward_threshold_px: 0.5
  use_gyro_prediction: true
  use_velocity_prediction: true
  refine_rotation: true
  gyro_bias_gain: 0.2
  stereo_seed_depths_m: [5.0, 1.5, 0.6]
  stereo_epipolar_threshold_px: 2.0
  use_ransac: true
  ransac_threshold_px: 1.5
  ransac_max_iterations: 100
  ransac_confidence: 0.995
  ransac_seed: 42
  photometric: match_right_to_left
  clahe_clip_limit: 2.0
  clahe_tiles: 8
  max_track_length: 20  # frames; 0: no limit
