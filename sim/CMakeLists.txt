# The DEM solver, one target per folder, each layer linking only the ones below it (and
# seeing only their headers: jamscope_publish_folder):
#   geometry/ the vectors and the periodic box (header-only)
#   scene/    what is simulated: the scene and its TOML, validation, the PSD, walls, the
#             blade's path, the spreading case and the funnel test with their presets,
#             the demo scene
#   contact/  the contact model: JKR, the contact law, the per-pair parameter table
#   core/     the stepping core: particles, neighbour list and its update, forces,
#             integration, the run loop, the world; vectors, the box, threads, energy
#   output/   what a run writes: the dump, its XDMF sidecar, checkpoints, contact
#             records, LAMMPS data files, the run summary (jamscope.run/1) and the layer
#             it reports
# jamscope::sim is all of them. Heavy third-party headers stay inside the .cpp files that
# need them.
add_library(jamscope_sim_geometry INTERFACE)
add_library(jamscope::sim_geometry ALIAS jamscope_sim_geometry)
target_link_libraries(jamscope_sim_geometry INTERFACE jamscope_options Eigen3::Eigen)
jamscope_publish_folder(jamscope_sim_geometry sim/geometry)

function(jamscope_sim_layer name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_library(jamscope_sim_${name} STATIC ${sources})
  add_library(jamscope::sim_${name} ALIAS jamscope_sim_${name})
  target_link_libraries(jamscope_sim_${name} PUBLIC jamscope_options jamscope::schema jamscope::sim_geometry
    Eigen3::Eigen ${ARGN})
  jamscope_publish_folder(jamscope_sim_${name} sim/${name})
endfunction()

jamscope_sim_layer(scene)
target_link_libraries(jamscope_sim_scene PRIVATE tomlplusplus::tomlplusplus)
jamscope_sim_layer(contact jamscope::sim_scene)
# The batched contact law is written for the vectorizer: OpenMP's simd loops (no threads),
# square roots that never set errno, and operations computed in every lane whatever the
# select then keeps (no trapping). None of these changes a result's bits.
set_source_files_properties(contact/contact_batch.cpp PROPERTIES COMPILE_OPTIONS
  "-fopenmp-simd;-fno-math-errno;-fno-trapping-math")
jamscope_sim_layer(core jamscope::sim_contact jamscope::sim_scene OpenMP::OpenMP_CXX)
jamscope_sim_layer(output jamscope::sim_core)
# run_summary writes jamscope.run/1 as JSON.
target_link_libraries(jamscope_sim_output PRIVATE nlohmann_json::nlohmann_json)

add_library(jamscope_sim INTERFACE)
add_library(jamscope::sim ALIAS jamscope_sim)
target_link_libraries(jamscope_sim INTERFACE jamscope::sim_output jamscope::sim_core jamscope::sim_contact
  jamscope::sim_scene)
