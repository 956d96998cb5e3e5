# Solver tests, one folder per solver layer, each asserting numbers against theory.
jamscope_test_folder(sim contact LIBS jamscope::sim)
jamscope_test_folder(sim core LIBS jamscope::sim)
jamscope_test_folder(sim scene LIBS jamscope::sim)
jamscope_test_folder(sim output LIBS jamscope::sim)
# The dump schema's HDF5 layer, checked on whole dumps read back through the analysis reader.
jamscope_test_folder(sim schema LIBS jamscope::schema jamscope::analysis)
# The chunk-filter test deflates its chunks with zlib.
if(TARGET sim_schema_tests)
  find_package(ZLIB REQUIRED)
  target_link_libraries(sim_schema_tests PRIVATE ZLIB::ZLIB)
endif()
