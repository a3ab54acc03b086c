# The dsvio CLI: one file per subcommand (cmd_<name>.cpp, registered in main.cpp) and the input
# helpers they share.
#
# With the optional ROS bag layer there are two binaries from the same sources: `dsvio` without ROS
# (a run on an ASL folder maps only what it needs: no ROS or boost libraries) and `dsvio-bag` with
# it. `dsvio ... --bag FILE.bag` re-executes itself as the `dsvio-bag` beside it (main.cpp), so users
# only ever call `dsvio`; ROS 2 bags (src/ros2bag, no ROS libraries) are read by both. The files whose code depends on DSVIO_HAVE_ROSBAG are compiled for each.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  file(GLOB DSVIO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  set(DSVIO_APP_BAG_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bag_input.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/cmd_info.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/cmd_sim.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  list(REMOVE_ITEM DSVIO_APP_SOURCES ${DSVIO_APP_BAG_SOURCES})
  add_library(dsvio_app_common OBJECT ${DSVIO_APP_SOURCES})
  target_link_libraries(dsvio_app_common PUBLIC dsvio_all CLI11::CLI11 nlohmann_json::nlohmann_json
                                         PRIVATE dsvio_warnings)

  add_executable(dsvio ${DSVIO_APP_BAG_SOURCES})
  target_link_libraries(dsvio PRIVATE dsvio_app_common dsvio_ros2bag dsvio_warnings)
  if(TARGET dsvio_rosbag)
    add_executable(dsvio-bag ${DSVIO_APP_BAG_SOURCES})
    target_link_libraries(dsvio-bag PRIVATE dsvio_app_common dsvio_rosbag dsvio_ros2bag
                                            dsvio_warnings)
    target_compile_definitions(dsvio-bag PRIVATE DSVIO_HAVE_ROSBAG=1)
    target_compile_definitions(dsvio PRIVATE DSVIO_BAG_HELPER="dsvio-bag")
    add_dependencies(dsvio dsvio-bag)  # whoever builds dsvio gets --bag working
  endif()
endif()
