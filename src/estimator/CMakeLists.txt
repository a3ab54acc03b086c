dsvio_layer(estimator
  SOURCES msckf_state.cpp msckf_state_landmarks.cpp ekf_update_isotropic.cpp slam_landmarks.cpp calib_state.cpp calib_jacobians.cpp msckf_estimator_calib.cpp msckf_estimator_slam.cpp propagator.cpp chi2.cpp stereo_measurement.cpp triangulation.cpp feature_map.cpp feature_update.cpp update_budget.cpp
  clone_policy.cpp smsckf_clone_policy.cpp msckf_config.cpp msckf_estimator.cpp
  static_initializer.cpp dynamic_initializer.cpp dynamic_init_vision.cpp dynamic_init_alignment.cpp preintegration.cpp health.cpp attitude_filter.cpp gravity_update.cpp gravity_window.cpp keyframe_clone_policy.cpp imu_noise_meter.cpp feature_noise_meter.cpp
  DEPS dsvio_core)
