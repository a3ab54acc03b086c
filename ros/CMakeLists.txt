# The ROS1 node (issue 8): optional, added by src/rosbag/CMakeLists.txt when the bag layer is
# built, and only when roscpp and the nav_msgs/tf2_msgs headers are found as well. Targets:
#   dsvio_node        subscribes to stereo images + IMU, publishes odometry, path, TF, track image
#   dsvio_bag_replay  publishes a bag's topics in time order (a small `rosbag play`)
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
