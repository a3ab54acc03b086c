# Mirrors src/estimator: one test binary per sub-library, its sources in the folder of that name.
# The synthetic world (analytic trajectory, exact IMU, landmarks, stereo measurements) and the
# runner that drives the estimator over it are a small library shared by the binaries and by
# bench/estimator_bench.
add_library(dsvio_test_sim_world STATIC sim_world.cpp sim_runner.cpp)
target_include_directories(dsvio_test_sim_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dsvio_test_sim_world PUBLIC dsvio_estimator PRIVATE dsvio_warnings)

# One binary per estimator sub-library, named estimator_<folder>[_<kind>]_test: a binary holds tests
# of one label, so a folder's real-data or slow tests get a binary of their own.
function(dsvio_estimator_test part)
  cmake_parse_arguments(E "" "KIND" "SOURCES;DEPS;LABELS" ${ARGN})
  list(TRANSFORM E_SOURCES PREPEND ${part}/)
  set(name estimator_${part}_test)
  if(E_KIND)
    set(name estimator_${part}_${E_KIND}_test)
  endif()
  dsvio_test(${name} SOURCES ${E_SOURCES} DEPS dsvio_test_sim_world ${E_DEPS} LABELS ${E_LABELS})
endfunction()

dsvio_test(estimator_sim_world_test SOURCES sim_world_test.cpp DEPS dsvio_test_sim_world LABELS unit)
dsvio_estimator_test(state SOURCES state_test.cpp LABELS unit)
dsvio_estimator_test(calib SOURCES calib_test.cpp LABELS unit)
dsvio_estimator_test(filter
  SOURCES propagator_test.cpp chi2_test.cpp measurement_test.cpp triangulation_test.cpp
    feature_map_test.cpp health_test.cpp update_budget_test.cpp mono_measurement_test.cpp
    calib_measurement_test.cpp wide_ray_test.cpp innovation_covariance_test.cpp
    stack_compress_test.cpp
  LABELS unit)
dsvio_estimator_test(noise SOURCES imu_noise_meter_test.cpp feature_noise_meter_test.cpp LABELS unit)
dsvio_estimator_test(init SOURCES dynamic_init_test.cpp dynamic_init_filter_test.cpp LABELS unit)
# The static initializer's tests include starts on the real EuRoC IMU streams.
dsvio_estimator_test(init KIND real_data SOURCES static_initializer_test.cpp LABELS real-data)
dsvio_estimator_test(attitude SOURCES attitude_filter_test.cpp gravity_update_test.cpp LABELS unit)
# Stage 1 alone on the simulator's aggressive profile (the sim layer's trajectories and IMU) and on
# EuRoC's real IMU streams (../shared/data/euroc_sensors) against ground truth.
dsvio_test(attitude_aggressive_test SOURCES attitude/attitude_aggressive_test.cpp
  DEPS dsvio_estimator dsvio_sim LABELS unit)
dsvio_test(attitude_real_imu_test SOURCES attitude/attitude_real_imu_test.cpp
  DEPS dsvio_estimator dsvio_io LABELS real-data)
dsvio_estimator_test(clones SOURCES clone_policy_test.cpp keyframe_policy_test.cpp LABELS unit)
# Jacobians and delayed initialization, and a short Monte-Carlo.
dsvio_estimator_test(slam SOURCES slam_landmarks_test.cpp LABELS slow)
dsvio_estimator_test(msckf SOURCES estimator_test.cpp mono_estimator_test.cpp LABELS unit)
# The Monte-Carlo NEES runs of the filter, without and with calibration states.
dsvio_estimator_test(msckf KIND slow SOURCES consistency_test.cpp calib_consistency_test.cpp
    camera_calib_consistency_test.cpp
  LABELS slow)
