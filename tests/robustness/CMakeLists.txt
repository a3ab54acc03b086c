# Robustness: `dsvio corrupt` and `dsvio run` on faulted copies of one rendered sequence
# (RobustnessRun.*, the slow end-to-end tests; scripts/test_sanitizers.sh leaves them out). The fault
# SPEC and filter tests are in tests/faults.
if(TARGET dsvio)
  dsvio_test(robustness_cli_test
    SOURCES
      fault_runs_test.cpp
    DEPS
      dsvio_sim
      dsvio_io
      nlohmann_json::nlohmann_json
    LABELS
      slow
    FIXTURE
      robustness_clean)  # rendered sequences only: no real data needed
  target_compile_definitions(robustness_cli_test PRIVATE DSVIO_EXE="$<TARGET_FILE:dsvio>")
  add_dependencies(robustness_cli_test dsvio)
  # The clean sequence and its run, which every fault run compares to, made as a CTest fixture:
  # CTest then runs other tests beside it instead of holding a slot for each fault run that waits.
  add_test(NAME RobustnessRun.CleanSequenceFixture
           COMMAND robustness_cli_test --gtest_filter=RobustnessRun.CleanSequenceRunsCleanly)
  set_tests_properties(RobustnessRun.CleanSequenceFixture PROPERTIES
                       FIXTURES_SETUP robustness_clean COST 1000 LABELS slow)  # started first
endif()
