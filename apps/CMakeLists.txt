# The jamscope command line: one file per subcommand, thin. Everything but main() is a
# library, so the fuzz targets (tests/fuzz) reach the same readers the commands use.
file(GLOB JAMSCOPE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM JAMSCOPE_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(jamscope_cli STATIC ${JAMSCOPE_APP_SOURCES})
add_library(jamscope::cli ALIAS jamscope_cli)
target_link_libraries(jamscope_cli PUBLIC jamscope::sim jamscope::analysis CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus)
target_include_directories(jamscope_cli PUBLIC ${PROJECT_SOURCE_DIR})
# The command files share their heavy headers (CLI11, nlohmann-json, the analysis'): a unity
# build parses and instantiates them once per batch of files.
set_target_properties(jamscope_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)

add_executable(jamscope main.cpp)
target_link_libraries(jamscope PRIVATE jamscope::cli)
