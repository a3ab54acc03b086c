# libFuzzer targets for the parsers: CSV, YAML (EuRoC sensor.yaml, Kalibr, pipeline
# config), TUM and PNG readers, and ROS 2 MCAP bags (records, chunks, CDR, images). Built with -DDSVIO_FUZZ=ON and clang; scripts/fuzz.sh builds and runs
# them. Seed inputs are in fuzz/corpus/<target>/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "DSVIO_FUZZ needs clang (libFuzzer): fuzz targets skipped")
  return()
endif()
foreach(target csv yaml tum png mcap)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${target} PRIVATE dsvio_io dsvio_warnings)
endforeach()
target_link_libraries(fuzz_yaml PRIVATE dsvio_pipeline)
target_link_libraries(fuzz_mcap PRIVATE dsvio_ros2bag)
# libFuzzer's coverage only in the layers the targets parse with: elsewhere it slows the sanitizer
# build and, under ASan, the estimator's tests several-fold.
foreach(layer core camera io pipeline ros2bag)
  target_compile_options(dsvio_${layer} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()
