# Test layout mirrors src/: tests/<layer>/*_test.cpp. dsvio_test() builds one GoogleTest binary and
# registers each TEST with CTest (gtest_discover_tests).
include(GoogleTest)

# Real EuRoC subsets are unpacked once into the build tree by a CTest fixture; tests that need them
# read DSVIO_EUROC_DIR and skip with a message when ../shared is absent.
set(DSVIO_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared real data")
# A second build tree can point at the first one's copy (scripts/test_sanitizers.sh does in CI).
set(DSVIO_TEST_EUROC_DIR "${CMAKE_BINARY_DIR}/test_data/euroc" CACHE PATH "Where the tests' unpacked EuRoC subsets go")
add_test(NAME unpack_euroc_subsets
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/unpack_test_data.sh ${DSVIO_SHARED_DATA_DIR} ${DSVIO_TEST_EUROC_DIR})
set_tests_properties(unpack_euroc_subsets PROPERTIES FIXTURES_SETUP euroc_data COST 2000 LABELS real-data)

add_library(dsvio_test_common INTERFACE)
target_include_directories(dsvio_test_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
# Not OpenCV's imgcodecs: its ~140 shared libraries (GDAL...) would be mapped by every test
# process at start, 0.1-0.2 s each over some 900 processes in CI. Fixtures write PNGs with
# io/png_codec; only png_codec_test links imgcodecs, to compare with it.
target_link_libraries(dsvio_test_common INTERFACE GTest::gtest GTest::gtest_main Eigen3::Eigen)

# Flags for the test binaries' own sources only: scripts/test_sanitizers.sh keeps UBSan on the
# library and leaves it off the test code, where it nearly doubles clang's compile time.
set(DSVIO_TEST_CXX_FLAGS "" CACHE STRING "Extra compile flags for the test sources only")
separate_arguments(DSVIO_TEST_CXX_FLAG_LIST UNIX_COMMAND "${DSVIO_TEST_CXX_FLAGS}")

# The test binaries' sources compile in batches, each batch as one unit (CMake's unity build): they
# share heavy headers (GoogleTest, Eigen, OpenCV) that are then parsed once per batch instead of once
# per file, which takes minutes off CI's two builds. Batches of 12 rather than 6 take a sixth off
# the estimator tests' compile (45 against 53 CPU-s). File-local names must therefore not clash
# between the test files of one binary. OFF compiles file by file.
option(DSVIO_TEST_UNITY_BUILD "Compile each test binary's sources in unity batches" ON)

# LABELS: the binary's CTest labels, at least one of
#   unit       fast (well under 5 s a test) and no real data: `ctest -L unit` is the quick check;
#   real-data  reads ../shared/data (the unpacked EuRoC subsets, the real sensor streams or the
#              ground-truth trajectories) and skips where it is absent;
#   slow       5 s or more a test (end-to-end runs, Monte-Carlo, long renders).
# Labels are per binary (gtest_discover_tests sets properties per binary), so a binary holds tests
# of one kind only. FIXTURE: the CTest fixture the binary's tests need (one: discovery cannot pass a
# list), by default the unpacked real data for a real-data binary and none for the others.
set(dsvio_test_labels unit real-data slow)
function(dsvio_test name)
  cmake_parse_arguments(T "" "FIXTURE" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT T_LABELS)
    message(FATAL_ERROR "dsvio_test(${name}): LABELS missing (one or more of ${dsvio_test_labels})")
  endif()
  foreach(label IN LISTS T_LABELS)
    if(NOT label IN_LIST dsvio_test_labels)
      message(FATAL_ERROR "dsvio_test(${name}): unknown label '${label}' (${dsvio_test_labels})")
    endif()
  endforeach()
  if(NOT T_FIXTURE AND "real-data" IN_LIST T_LABELS)
    set(T_FIXTURE euroc_data)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE dsvio_test_common dsvio_warnings ${T_DEPS})
  target_compile_options(${name} PRIVATE ${DSVIO_TEST_CXX_FLAG_LIST})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ${DSVIO_TEST_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 12)
  # Paths are compiled in (gtest_discover_tests cannot pass a list of environment variables); the
  # environment variables of the same names override them.
  target_compile_definitions(${name} PRIVATE
    DSVIO_TEST_EUROC_DIR="${DSVIO_TEST_EUROC_DIR}"
    DSVIO_TEST_SHARED_DATA_DIR="${DSVIO_SHARED_DATA_DIR}"
    DSVIO_TEST_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # DISCOVERY_TIMEOUT is an argument of gtest_discover_tests, not a test property: given after
  # PROPERTIES it swallowed the fixture, and the tests ran without their set-up.
  if(T_FIXTURE)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED ${T_FIXTURE})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
  # The labels are set by a CTest script that runs after the discovered tests' one: a list value
  # does not survive gtest_discover_tests' PROPERTIES (it is split into separate arguments).
  set(label_script ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(GENERATE OUTPUT ${label_script} CONTENT
    "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS [==[${T_LABELS}]==])\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${label_script})
endfunction()

add_subdirectory(core)
add_subdirectory(camera)
foreach(layer io faults sim frontend estimator pipeline eval suite apps robustness ros2bag rosbag)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
