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
  DEPS
    dsvio_camera
    dsvio_core)
