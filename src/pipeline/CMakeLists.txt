# Pipeline layer (DESIGN.md §2): Odometry buffers and time-orders IMU and frames and runs the
# frontend, then the estimator; the estimator presets and the precedence of a run's settings
# (presets, run_config). It parses no files (the config schema is read by io).
dsvio_layer(pipeline
  SOURCES attitude_coupling.cpp odometry_config.cpp groundtruth_init.cpp odometry.cpp frame_modes.cpp reset_anchor.cpp imu_rate_pose.cpp output_continuity.cpp visual_stillness.cpp
    refined_calibration.cpp calibration_warnings.cpp sequence_feed.cpp presets.cpp run_config.cpp
  DEPS dsvio_frontend dsvio_estimator dsvio_io dsvio_camera dsvio_core)
