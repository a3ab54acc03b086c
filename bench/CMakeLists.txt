# Google Benchmark targets, one per layer that has hot code. Run them from the build folder;
# figures go in docs/, never into test assertions.
file(GLOB DSVIO_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${DSVIO_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  # The estimator benchmark runs on the tests' synthetic world, so it needs the tests.
  if(name STREQUAL "estimator_bench" AND NOT TARGET dsvio_test_sim_world)
    continue()
  endif()
  add_executable(${name} ${src})
  # opencv_imgcodecs: the PNG benchmarks compare against OpenCV (the library uses libpng).
  target_link_libraries(${name} PRIVATE dsvio_all benchmark::benchmark benchmark::benchmark_main dsvio_warnings
                                        opencv_imgcodecs)
endforeach()
if(TARGET estimator_bench)
  target_link_libraries(estimator_bench PRIVATE dsvio_test_sim_world)
endif()
