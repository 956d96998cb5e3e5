# The analysis library: reads dumps in the schema of docs/dump-schema.md and never
# includes solver internals. Every .cpp below this folder is part of it.
file(GLOB_RECURSE JAMSCOPE_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(JAMSCOPE_ANALYSIS_SOURCES)
  add_library(jamscope_analysis STATIC ${JAMSCOPE_ANALYSIS_SOURCES})
  add_library(jamscope::analysis ALIAS jamscope_analysis)
  target_link_libraries(jamscope_analysis PUBLIC jamscope_options jamscope::schema Eigen3::Eigen)
endif()
