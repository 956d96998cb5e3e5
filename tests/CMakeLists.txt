# The tests stand on top of the stack: they include from the source root.
include_directories(${PROJECT_SOURCE_DIR})

include(GoogleTest)

# JAMSCOPE_TESTS picks test files by <top>_test_<name> (a file test_<name>.cpp under
# tests/<top>/), or "all". Every test binary joins the target jamscope_tests, which builds
# just the picked ones.
add_custom_target(jamscope_tests)
function(jamscope_test_selected out top)
  set(picked "")
  foreach(src ${ARGN})
    get_filename_component(stem ${src} NAME_WE)
    if(JAMSCOPE_TESTS STREQUAL "all" OR "${top}_${stem}" IN_LIST JAMSCOPE_TESTS)
      list(APPEND picked ${src})
    endif()
  endforeach()
  set(${out} ${picked} PARENT_SCOPE)
endfunction()

# One test binary: jamscope_test(NAME TOP SOURCES... LIBS lib...), of the picked sources only
# (none picked: no binary).
function(jamscope_test name top)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  jamscope_test_selected(sources ${top} ${T_UNPARSED_ARGUMENTS})
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  # A folder's test files share GoogleTest's and the libraries' headers: compiled in batches
  # of four (a unity build), they are parsed once per batch.
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                       PROPERTIES ENVIRONMENT "JAMSCOPE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                       DISCOVERY_TIMEOUT 60)
  add_dependencies(jamscope_tests ${name})
endfunction()

# The tests mirror the sources: tests/<top>/<folder>/test_<name>.cpp tests <top>/<folder>/,
# and a folder's files build as one binary, <top>_<folder>_tests: a link with HDF5, OpenCV,
# CGAL and PLplot costs seconds, so one per folder rather than one per file. A new test
# file needs no line; one line per folder says what its tests link.
function(jamscope_test_folder top folder)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.cpp)
  jamscope_test(${top}_${folder}_tests ${top} ${sources} LIBS ${T_LIBS})
endfunction()

add_subdirectory(sim)
if(TARGET jamscope_analysis)
  add_subdirectory(analysis)
endif()
# The command-line tests run the solver end to end: only in a build of every test.
if(JAMSCOPE_TESTS STREQUAL "all")
  add_subdirectory(apps)
  add_subdirectory(bench)
  add_subdirectory(memory)
  add_subdirectory(lammps)
  add_subdirectory(browser)
endif()
if(JAMSCOPE_FUZZ)
  add_subdirectory(fuzz)
endif()
