dsvio_layer(estimator
  SOURCES msckf_state.cpp propagator.cpp
  DEPS dsvio_core)
