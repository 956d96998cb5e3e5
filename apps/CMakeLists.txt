# The jamscope command line: one file per subcommand, thin. Everything but main() is a
# library, so the fuzz targets (tests/fuzz) reach the same readers the commands use.
file(GLOB JAMSCOPE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM JAMSCOPE_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(jamscope_cli STATIC ${JAMSCOPE_APP_SOURCES})
add_library(jamscope::cli ALIAS jamscope_cli)
target_link_libraries(jamscope_cli PUBLIC jamscope::sim jamscope::analysis CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus)
target_include_directories(jamscope_cli PUBLIC ${PROJECT_SOURCE_DIR})
# CLI11 and nlohmann-json are header-only and take ~9 s of each command file's compile:
# parsed once here instead.
target_precompile_headers(jamscope_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>)

add_executable(jamscope main.cpp)
target_link_libraries(jamscope PRIVATE jamscope::cli)
