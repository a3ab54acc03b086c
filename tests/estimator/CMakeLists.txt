# The synthetic world (analytic trajectory, exact IMU, landmarks, stereo measurements) is a small
# library so that bench/estimator_bench can drive the estimator with the same data.
add_library(dsvio_test_sim_world STATIC sim_world.cpp)
target_include_directories(dsvio_test_sim_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dsvio_test_sim_world PUBLIC dsvio_estimator PRIVATE dsvio_warnings)

dsvio_test(estimator_test
  SOURCES propagator_test.cpp state_test.cpp chi2_test.cpp measurement_test.cpp
    sim_world_test.cpp triangulation_test.cpp
    sim_runner.cpp estimator_test.cpp clone_policy_test.cpp
    health_test.cpp feature_map_test.cpp
    attitude_filter_test.cpp gravity_update_test.cpp keyframe_policy_test.cpp calib_test.cpp
    update_budget_test.cpp
  DEPS dsvio_estimator dsvio_test_sim_world
  LABELS unit)

# The Monte-Carlo NEES runs of the filter, without and with calibration states.
dsvio_test(estimator_consistency_test
  SOURCES sim_runner.cpp consistency_test.cpp calib_consistency_test.cpp
  DEPS dsvio_estimator dsvio_test_sim_world
  LABELS slow)

# The static initializer, whose tests include starts on the real EuRoC IMU streams.
dsvio_test(static_initializer_test
  SOURCES static_initializer_test.cpp
  DEPS dsvio_estimator dsvio_test_sim_world
  LABELS real-data)

# The motion initializer (issue 6) in its own target: quick to build and run alone.
dsvio_test(dynamic_init_test
  SOURCES dynamic_init_test.cpp dynamic_init_filter_test.cpp sim_runner.cpp
  DEPS dsvio_estimator dsvio_test_sim_world
  LABELS unit)

# Stage 1 alone on the simulator's aggressive profile (needs the sim layer's trajectories and IMU).
dsvio_test(attitude_aggressive_test
  SOURCES attitude_aggressive_test.cpp
  DEPS dsvio_estimator dsvio_sim
  LABELS unit)

# Stage 1 alone on EuRoC's real IMU streams (../shared/data/euroc_sensors) against ground truth.
dsvio_test(attitude_real_imu_test
  SOURCES attitude_real_imu_test.cpp
  DEPS dsvio_estimator dsvio_io
  LABELS real-data)

# The IMU noise meter (issue 13): closed forms on synthetic white noise under motion.
dsvio_test(imu_noise_meter_test
  SOURCES imu_noise_meter_test.cpp
  DEPS dsvio_estimator
  LABELS unit)

# The image-noise meter (issue 13): synthetic residuals, and in the filter on the simulated world.
dsvio_test(feature_noise_meter_test
  SOURCES feature_noise_meter_test.cpp sim_runner.cpp
  DEPS dsvio_estimator dsvio_test_sim_world
  LABELS unit)

# SLAM landmarks in the state (issue 13): Jacobians, delayed initialization, a short Monte-Carlo.
dsvio_test(slam_landmarks_test
  SOURCES slam_landmarks_test.cpp sim_runner.cpp
  DEPS dsvio_estimator dsvio_test_sim_world
  LABELS slow)
