dsvio_test(estimator_test
  SOURCES propagator_test.cpp state_test.cpp chi2_test.cpp measurement_test.cpp
    sim_world.cpp sim_world_test.cpp triangulation_test.cpp
  DEPS dsvio_estimator)
