# Simulator tests: one binary for the layer, one source per line.
dsvio_test(sim_test
  SOURCES
    trajectory_test.cpp
    imu_synth_test.cpp
    profiles_test.cpp
    render_texture_test.cpp
    render_scene_test.cpp
    render_camera_test.cpp
    render_photometric_test.cpp
    render_blur_test.cpp
    render_look_test.cpp
    asl_writer_test.cpp
    simulate_test.cpp
    replay_test.cpp
    calibration_error_test.cpp
    imu_vibration_test.cpp
    vibration_envelope_test.cpp
    truth_error_test.cpp
    relief_test.cpp
  DEPS
    dsvio_sim
    dsvio_io
    opencv_imgproc
  LABELS
    unit)

# The simulator on real trajectories and sensor streams from ../shared/data.
dsvio_test(sim_real_data_test
  SOURCES
    real_data_test.cpp
  DEPS
    dsvio_sim
    dsvio_io
  LABELS
    real-data)

# The bias random walk's statistics over long synthesized streams.
dsvio_test(sim_slow_test
  SOURCES
    imu_random_walk_test.cpp
  DEPS
    dsvio_sim
  LABELS
    slow)
