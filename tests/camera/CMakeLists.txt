dsvio_test(camera_test SOURCES camera_model_test.cpp camera_families_test.cpp rig_calibration_test.cpp DEPS dsvio_camera
           LABELS unit)
