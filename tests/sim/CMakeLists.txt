# Solver tests: one binary per source file, each asserting numbers against theory.
file(GLOB JAMSCOPE_SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${JAMSCOPE_SIM_TESTS})
  get_filename_component(stem ${src} NAME_WE)
  jamscope_test(sim_${stem} ${src} LIBS jamscope::sim)
endforeach()
