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
  DEPS
    dsvio_sim
    dsvio_io
    opencv_imgproc)
