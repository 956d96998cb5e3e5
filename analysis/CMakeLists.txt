# The analysis library: reads dumps in the schema of docs/dump-schema.md and never
# includes solver internals. Every .cpp below this folder is part of it.
file(GLOB_RECURSE JAMSCOPE_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(JAMSCOPE_ANALYSIS_SOURCES)
  add_library(jamscope_analysis STATIC ${JAMSCOPE_ANALYSIS_SOURCES})
  add_library(jamscope::analysis ALIAS jamscope_analysis)
  target_link_libraries(jamscope_analysis
    PUBLIC jamscope_options jamscope::schema Eigen3::Eigen nlohmann_json::nlohmann_json)
  # OpenCV draws the figures (analysis/plot); it stays private, so no header
  # of the library shows an OpenCV type, and its headers are SYSTEM so their
  # warnings do not trip -Werror.
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
  target_include_directories(jamscope_analysis SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(jamscope_analysis PRIVATE ${OpenCV_LIBS})
endif()
