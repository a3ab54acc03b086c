dsvio_test(pipeline_test
  SOURCES odometry_test.cpp
  DEPS dsvio_pipeline dsvio_sim dsvio_eval dsvio_io)
