# One static library per layer (DESIGN.md §2). A layer links only the layers above it, so a wrong-way
# include fails to link instead of slipping in. `dsvio` is the umbrella target the apps use.
# The layers that read files (the parsers); DSVIO_INNER_CXX_FLAGS applies to all the others.
set(dsvio_parser_layers core camera io ros2bag)
separate_arguments(dsvio_inner_flag_list UNIX_COMMAND "${DSVIO_INNER_CXX_FLAGS}")

function(dsvio_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;DEPS" ${ARGN})
  add_library(dsvio_${name} STATIC ${L_SOURCES})
  target_include_directories(dsvio_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(dsvio_${name} PUBLIC ${L_DEPS} PRIVATE dsvio_warnings)
  if(NOT name IN_LIST dsvio_parser_layers)
    target_compile_options(dsvio_${name} PRIVATE ${dsvio_inner_flag_list})
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(camera)
foreach(layer io faults sim frontend estimator pipeline eval suite ros2bag rosbag)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# Umbrella target for apps, tests and benchmarks. The bag layers are not in it: only the targets
# that read bags link them (the optional rosbag layer brings ROS's shared libraries, ros2bag
# sqlite3, zstd, lz4 and libjpeg).
add_library(dsvio_all INTERFACE)
foreach(layer core camera io faults sim frontend estimator pipeline eval suite)
  if(TARGET dsvio_${layer})
    target_link_libraries(dsvio_all INTERFACE dsvio_${layer})
  endif()
endforeach()
