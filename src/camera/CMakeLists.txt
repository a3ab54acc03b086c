dsvio_layer(camera
  SOURCES camera_intrinsics.cpp camera_model.cpp distortion.cpp pinhole_camera.cpp omni_camera.cpp
    double_sphere_camera.cpp eucm_camera.cpp rig_calibration.cpp
  DEPS dsvio_core)
