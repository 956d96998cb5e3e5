#pragma once
// Every name of the dump schema v1 (docs/dump-schema.md, H5MD 1.1 conventions) in one
// place: group and dataset paths, attribute names, unit strings and wall ids. The solver's
// writer and the analysis' reader both spell the layout through these constants, so a
// rename is one edit here and a typo is a compile error instead of a missing dataset.
//
// Only names live here; shapes and the rules on them are in schema_check.cpp, the storage
// choices (chunking, compression, precision) in docs/dump-format.md.
#include <array>
#include <cstdint>

namespace jam::schema {

// Version of this layout (dump-schema.md "v1"); stored as /h5md/creator attr schema_version.
inline constexpr std::int64_t schema_version = 1;
// H5MD version the layout follows; stored as /h5md attr version = int[2].
inline constexpr std::array<std::int64_t, 2> h5md_version{1, 1};
inline constexpr const char* creator_name = "jamscope";

// ------------------------------------------------------------------ H5MD element parts
// A time-dependent element is a group holding these three datasets.
inline constexpr const char* step = "step";    // int64 [T]
inline constexpr const char* time = "time";    // float64 [T], unit "s"
inline constexpr const char* value = "value";  // first dimension T

// ------------------------------------------------------------------ attribute names
inline constexpr const char* unit_attr = "unit";
inline constexpr const char* version_attr = "version";
inline constexpr const char* name_attr = "name";
inline constexpr const char* schema_version_attr = "schema_version";
inline constexpr const char* dimension_attr = "dimension";
inline constexpr const char* boundary_attr = "boundary";

// ------------------------------------------------------------------ unit strings
inline constexpr const char* unit_m = "m";
inline constexpr const char* unit_s = "s";
inline constexpr const char* unit_m_per_s = "m s-1";
inline constexpr const char* unit_rad_per_s = "rad s-1";
inline constexpr const char* unit_N = "N";

// ------------------------------------------------------------------ /h5md
inline constexpr const char* h5md = "/h5md";
inline constexpr const char* h5md_author = "/h5md/author";
inline constexpr const char* h5md_creator = "/h5md/creator";

// ------------------------------------------------------------------ /particles
inline constexpr const char* particles = "/particles";
inline constexpr const char* grains_name = "grains";
inline constexpr const char* grains = "/particles/grains";
inline constexpr const char* box = "/particles/grains/box";
inline constexpr const char* box_edges = "/particles/grains/box/edges";    // element, [T,3] m
inline constexpr const char* box_origin = "/particles/grains/box/origin";  // [3] m
inline constexpr std::int64_t box_dimension = 3;
inline constexpr const char* boundary_none = "none";
inline constexpr const char* boundary_periodic = "periodic";
// x spreads, y is periodic, z is up.
inline constexpr std::array<const char*, 3> box_boundary{boundary_none, boundary_periodic,
                                                         boundary_none};
inline constexpr const char* position = "/particles/grains/position";  // element, [T,N,3] m
inline constexpr const char* velocity = "/particles/grains/velocity";  // element, [T,N,3] m s-1
inline constexpr const char* angular_velocity =
    "/particles/grains/angular_velocity";                            // element, [T,N,3] rad s-1
inline constexpr const char* id = "/particles/grains/id";            // element, int64 [T,N]
inline constexpr const char* radius = "/particles/grains/radius";    // float64 [N] m
inline constexpr const char* species = "/particles/grains/species";  // int32 [N]
// Marks an empty (removed) slot in /particles/grains/id.
inline constexpr std::int64_t empty_slot_id = -1;

// ------------------------------------------------------------------ /contacts (optional)
inline constexpr const char* contacts = "/contacts";
inline constexpr const char* contacts_step = "/contacts/step";                  // int64 [C]
inline constexpr const char* contacts_time = "/contacts/time";                  // float64 [C] s
inline constexpr const char* contacts_offset = "/contacts/offset";              // int64 [C+1]
inline constexpr const char* contacts_pair = "/contacts/pair";                  // int64 [M,2] ids
inline constexpr const char* contacts_normal_force = "/contacts/normal_force";  // [M,3] N
inline constexpr const char* contacts_tangential_force = "/contacts/tangential_force";  // [M,3] N
inline constexpr const char* contacts_point = "/contacts/point";                        // [M,3] m
inline constexpr const char* contacts_overlap = "/contacts/overlap";                    // [M] m

// Wall ids in the second column of /contacts/pair (other walls -3, -4, ... named in
// /parameters/walls).
inline constexpr std::int64_t base_wall_id = -1;
inline constexpr std::int64_t blade_wall_id = -2;
inline constexpr const char* base_wall_name = "base";
inline constexpr const char* blade_wall_name = "blade";

// ------------------------------------------------------------------ /timeseries (optional)
// High-rate wall signals: one step/time pair for the group (hard-linked into each element,
// as H5MD asks of elements sampled together).
inline constexpr const char* timeseries = "/timeseries";
inline constexpr const char* timeseries_step = "/timeseries/step";     // int64 [S]
inline constexpr const char* timeseries_time = "/timeseries/time";     // float64 [S] s
inline constexpr const char* base_force = "/timeseries/base_force";    // element, [S,3] N
inline constexpr const char* blade_force = "/timeseries/blade_force";  // element, [S,3] N
inline constexpr const char* blade_position =
    "/timeseries/blade_position";  // element, [S,3] m: (x front face, 0, z bottom face)

// ------------------------------------------------------------------ /observables (optional)
inline constexpr const char* observables = "/observables";

// ------------------------------------------------------------------ /parameters (optional)
// Attributes of the group, SI, no unit attributes.
inline constexpr const char* parameters = "/parameters";
inline constexpr const char* parameters_walls = "/parameters/walls";  // attr "<id>" = name
namespace param {
inline constexpr const char* gap_height = "gap_height";                // m
inline constexpr const char* blade_speed = "blade_speed";              // m s-1
inline constexpr const char* blade_thickness = "blade_thickness";      // m
inline constexpr const char* lift_start_time = "lift_start_time";      // s
inline constexpr const char* motion_start_time = "motion_start_time";  // s
inline constexpr const char* blade_start_x = "blade_start_x";          // m, front face
inline constexpr const char* base_type = "base_type";                  // "rough" | "smooth"
inline constexpr const char* base_top_z = "base_top_z";                // m
inline constexpr const char* base_roughness_ra = "base_roughness_ra";  // m
inline constexpr const char* layer_x_min = "layer_x_min";              // m
inline constexpr const char* layer_x_max = "layer_x_max";              // m
inline constexpr const char* d90 = "d90";                              // m
inline constexpr const char* surface_energy = "surface_energy";        // J m-2
inline constexpr const char* surface_energy_convention = "surface_energy_convention";  // text
inline constexpr const char* time_step = "time_step";                                  // s
inline constexpr const char* seed = "seed";                                            // integer
inline constexpr const char* config = "config";  // full input text
}  // namespace param
inline constexpr const char* base_type_rough = "rough";
inline constexpr const char* base_type_smooth = "smooth";

// The numeric (float64) attributes of /parameters, in schema order.
inline constexpr std::array<const char*, 13> numeric_parameters{param::gap_height,
                                                                param::blade_speed,
                                                                param::blade_thickness,
                                                                param::lift_start_time,
                                                                param::motion_start_time,
                                                                param::blade_start_x,
                                                                param::base_top_z,
                                                                param::base_roughness_ra,
                                                                param::layer_x_min,
                                                                param::layer_x_max,
                                                                param::d90,
                                                                param::surface_energy,
                                                                param::time_step};
// The string attributes of /parameters.
inline constexpr std::array<const char*, 3> text_parameters{
    param::base_type, param::surface_energy_convention, param::config};

}  // namespace jam::schema
