dsvio_layer(camera
  SOURCES camera_model.cpp rig_calibration.cpp
  DEPS dsvio_core)
