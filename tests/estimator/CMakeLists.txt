dsvio_test(estimator_test
  SOURCES propagator_test.cpp state_test.cpp chi2_test.cpp measurement_test.cpp
    sim_world.cpp sim_world_test.cpp triangulation_test.cpp
    sim_runner.cpp estimator_test.cpp consistency_test.cpp clone_policy_test.cpp
    static_initializer_test.cpp health_test.cpp feature_map_test.cpp
  DEPS dsvio_estimator)
