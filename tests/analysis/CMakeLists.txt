# Analysis tests, one folder per analysis folder (every folder here is one).
file(GLOB folders LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${folders})
  if(IS_DIRECTORY ${dir})
    get_filename_component(folder ${dir} NAME)
    jamscope_test_folder(analysis ${folder} LIBS jamscope::analysis)
  endif()
endforeach()
# The photo tests draw and degrade their synthetic photos with OpenCV.
if(TARGET analysis_layer_tests)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
  target_include_directories(analysis_layer_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(analysis_layer_tests PRIVATE ${OpenCV_LIBS})
endif()
