# The dsvio CLI: one file per subcommand (cmd_<name>.cpp, registered in main.cpp) and the input
# helpers they share.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  file(GLOB DSVIO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_executable(dsvio ${DSVIO_APP_SOURCES})
  target_link_libraries(dsvio PRIVATE dsvio_all CLI11::CLI11 nlohmann_json::nlohmann_json dsvio_warnings)
  if(TARGET dsvio_rosbag)
    target_link_libraries(dsvio PRIVATE dsvio_rosbag)
    target_compile_definitions(dsvio PRIVATE DSVIO_HAVE_ROSBAG=1)
  endif()
endif()
