# Tests of the optional ROS1 layer (built only with it): the bag reader/writer, the CLI's --bag
# paths and, when the node is built, the node against roscore on loopback.
if(NOT TARGET dsvio_rosbag)
  return()
endif()
dsvio_test(rosbag_test SOURCES bag_sequence_test.cpp DEPS dsvio_rosbag dsvio_io dsvio_ros1_bag_deps
           LABELS unit)

# The CLI's --bag paths (they need the dsvio binary), on rendered sequences and on real data.
if(TARGET dsvio)
  foreach(kind "rosbag_cli_test;bag_cli_test.cpp;unit"
               "rosbag_cli_real_data_test;bag_cli_real_data_test.cpp;real-data")
    list(GET kind 0 name)
    list(GET kind 1 source)
    list(GET kind 2 label)
    dsvio_test(${name} SOURCES ${source} LABELS ${label}
               DEPS dsvio_rosbag dsvio_io dsvio_ros1_bag_deps nlohmann_json::nlohmann_json)
    target_compile_definitions(${name} PRIVATE DSVIO_EXE="$<TARGET_FILE:dsvio>"
                                               DSVIO_ROS_CONFIG_DIR="${PROJECT_SOURCE_DIR}/ros/config")
    add_dependencies(${name} dsvio)
  endforeach()
endif()

# The node's message conversions.
if(TARGET dsvio_ros1)
  dsvio_test(rosbag_ros_outputs_test SOURCES ros_outputs_test.cpp DEPS dsvio_ros1 LABELS unit)
endif()

# The node against roscore on loopback (skips without roscore).
if(TARGET dsvio_node AND TARGET dsvio)
  dsvio_test(rosbag_node_test SOURCES node_test.cpp DEPS dsvio_ros1 LABELS slow)
  target_compile_definitions(rosbag_node_test PRIVATE DSVIO_EXE="$<TARGET_FILE:dsvio>"
                                                      DSVIO_NODE_EXE="$<TARGET_FILE:dsvio_node>")
  add_dependencies(rosbag_node_test dsvio dsvio_node)
endif()
