# The DEM solver. Every .cpp in this folder is part of it; heavy third-party
# headers stay inside the .cpp files that need them.
file(GLOB JAMSCOPE_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(jamscope_sim STATIC ${JAMSCOPE_SIM_SOURCES})
add_library(jamscope::sim ALIAS jamscope_sim)
target_link_libraries(jamscope_sim
  PUBLIC jamscope_options jamscope::schema Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE tomlplusplus::tomlplusplus)
