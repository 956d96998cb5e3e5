# The tests stand on top of the stack: they include from the source root.
include_directories(${PROJECT_SOURCE_DIR})

include(GoogleTest)

# One line per test binary: jamscope_test(NAME SOURCES... LIBS lib...)
function(jamscope_test name)
  if(NOT JAMSCOPE_TESTS STREQUAL "all" AND NOT name IN_LIST JAMSCOPE_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                       PROPERTIES ENVIRONMENT "JAMSCOPE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                       DISCOVERY_TIMEOUT 60)
endfunction()

# The tests mirror the sources: tests/<top>/<folder>/test_<name>.cpp tests <top>/<folder>/
# and builds as <top>_test_<name>. A new test file is a new binary with nothing to add;
# one line per folder says what its tests link.
function(jamscope_test_folder top folder)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.cpp)
  foreach(src ${sources})
    get_filename_component(stem ${src} NAME_WE)
    jamscope_test(${top}_${stem} ${src} LIBS ${T_LIBS})
  endforeach()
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
