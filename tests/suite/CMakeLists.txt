# Suite layer tests: sequences from a replay folder, the render cache, configurations, other
# systems' trajectories scored against a closed form, the tables.
dsvio_test(suite_test
  SOURCES
    suite_sequences_test.cpp
    suite_run_test.cpp
  DEPS
    dsvio_suite
    dsvio_sim
    dsvio_io
  LABELS
    unit)
