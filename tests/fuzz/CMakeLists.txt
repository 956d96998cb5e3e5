# libFuzzer targets (JAMSCOPE_FUZZ=ON, clang): one per reader of files jamscope did not
# write. scripts/fuzz builds and runs them; tests/data/fuzz/<target>/ holds their seeds and
# every input that once found a bug.
set(JAMSCOPE_FUZZ_TARGETS
  fuzz_scene_toml=jamscope::sim
  fuzz_study_toml=jamscope::cli
  fuzz_case_set=jamscope::cli
  fuzz_lammps_text=jamscope::analysis
  fuzz_dump_bytes=jamscope::analysis
  fuzz_dump_schema=jamscope::analysis
  fuzz_analysis_json=jamscope::analysis)
find_package(HDF5 REQUIRED COMPONENTS C)
foreach(entry ${JAMSCOPE_FUZZ_TARGETS})
  string(REPLACE "=" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 lib)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${lib} ${HDF5_C_LIBRARIES})
  target_include_directories(${name} SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND JAMSCOPE_FUZZ_NAMES ${name})
endforeach()
add_executable(fuzz_seed_dumps fuzz_seed_dumps.cpp)
target_link_libraries(fuzz_seed_dumps PRIVATE jamscope::analysis)
add_custom_target(fuzz_all DEPENDS ${JAMSCOPE_FUZZ_NAMES} fuzz_seed_dumps)
