# Simulator layer (DESIGN.md §2): ground-truth motion and IMU synthesis (trajectory, profiles,
# imu_synth), textured-scene stereo rendering and the EuRoC ASL writer. One source per line so that
# both halves can add theirs without touching each other's lines.
dsvio_layer(sim
  SOURCES
    trajectory.cpp
    trajectory_fit.cpp
    profiles.cpp
    imu_synth.cpp
    scene.cpp
    texture.cpp
    renderer.cpp
    photometric.cpp
    exposure.cpp
    sensor_model.cpp
    camera_look.cpp
    scene_look.cpp
    asl_writer.cpp
    simulate.cpp
    replay.cpp
    truth_error.cpp
    relief.cpp
    calibration_error.cpp
    imu_vibration.cpp
    vibration_envelope.cpp
  DEPS
    dsvio_io
    dsvio_camera
    dsvio_core
    opencv_core)
# The renderer's 8-lane vectors are internal (-Wpsabi notes do not apply); no FMA contraction, so
# the AVX2 and portable code paths give identical bits.
target_compile_options(dsvio_sim PRIVATE -Wno-psabi -ffp-contract=off)
# sqrt without errno in the renderer and the sensor model, so square roots inline and vectorize
# (same IEEE results).
set_source_files_properties(renderer.cpp sensor_model.cpp PROPERTIES COMPILE_OPTIONS
                            -fno-math-errno)
