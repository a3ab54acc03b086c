# Optional ROS1 bag layer: reads and writes ROS1 bags with Debian's librosbag-storage-dev,
# without a ROS master. Built only when the bag libraries and the sensor_msgs headers are found; a
# machine without ROS builds everything else unchanged. Users test DSVIO_HAVE_ROSBAG (PUBLIC).
#
# -DDSVIO_WITH_ROS=OFF leaves it out even where ROS is installed (e.g. sanitizer builds: the ROS
# libraries are not instrumented).
#
# Our headers are "rosbag/bag_*.hpp": src/ comes before /usr/include, so no file here may share a
# name with ROS's own <rosbag/*.h> (bag.h, view.h, query.h, ...).
#
# Debian's catkin CMake configs pull in ament's Python helpers and rosbag_storage.pc requires a
# pluginlib.pc Debian does not ship, so the headers and libraries are located directly.
option(DSVIO_WITH_ROS "Build the optional ROS1 layer (src/rosbag, ros/) when ROS is found" ON)
if(NOT DSVIO_WITH_ROS)
  message(STATUS "dsvio: ROS bag support off (DSVIO_WITH_ROS=OFF)")
  return()
endif()
find_path(DSVIO_ROSBAG_INCLUDE_DIR rosbag/bag.h)
find_path(DSVIO_SENSOR_MSGS_INCLUDE_DIR sensor_msgs/Image.h)
find_path(DSVIO_PLUGINLIB_INCLUDE_DIR pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
find_path(DSVIO_CLASS_LOADER_INCLUDE_DIR class_loader/class_loader.hpp PATH_SUFFIXES class_loader)
find_path(DSVIO_RCPPUTILS_INCLUDE_DIR rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
find_path(DSVIO_RCUTILS_INCLUDE_DIR rcutils/types.h PATH_SUFFIXES rcutils)
find_path(DSVIO_AMENT_INDEX_INCLUDE_DIR ament_index_cpp/get_package_prefix.hpp
          PATH_SUFFIXES ament_index_cpp)
find_library(DSVIO_ROSBAG_STORAGE_LIBRARY rosbag_storage)
find_library(DSVIO_ROSCPP_SERIALIZATION_LIBRARY roscpp_serialization)
find_library(DSVIO_ROSTIME_LIBRARY rostime)
find_library(DSVIO_CPP_COMMON_LIBRARY cpp_common)
find_library(DSVIO_CONSOLE_BRIDGE_LIBRARY console_bridge)
mark_as_advanced(DSVIO_ROSBAG_INCLUDE_DIR DSVIO_AMENT_INDEX_INCLUDE_DIR DSVIO_SENSOR_MSGS_INCLUDE_DIR DSVIO_PLUGINLIB_INCLUDE_DIR
                 DSVIO_CLASS_LOADER_INCLUDE_DIR DSVIO_RCPPUTILS_INCLUDE_DIR DSVIO_RCUTILS_INCLUDE_DIR
                 DSVIO_ROSBAG_STORAGE_LIBRARY DSVIO_ROSCPP_SERIALIZATION_LIBRARY DSVIO_ROSTIME_LIBRARY
                 DSVIO_CPP_COMMON_LIBRARY DSVIO_CONSOLE_BRIDGE_LIBRARY)

set(_dsvio_rosbag_needed
    DSVIO_ROSBAG_INCLUDE_DIR DSVIO_SENSOR_MSGS_INCLUDE_DIR DSVIO_PLUGINLIB_INCLUDE_DIR
    DSVIO_CLASS_LOADER_INCLUDE_DIR DSVIO_RCPPUTILS_INCLUDE_DIR DSVIO_RCUTILS_INCLUDE_DIR
    DSVIO_AMENT_INDEX_INCLUDE_DIR DSVIO_ROSBAG_STORAGE_LIBRARY DSVIO_ROSCPP_SERIALIZATION_LIBRARY DSVIO_ROSTIME_LIBRARY
    DSVIO_CPP_COMMON_LIBRARY DSVIO_CONSOLE_BRIDGE_LIBRARY)
foreach(var ${_dsvio_rosbag_needed})
  if(NOT ${var})
    message(STATUS "dsvio: ROS bag support off (${var} not found; see scripts/install_deps.sh)")
    return()
  endif()
endforeach()
message(STATUS "dsvio: ROS bag support on (${DSVIO_ROSBAG_STORAGE_LIBRARY})")

# The ROS headers and libraries as one target (SYSTEM: their warnings are not ours).
add_library(dsvio_ros1_bag_deps INTERFACE)
target_include_directories(dsvio_ros1_bag_deps SYSTEM INTERFACE
  ${DSVIO_ROSBAG_INCLUDE_DIR} ${DSVIO_SENSOR_MSGS_INCLUDE_DIR} ${DSVIO_PLUGINLIB_INCLUDE_DIR}
  ${DSVIO_CLASS_LOADER_INCLUDE_DIR} ${DSVIO_RCPPUTILS_INCLUDE_DIR} ${DSVIO_RCUTILS_INCLUDE_DIR}
  ${DSVIO_AMENT_INDEX_INCLUDE_DIR})
target_link_libraries(dsvio_ros1_bag_deps INTERFACE
  ${DSVIO_ROSBAG_STORAGE_LIBRARY} ${DSVIO_ROSCPP_SERIALIZATION_LIBRARY} ${DSVIO_ROSTIME_LIBRARY}
  ${DSVIO_CPP_COMMON_LIBRARY} ${DSVIO_CONSOLE_BRIDGE_LIBRARY})

dsvio_layer(rosbag
  SOURCES bag_file.cpp bag_messages.cpp bag_sequence.cpp bag_writer.cpp
  DEPS dsvio_io dsvio_camera dsvio_core)
# PRIVATE: no ROS header appears in this layer's public headers.
target_link_libraries(dsvio_rosbag PRIVATE dsvio_ros1_bag_deps)
target_compile_definitions(dsvio_rosbag PUBLIC DSVIO_HAVE_ROSBAG=1)

# The ROS1 node (ros/) needs roscpp and the nav_msgs/tf2_msgs headers on top.
option(DSVIO_BUILD_ROS_NODE "Build the ROS1 node in ros/ when roscpp is found" ON)
if(DSVIO_BUILD_ROS_NODE AND EXISTS ${PROJECT_SOURCE_DIR}/ros/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/ros ${CMAKE_BINARY_DIR}/ros)
endif()
