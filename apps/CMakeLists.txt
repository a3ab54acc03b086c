# The dsvio CLI: one file per subcommand (cmd_<name>.cpp), registered in main.cpp.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  file(GLOB DSVIO_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
  add_executable(dsvio main.cpp ${DSVIO_CMD_SOURCES})
  target_link_libraries(dsvio PRIVATE dsvio_all CLI11::CLI11 nlohmann_json::nlohmann_json dsvio_warnings)
endif()
