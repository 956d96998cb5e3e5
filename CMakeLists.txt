cmake_minimum_required(VERSION 3.25)
project(jamscope VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(JAMSCOPE_WERROR "Treat warnings as errors in jamscope's own code" ON)
option(JAMSCOPE_NATIVE "Tune for the build machine (-march=native)" OFF)
option(JAMSCOPE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (any report is fatal)" OFF)
option(JAMSCOPE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; implies JAMSCOPE_SANITIZE)" OFF)
# Which test binaries to build: "all", or a list of names (sim_test_psd;analysis_test_peaks),
# for a build that only has time for some (scripts/test's sanitizer pass). "none" builds none.
set(JAMSCOPE_TESTS "all" CACHE STRING "Test binaries to build: all, none, or a ;-list of names")

# Warnings and floating-point policy live on one INTERFACE target that every
# jamscope target links, so third-party headers (linked as SYSTEM) stay quiet.
add_library(jamscope_options INTERFACE)
target_compile_options(jamscope_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # No FMA contraction: the same source gives the same bits on every build,
  # which the determinism tests and --resume rely on.
  -ffp-contract=off
  # GCC 12 reports false -Wrestrict positives inside std::string at -O3 (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<BOOL:${JAMSCOPE_WERROR}>:-Werror>
  $<$<BOOL:${JAMSCOPE_NATIVE}>:-march=native>)

# The layers are enforced by the include path, not by convention: a library target does
# not see the source root. Its folder is published at <build>/include/<target>/<folder>
# (a link to the sources) and that is the include directory it passes on to whatever links
# it. So a target finds the headers of its own folder and of the targets it links, and an
# #include of any other jamscope folder fails to compile. Only the tops of the stack (apps/
# and tests/) include from the source root.
function(jamscope_publish_folder target folder)
  set(root ${PROJECT_BINARY_DIR}/include/${target})
  get_filename_component(parent ${root}/${folder} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE $<BUILD_INTERFACE:${root}>)
  else()
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${root}>)
  endif()
endfunction()
if(JAMSCOPE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "JAMSCOPE_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(JAMSCOPE_SANITIZE ON)
  # Coverage feedback everywhere; only the fuzz targets link the fuzzer's main().
  target_compile_options(jamscope_options INTERFACE -fsanitize=fuzzer-no-link)
endif()
if(JAMSCOPE_SANITIZE)
  # -fno-sanitize-recover: the first report stops the program, so a test cannot pass past it.
  set(JAMSCOPE_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(jamscope_options INTERFACE ${JAMSCOPE_SANITIZER_FLAGS})
  target_link_options(jamscope_options INTERFACE ${JAMSCOPE_SANITIZER_FLAGS})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

enable_testing()

# The dump schema (HDF5 layer, names, units, checks): the only thing the solver
# and the analysis share.
add_subdirectory(sim/schema)
add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(apps)
add_subdirectory(tests)

