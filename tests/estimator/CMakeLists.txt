dsvio_test(estimator_test
  SOURCES propagator_test.cpp state_test.cpp
  DEPS dsvio_estimator)
