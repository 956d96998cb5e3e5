#pragma once
// The writing kit of the dump schema (docs/dump-format.md): what every writer of a jamscope
// dump creates the same way, so the solver's writer (sim/output/dump_writer) and the
// importer of other codes' output (analysis/io_import) cannot drift apart. The /h5md header
// with the version of this build, the growing datasets with their units and their chunks,
// and the groups /particles/grains, /contacts and /timeseries before their first row.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "sim/schema/h5_file.hpp"

namespace jam::schema {

// Chunk rows of the datasets whose rows are small (clocks, contact rows, wall signals). A
// writer flushes often (every frame, and every 0.05 s for signals), and a flush
// re-compresses every chunk that changed, fill included: with the h5 layer's default of up
// to 8192 rows a flush deflated ~2 MB for a few hundred new rows (20 % of a smoke run's
// time). 1024 rows (8-32 KiB) cut that eightfold and still compress and read in large blocks.
inline constexpr std::size_t kSmallRowChunk = 1024;

// project(VERSION) of the top CMakeLists.txt: what /h5md/creator says wrote the file.
const char* jamscope_version();

// The paths of an H5MD element's datasets: "<element>/value", "/step", "/time".
std::string value_of(const char* element);
std::string step_of(const char* element);
std::string time_of(const char* element);

// /h5md: the H5MD version, the author (the USER variable when `author` is empty), the
// creator (jamscope, this version, the schema version) and, when given, what the file was
// converted from.
void write_h5md_header(h5::File& f, std::string author, const std::string& converted_from = "");

// An element's growing value dataset, with its unit (nullptr: dimensionless, no unit).
void create_element_value(h5::File& f, const char* element, h5::Type type, const h5::Shape& row, const char* unit,
                          std::size_t chunk_rows = 0);
// A growing float64 dataset with its unit, in small-row chunks.
void create_with_unit(h5::File& f, const std::string& path, const h5::Shape& row, const char* unit);

// The fixed data of n particles, one slot each.
struct GrainsLayout {
  std::array<const char*, 3> boundary{};  // boundary_periodic / boundary_none per axis
  std::array<double, 3> origin{};       // [m] the box's lower corner
  std::span<const double> radius;       // [m] n
  std::span<const std::int32_t> species;  // n
};
// /particles/grains: position's clock linked into velocity, angular velocity, id and the box
// edges; the box's dimension, boundary and origin; radius and species.
void create_grains(h5::File& f, const GrainsLayout& g);
// /contacts: the frames' CSR (step, time, offset from 0, pair) and the per-contact forces,
// point and overlap.
void create_contacts(h5::File& f);
// /timeseries: one clock for the base force, the blade force and the blade position.
void create_timeseries(h5::File& f);

}  // namespace jam::schema
