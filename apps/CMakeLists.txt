# The jamscope command line: one file per subcommand, thin.
file(GLOB JAMSCOPE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(jamscope ${JAMSCOPE_APP_SOURCES})
target_link_libraries(jamscope PRIVATE jamscope::sim jamscope::analysis CLI11::CLI11 nlohmann_json::nlohmann_json
  tomlplusplus::tomlplusplus)
target_include_directories(jamscope PRIVATE ${PROJECT_SOURCE_DIR})
