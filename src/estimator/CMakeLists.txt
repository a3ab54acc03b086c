# The estimator layer in sub-libraries, one per folder; each links only the ones it builds on:
#   state                      the error state: typed variables, the covariance, updates
#   calib    -> state          online calibration: time shift, cam0 extrinsics, the cameras' intrinsics
#                              and stereo extrinsic as variables
#   filter   -> state, camera  propagation, measurements (with the cameras' calibration states),
#                              triangulation, feature updates, health
#   noise                      noise meters (IMU stream, feature tracks)
#   init     -> state          static and in-motion initialization
#   attitude -> state          DS-VIO stage 1 and its gravity measurement
#   clones   -> filter         clone removal policies
#   slam     -> filter         SLAM landmarks as variables
#   msckf    -> all above but init: the stage-2 estimator and the link between the stages
# `dsvio_estimator` is the whole layer, for the layers below it.
function(dsvio_estimator_part name)
  cmake_parse_arguments(P "" "" "SOURCES;DEPS" ${ARGN})
  list(TRANSFORM P_SOURCES PREPEND ${name}/)
  dsvio_layer(estimator_${name} SOURCES ${P_SOURCES} DEPS ${P_DEPS})
endfunction()

dsvio_estimator_part(state
  SOURCES state_covariance.cpp state_covariance_isotropic.cpp msckf_state.cpp
  DEPS dsvio_core)
dsvio_estimator_part(calib
  SOURCES calib_state.cpp calib_jacobians.cpp online_calibration.cpp camera_calibration.cpp
  DEPS dsvio_estimator_state)
dsvio_estimator_part(filter
  SOURCES propagator.cpp stereo_measurement.cpp mono_measurement.cpp triangulation.cpp feature_map.cpp feature_update.cpp
    innovation_covariance.cpp update_budget.cpp chi2.cpp health.cpp calib_measurement.cpp
  DEPS dsvio_estimator_state dsvio_camera)
dsvio_estimator_part(noise
  SOURCES imu_noise_meter.cpp feature_noise_meter.cpp
  DEPS dsvio_core)
dsvio_estimator_part(init
  SOURCES static_initializer.cpp dynamic_initializer.cpp dynamic_init_vision.cpp
    dynamic_init_alignment.cpp preintegration.cpp
  DEPS dsvio_estimator_state)
dsvio_estimator_part(attitude
  SOURCES attitude_filter.cpp gravity_update.cpp gravity_window.cpp
  DEPS dsvio_estimator_state)
dsvio_estimator_part(clones
  SOURCES clone_policy.cpp smsckf_clone_policy.cpp keyframe_clone_policy.cpp
  DEPS dsvio_estimator_filter)
dsvio_estimator_part(slam
  SOURCES slam_landmarks.cpp landmark_init.cpp
  DEPS dsvio_estimator_filter)
dsvio_estimator_part(msckf
  SOURCES msckf_config.cpp rig_model.cpp msckf_estimator.cpp msckf_estimator_calib.cpp
    msckf_estimator_slam.cpp stage_link.cpp
  DEPS dsvio_estimator_attitude dsvio_estimator_calib dsvio_estimator_clones dsvio_estimator_noise
    dsvio_estimator_slam)

add_library(dsvio_estimator INTERFACE)
target_link_libraries(dsvio_estimator INTERFACE dsvio_estimator_msckf dsvio_estimator_init)
