dsvio_test(frontend_test
  SOURCES
    tracker_config_test.cpp
    two_point_ransac_test.cpp
    gyro_prediction_test.cpp
    geometry_test.cpp
    photometric_test.cpp
    right_camera_check_test.cpp
    grid_detector_test.cpp
    track_scoring_test.cpp
    epipolar_field_test.cpp
    stereo_tracker_test.cpp
    stereo_tracker_robustness_test.cpp
    wide_ray_geometry_test.cpp
  DEPS dsvio_frontend
  LABELS unit)

# Real EuRoC data through the io layer (skips when the data is absent).
if(TARGET dsvio_io)
  dsvio_test(frontend_real_data_test SOURCES real_data_test.cpp DEPS dsvio_frontend dsvio_io
             LABELS real-data)
endif()

# Rendered sequences from the simulator (test-only dependency; the library never uses sim): the
# accuracy runs over whole rendered flights.
if(TARGET dsvio_sim AND TARGET dsvio_io)
  dsvio_test(frontend_sim_test SOURCES sim_render_test.cpp DEPS dsvio_frontend dsvio_sim dsvio_io
             LABELS slow)
endif()
