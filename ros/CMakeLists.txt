# The ROS1 tools: optional, added by src/rosbag/CMakeLists.txt when the bag layer is
# built. Targets:
#   dsvio_asl_to_bag  EuRoC ASL folder -> ROS1 bag (needs only the bag layer)
#   dsvio_node        subscribes to stereo images + IMU, publishes odometry, path, TF, track image
#   dsvio_bag_replay  publishes a bag's topics in time order (a small `rosbag play`)
# The last two need roscpp and the nav_msgs/tf2_msgs headers as well.
add_executable(dsvio_asl_to_bag asl_to_bag.cpp)
target_link_libraries(dsvio_asl_to_bag PRIVATE dsvio_rosbag dsvio_io dsvio_warnings)

find_path(DSVIO_ROSCPP_INCLUDE_DIR ros/ros.h)
find_path(DSVIO_NAV_MSGS_INCLUDE_DIR nav_msgs/Odometry.h)
find_path(DSVIO_TF2_MSGS_INCLUDE_DIR tf2_msgs/TFMessage.h)
find_library(DSVIO_ROSCPP_LIBRARY roscpp)
find_library(DSVIO_ROSCONSOLE_LIBRARY rosconsole)
find_library(DSVIO_XMLRPCPP_LIBRARY xmlrpcpp)
find_package(Boost QUIET COMPONENTS system thread chrono)
mark_as_advanced(DSVIO_ROSCPP_INCLUDE_DIR DSVIO_NAV_MSGS_INCLUDE_DIR DSVIO_TF2_MSGS_INCLUDE_DIR
                 DSVIO_ROSCPP_LIBRARY DSVIO_ROSCONSOLE_LIBRARY DSVIO_XMLRPCPP_LIBRARY)
foreach(var DSVIO_ROSCPP_INCLUDE_DIR DSVIO_NAV_MSGS_INCLUDE_DIR DSVIO_TF2_MSGS_INCLUDE_DIR
            DSVIO_ROSCPP_LIBRARY DSVIO_ROSCONSOLE_LIBRARY DSVIO_XMLRPCPP_LIBRARY Boost_FOUND)
  if(NOT ${var})
    message(STATUS "dsvio: ROS node off (${var} not found; see scripts/install_deps.sh)")
    return()
  endif()
endforeach()
message(STATUS "dsvio: ROS node on (${DSVIO_ROSCPP_LIBRARY})")

add_library(dsvio_ros1_node_deps INTERFACE)
target_include_directories(dsvio_ros1_node_deps SYSTEM INTERFACE
  ${DSVIO_ROSCPP_INCLUDE_DIR} ${DSVIO_NAV_MSGS_INCLUDE_DIR} ${DSVIO_TF2_MSGS_INCLUDE_DIR})
target_link_libraries(dsvio_ros1_node_deps INTERFACE
  dsvio_ros1_bag_deps ${DSVIO_ROSCPP_LIBRARY} ${DSVIO_ROSCONSOLE_LIBRARY} ${DSVIO_XMLRPCPP_LIBRARY}
  Boost::system Boost::thread Boost::chrono)

# ROS-side code shared by the two executables and the node's test.
add_library(dsvio_ros1 STATIC odometry_node.cpp ros_outputs.cpp bag_replay.cpp)
target_include_directories(dsvio_ros1 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dsvio_ros1 PUBLIC dsvio_pipeline dsvio_rosbag dsvio_io dsvio_ros1_node_deps
                                        opencv_imgproc PRIVATE dsvio_warnings)

add_executable(dsvio_node dsvio_node.cpp)
target_link_libraries(dsvio_node PRIVATE dsvio_ros1 dsvio_warnings)
add_executable(dsvio_bag_replay bag_replay_main.cpp)
target_link_libraries(dsvio_bag_replay PRIVATE dsvio_ros1 dsvio_warnings)

# A ROS package folder in the build tree for roslaunch: package.xml, the launch files (with this
# checkout's paths filled in) and links to the executables.
set(DSVIO_ROS_PACKAGE_DIR ${CMAKE_BINARY_DIR}/ros_package/dsvio)
set(DSVIO_SOURCE_DIR ${PROJECT_SOURCE_DIR})
set(DSVIO_ROS_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
configure_file(package.xml ${DSVIO_ROS_PACKAGE_DIR}/package.xml COPYONLY)
configure_file(launch/euroc.launch.in ${DSVIO_ROS_PACKAGE_DIR}/launch/euroc.launch @ONLY)
foreach(exe dsvio_node dsvio_bag_replay)
  add_custom_command(TARGET ${exe} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:${exe}> ${DSVIO_ROS_PACKAGE_DIR}/${exe})
endforeach()
