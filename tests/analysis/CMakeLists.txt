# Analysis tests: one binary per source file below tests/analysis.
file(GLOB JAMSCOPE_ANALYSIS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${JAMSCOPE_ANALYSIS_TESTS})
  get_filename_component(stem ${src} NAME_WE)
  jamscope_test(analysis_${stem} ${src} LIBS jamscope::analysis)
endforeach()
# The photo tests draw and degrade their synthetic photos with OpenCV.
if(TARGET analysis_test_photo_layer)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
  target_include_directories(analysis_test_photo_layer SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(analysis_test_photo_layer PRIVATE ${OpenCV_LIBS})
endif()
# The chunk-filter test deflates its chunks with zlib.
if(TARGET analysis_test_chunk_filters)
  find_package(ZLIB REQUIRED)
  target_link_libraries(analysis_test_chunk_filters PRIVATE ZLIB::ZLIB)
endif()
