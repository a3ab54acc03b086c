# Simulator tests: one binary for the layer, one source per line.
dsvio_test(sim_test
  SOURCES
    render_texture_test.cpp
  DEPS
    dsvio_sim)
