# Robustness (issue 7): fault SPEC parsing and the dataset filter (FaultSpec.*, FaultFilter.*), and
# `dsvio run` on faulted copies of one rendered sequence (RobustnessRun.*: the slow end-to-end
# tests; scripts/test_sanitizers.sh leaves them out by that name).
if(TARGET dsvio)
  dsvio_test(robustness_test
    SOURCES
      faults_spec_test.cpp
      faults_filter_test.cpp
      fault_runs_test.cpp
    DEPS
      dsvio_sim
      dsvio_io
      nlohmann_json::nlohmann_json)
  target_compile_definitions(robustness_test PRIVATE DSVIO_EXE="$<TARGET_FILE:dsvio>")
  add_dependencies(robustness_test dsvio)
endif()
