# The tests stand on top of the stack: they include from the source root.
include_directories(${PROJECT_SOURCE_DIR})

include(GoogleTest)

# Shared precompiled headers: GoogleTest, Eigen and nlohmann-json are parsed once per group
# of test binaries that compile with the same flags (the solver's tests with OpenMP, the
# analysis's without), not once per test file: about 40 % of a test file's compile. Not in
# the sanitizer and fuzz builds, whose stages build only some tests.
set(JAMSCOPE_TEST_PCH_GROUPS "")
if(NOT JAMSCOPE_SANITIZE)
  foreach(group sim analysis)
    add_library(jamscope_test_pch_${group} OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/support/pch_donor.cpp)
    target_link_libraries(jamscope_test_pch_${group} PRIVATE jamscope::${group} GTest::gtest)
    target_precompile_headers(jamscope_test_pch_${group} PRIVATE
      <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp>
      <algorithm> <cmath> <filesystem> <fstream> <string> <vector>)
  endforeach()
  set(JAMSCOPE_TEST_PCH_GROUPS sim analysis)
endif()

# One line per test binary: jamscope_test(NAME SOURCES... LIBS lib... [PCH sim|analysis]);
# PCH names the group of precompiled headers it shares (it must link what the group links).
function(jamscope_test name)
  if(NOT JAMSCOPE_TESTS STREQUAL "all" AND NOT name IN_LIST JAMSCOPE_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "PCH" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  if(T_PCH AND T_PCH IN_LIST JAMSCOPE_TEST_PCH_GROUPS)
    target_precompile_headers(${name} REUSE_FROM jamscope_test_pch_${T_PCH})
    # GCC 12 at -O3 reports false -Wstringop-overflow and -Warray-bounds inside std::string's
    # memcpy once its header comes precompiled (the family of GCC bug 105329 that
    # jamscope_options already answers for -Wrestrict). The sanitizer stage's ASan checks
    # the same tests' bounds at run time.
    target_compile_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-stringop-overflow -Wno-array-bounds>)
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                       PROPERTIES ENVIRONMENT "JAMSCOPE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                       DISCOVERY_TIMEOUT 60)
endfunction()

# The tests mirror the sources: tests/<top>/<folder>/test_<name>.cpp tests <top>/<folder>/
# and builds as <top>_test_<name>. A new test file is a new binary with nothing to add;
# one line per folder says what its tests link.
function(jamscope_test_folder top folder)
  cmake_parse_arguments(T "" "PCH" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.cpp)
  foreach(src ${sources})
    get_filename_component(stem ${src} NAME_WE)
    jamscope_test(${top}_${stem} ${src} LIBS ${T_LIBS} PCH ${T_PCH})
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
