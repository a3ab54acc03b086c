dsvio_layer(estimator
  SOURCES msckf_state.cpp propagator.cpp chi2.cpp stereo_measurement.cpp triangulation.cpp feature_map.cpp feature_update.cpp
  DEPS dsvio_core)
