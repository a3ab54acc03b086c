# End-to-end tests of the dsvio binary: each *_cli_test.cpp runs it through run_cli.hpp and checks
# exit code, stdout, stderr and the files it writes.
file(GLOB DSVIO_CLI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cli_test.cpp)
if(TARGET dsvio AND DSVIO_CLI_TEST_SOURCES)
  dsvio_test(cli_test SOURCES ${DSVIO_CLI_TEST_SOURCES} DEPS dsvio_all nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_test PRIVATE DSVIO_EXE="$<TARGET_FILE:dsvio>")
  add_dependencies(cli_test dsvio)
endif()
