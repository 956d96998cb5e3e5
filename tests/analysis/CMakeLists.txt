# Analysis tests: one binary per source file below tests/analysis.
file(GLOB JAMSCOPE_ANALYSIS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${JAMSCOPE_ANALYSIS_TESTS})
  get_filename_component(stem ${src} NAME_WE)
  jamscope_test(analysis_${stem} ${src} LIBS jamscope::analysis)
endforeach()
