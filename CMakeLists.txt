cmake_minimum_required(VERSION 3.16)
project(dsvio VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DSVIO_BUILD_TESTS "Build the unit and integration tests" ON)
option(DSVIO_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(DSVIO_WERROR "Treat compiler warnings as errors" OFF)
option(DSVIO_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; scripts/fuzz.sh)" OFF)
# Extra compile flags for the layers behind the parsers (every layer but core, camera and io: they
# work on data those layers checked). scripts/test_sanitizers.sh uses it to leave UBSan's costliest
# pointer checks off there, which halves their sanitizer build.
set(DSVIO_INNER_CXX_FLAGS "" CACHE STRING "Extra compile flags for the layers behind the parsers")
# Instruction set to compile for (-march=VALUE), e.g. x86-64-v3 (AVX2 and FMA: Eigen's products
# run about 1.4x faster) or native. Empty, the default: the compiler's portable baseline, so the
# binary runs on any x86-64 and gives the same trajectory wherever it is built (docs/build.md).
set(DSVIO_MARCH "" CACHE STRING "Instruction set to compile for (-march=VALUE); empty: portable")
if(DSVIO_MARCH)
  add_compile_options(-march=${DSVIO_MARCH})
endif()

# Warnings apply to our targets only (not to the Debian-packaged headers, which are SYSTEM).
add_library(dsvio_warnings INTERFACE)
target_compile_options(dsvio_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                                 -Wold-style-cast -Wcast-align -Woverloaded-virtual)
if(DSVIO_WERROR)
  target_compile_options(dsvio_warnings INTERFACE -Werror)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs video features2d)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(src)
add_subdirectory(apps)
if(DSVIO_FUZZ)
  add_subdirectory(fuzz)
endif()

if(DSVIO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(DSVIO_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
