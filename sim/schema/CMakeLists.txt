# The dump schema: names (schema.hpp), the HDF5 layer (h5_file) and the schema check.
# The contract between the solver, which writes dumps, and the analysis, which reads them:
# both link this, and neither needs the other. HDF5 stays private, so no target that links
# this sees hdf5.h.
# FindHDF5 probes hdf5.h with the C compiler; the project itself is C++ only.
enable_language(C)
find_package(HDF5 REQUIRED COMPONENTS C)
# zlib: the reader inflates a deflated chunk once itself to check its size (h5_chunk_filters).
find_package(ZLIB REQUIRED)

add_library(jamscope_schema STATIC
  atomic_file.cpp
  dump_layout.cpp
  h5_chunk_filters.cpp
  h5_file.cpp
  h5_string_heap.cpp
  layer_criterion.cpp
  output_folder.cpp
  schema_check.cpp)
add_library(jamscope::schema ALIAS jamscope_schema)
target_link_libraries(jamscope_schema
  PUBLIC jamscope_options
  PRIVATE ${HDF5_C_LIBRARIES} ZLIB::ZLIB)
target_include_directories(jamscope_schema SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
jamscope_publish_folder(jamscope_schema sim/schema)
target_compile_definitions(jamscope_schema PRIVATE ${HDF5_C_DEFINITIONS}
  JAMSCOPE_VERSION="${PROJECT_VERSION}")
