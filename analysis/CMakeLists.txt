# The analysis library: reads dumps in the schema of docs/dump-schema.md and never includes
# solver internals. One target per folder, each linking only the folders below it, and
# seeing only their headers (jamscope_publish_folder), so an upward #include fails to
# build. From the bottom (docs/architecture.md draws it):
#   network signal stats plot formats io_import   no analysis folder below them
#   dump        the dump reader                   network
#   layer       the spread layer                  dump plot formats
#   jamming     jams in a force signal            dump signal network plot
#   repose      the heap's angle, calibration     network plot stats formats
#   jam_layer   each jam placed on the layer      jamming layer
#   pipeline    `jamscope analyse` as a whole     jam_layer formats
#   pool        the study's pooled claims         jam_layer signal stats formats
#   report      the case, study and pool pages    pool formats plot
# jamscope::analysis is all of them.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(CGAL REQUIRED)
# Boost.Math (header-only) gives the stats folder its incomplete gamma and chi-square.
find_package(Boost REQUIRED)
# PLplot draws the line and scatter figures (plot/figure_render.cpp) through its cairo
# driver's memcairo device; Debian's libplplot-dev has a pkg-config file, no CMake package.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)

set(JAMSCOPE_ANALYSIS_FOLDERS "")
function(jamscope_analysis_folder name)
  cmake_parse_arguments(F "OPENCV" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  # A CGAL translation unit gets an object library of its own: CGAL's interface
  # (-frounding-math for its exact predicates, GMP/MPFR) stays off the rest.
  set(cgal_sources "")
  foreach(src ${sources})
    file(STRINGS ${src} uses_cgal REGEX "#include <CGAL/")
    if(uses_cgal)
      list(APPEND cgal_sources ${src})
    endif()
  endforeach()
  if(cgal_sources)
    list(REMOVE_ITEM sources ${cgal_sources})
  endif()
  set(target jamscope_analysis_${name})
  add_library(${target} STATIC ${sources})
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
  add_library(jamscope::analysis_${name} ALIAS ${target})
  target_link_libraries(${target} PUBLIC jamscope_options jamscope::schema Eigen3::Eigen
    nlohmann_json::nlohmann_json ${F_DEPS})
  jamscope_publish_folder(${target} analysis/${name})
  if(cgal_sources)
    add_library(${target}_cgal OBJECT ${cgal_sources})
    target_link_libraries(${target}_cgal PUBLIC jamscope_options jamscope::schema Eigen3::Eigen ${F_DEPS}
      PRIVATE CGAL::CGAL)
    target_include_directories(${target}_cgal PRIVATE ${PROJECT_BINARY_DIR}/include/${target})
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:${target}_cgal>)
    target_link_libraries(${target} PRIVATE $<LINK_ONLY:CGAL::CGAL>)
  endif()
  # OpenCV resamples the figures' rasters, encodes the PNGs and finds the empty patches; it
  # stays private, so no header of the library shows an OpenCV type, and its headers are
  # SYSTEM so their warnings do not trip -Werror.
  if(F_OPENCV)
    target_include_directories(${target} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_link_libraries(${target} PRIVATE ${OpenCV_LIBS})
  endif()
  set(JAMSCOPE_ANALYSIS_FOLDERS ${JAMSCOPE_ANALYSIS_FOLDERS} ${target} PARENT_SCOPE)
endfunction()

jamscope_analysis_folder(network)
jamscope_analysis_folder(signal)
jamscope_analysis_folder(stats)
target_link_libraries(jamscope_analysis_stats PUBLIC Boost::headers)
jamscope_analysis_folder(plot OPENCV)
target_link_libraries(jamscope_analysis_plot PRIVATE PkgConfig::PLPLOT)
jamscope_analysis_folder(formats)
jamscope_analysis_folder(io_import)
jamscope_analysis_folder(dump DEPS jamscope::analysis_network)
jamscope_analysis_folder(layer OPENCV DEPS jamscope::analysis_dump jamscope::analysis_plot
  jamscope::analysis_formats)
jamscope_analysis_folder(jamming DEPS jamscope::analysis_dump jamscope::analysis_signal
  jamscope::analysis_network jamscope::analysis_plot)
jamscope_analysis_folder(repose DEPS jamscope::analysis_network jamscope::analysis_plot
  jamscope::analysis_stats jamscope::analysis_formats)
jamscope_analysis_folder(jam_layer DEPS jamscope::analysis_jamming jamscope::analysis_layer)
jamscope_analysis_folder(pipeline DEPS jamscope::analysis_jam_layer jamscope::analysis_formats)
jamscope_analysis_folder(pool DEPS jamscope::analysis_jam_layer jamscope::analysis_signal
  jamscope::analysis_stats jamscope::analysis_formats)
jamscope_analysis_folder(report OPENCV DEPS jamscope::analysis_pool jamscope::analysis_formats
  jamscope::analysis_plot)

add_library(jamscope_analysis INTERFACE)
add_library(jamscope::analysis ALIAS jamscope_analysis)
target_link_libraries(jamscope_analysis INTERFACE ${JAMSCOPE_ANALYSIS_FOLDERS})
