# Tests of the ROS 2 bag layer: the readers on bytes built by the tests and the writers read back
# (unit), and the CLI on MCAP files written by the public libraries (@mcap/core,
# @foxglove/rosmsg2-serialization), on .db3 files written by the test, and its --mcap output read
# back by the public libraries (slow). The npm packages are installed into the build tree by a
# fixture; without npm or the registry the dependent tests skip with the reason.
find_package(PkgConfig REQUIRED)
pkg_check_modules(DSVIO_TEST_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(DSVIO_TEST_LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)
set(dsvio_ros2bag_test_deps dsvio_ros2bag dsvio_io PkgConfig::DSVIO_TEST_ZSTD
    PkgConfig::DSVIO_TEST_LZ4 SQLite::SQLite3 ZLIB::ZLIB)
dsvio_test(ros2bag_test SOURCES ros2bag_test.cpp DEPS ${dsvio_ros2bag_test_deps} LABELS unit)
dsvio_test(imu_merge_test SOURCES imu_merge_test.cpp DEPS dsvio_ros2bag LABELS unit)
dsvio_test(mcap_writer_test SOURCES mcap_writer_test.cpp DEPS ${dsvio_ros2bag_test_deps} LABELS unit)

set(DSVIO_NPM_PREFIX "${CMAKE_BINARY_DIR}/npm")
add_test(NAME ros2bag_npm_install
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/npm_install.sh ${DSVIO_NPM_PREFIX})
set_tests_properties(ros2bag_npm_install PROPERTIES FIXTURES_SETUP ros2bag_npm LABELS slow)
if(TARGET dsvio)
  dsvio_test(ros2bag_cli_test SOURCES ros2bag_cli_test.cpp
             DEPS ${dsvio_ros2bag_test_deps} dsvio_eval
             LABELS slow FIXTURE ros2bag_npm)
  target_compile_definitions(ros2bag_cli_test PRIVATE
    DSVIO_EXE="$<TARGET_FILE:dsvio>"
    DSVIO_NPM_PREFIX="${DSVIO_NPM_PREFIX}"
    DSVIO_WRITE_MCAP_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/write_mcap.mjs")
  add_dependencies(ros2bag_cli_test dsvio)
  dsvio_test(run_mcap_output_test
             SOURCES run_mcap_output_test.cpp ${PROJECT_SOURCE_DIR}/apps/run_mcap_output.cpp
             DEPS dsvio_all ${dsvio_ros2bag_test_deps} LABELS unit)
  target_include_directories(run_mcap_output_test PRIVATE ${PROJECT_SOURCE_DIR})
  dsvio_test(mcap_output_cli_test SOURCES mcap_output_cli_test.cpp
             DEPS ${dsvio_ros2bag_test_deps} LABELS slow FIXTURE ros2bag_npm)
  target_compile_definitions(mcap_output_cli_test PRIVATE
    DSVIO_EXE="$<TARGET_FILE:dsvio>"
    DSVIO_NPM_PREFIX="${DSVIO_NPM_PREFIX}"
    DSVIO_READ_MCAP_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/read_mcap.mjs")
  add_dependencies(mcap_output_cli_test dsvio)
endif()
