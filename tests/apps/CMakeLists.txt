# End-to-end tests of the dsvio binary: each *_cli_test.cpp runs it through run_cli.hpp and checks
# exit code, stdout, stderr and the files it writes. The runs on real data are in
# *_cli_real_data_test.cpp and the long ones in *_cli_slow_test.cpp: one binary per label.
file(GLOB DSVIO_CLI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cli_test.cpp)
file(GLOB DSVIO_CLI_REAL_DATA_TEST_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*_cli_real_data_test.cpp)
file(GLOB DSVIO_CLI_SLOW_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cli_slow_test.cpp)

function(dsvio_cli_test name)
  dsvio_test(${name} ${ARGN} DEPS dsvio_all nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE DSVIO_EXE="$<TARGET_FILE:dsvio>")
  add_dependencies(${name} dsvio)
endfunction()

if(TARGET dsvio AND DSVIO_CLI_TEST_SOURCES)
  dsvio_cli_test(cli_test SOURCES ${DSVIO_CLI_TEST_SOURCES} LABELS unit)
  dsvio_cli_test(cli_real_data_test SOURCES ${DSVIO_CLI_REAL_DATA_TEST_SOURCES} LABELS real-data)
  # The demo and the ablation smoke run read ../shared/data where it is present (their
  # trajectories), hence real-data too.
  dsvio_cli_test(cli_slow_test SOURCES ${DSVIO_CLI_SLOW_TEST_SOURCES} LABELS slow real-data)
endif()
