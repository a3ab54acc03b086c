dsvio_test(core_test SOURCES rotation_test.cpp time_test.cpp status_test.cpp feature_ray_test.cpp DEPS dsvio_core
  LABELS unit)
