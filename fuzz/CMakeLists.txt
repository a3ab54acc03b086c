# libFuzzer targets for the parsers (issue 7): CSV, YAML (EuRoC sensor.yaml, Kalibr, pipeline
# config) and TUM readers. Built with -DDSVIO_FUZZ=ON and clang (src/CMakeLists.txt then
# instruments the layers they reach for coverage); scripts/fuzz.sh builds and runs them. Seed inputs are
# in fuzz/corpus/<target>/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "DSVIO_FUZZ needs clang (libFuzzer): fuzz targets skipped")
  return()
endif()
foreach(target csv yaml tum)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${target} PRIVATE dsvio_io dsvio_warnings)
endforeach()
target_link_libraries(fuzz_yaml PRIVATE dsvio_pipeline)
