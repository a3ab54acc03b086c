# Robustness (issue 7). robustness_test: fault SPEC parsing and the dataset filter (FaultSpec.*,
# FaultFilter.*; the sim library only). robustness_cli_test: `dsvio corrupt` and `dsvio run` on
# faulted copies of one rendered sequence (RobustnessRun.*, the slow end-to-end tests;
# scripts/test_sanitizers.sh leaves them out).
dsvio_test(robustness_test
  SOURCES
    faults_spec_test.cpp
    faults_filter_test.cpp
  DEPS
    dsvio_sim
    dsvio_io)
if(TARGET dsvio)
  dsvio_test(robustness_cli_test
    SOURCES
      fault_runs_test.cpp
    DEPS
      dsvio_sim
      dsvio_io
      nlohmann_json::nlohmann_json)
  target_compile_definitions(robustness_cli_test PRIVATE DSVIO_EXE="$<TARGET_FILE:dsvio>")
  add_dependencies(robustness_cli_test dsvio)
endif()
