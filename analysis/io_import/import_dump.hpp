#pragma once
// `jamscope import`: LIGGGHTS / LAMMPS text output -> a dump in schema v1
// (../shared/docs/dump-schema.md), written like the solver writes its own (H5MD groups,
// units on every dataset, shared clocks by hard links, CSR contact frames), so that
// schema::check_dump, dump::open_dump and `jamscope analyse` take it unchanged.
// docs/import.md has the formats, the LIGGGHTS commands and the conventions.
//
// Inputs:
//  - particles: a `dump custom` file (required). Slots are the particle ids in ascending
//    order over all snapshots; a slot whose id is absent from a snapshot is empty there
//    (id -1, NaN state), so particles may be removed or inserted. Radius and type are
//    per slot in the schema: a change between snapshots is an error.
//  - pair contacts: a `dump local` file of compute pair/gran/local (optional);
//  - wall contacts: `dump local` files of compute wall/gran/local (optional), each for a
//    named wall, or with a mesh-id column mapped to names (base -> -1, blade -> -2, others
//    -3, -4 ... in order of first mention);
//  - wall signals: a table from fix print or thermo output (optional).
// Columns of the local dumps and of the table are named on the command line (their
// headers hold generic names); see ImportOptions.
//
// The output is written to a temporary beside it and renamed into place after a schema
// check, so a failed import leaves no file and never a half-written one.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/schema/errors.hpp"  // jam::IoError, what every problem is thrown as

namespace jam::io_import {

// The /parameters values a LIGGGHTS run cannot tell (SI). Absent ones are not written;
// the analysis notes what they rule out.
struct CaseParameters {
  std::optional<double> gap_height;         // [m]
  std::optional<double> blade_speed;        // [m s-1]
  std::optional<double> blade_thickness;    // [m]
  std::optional<double> lift_start_time;    // [s]
  std::optional<double> motion_start_time;  // [s]
  std::optional<double> blade_start_x;      // [m] front face at motion_start_time
  std::optional<std::string> base_type;     // "rough" | "smooth"
  std::optional<double> base_top_z;         // [m]
  std::optional<double> base_roughness_ra;  // [m]
  std::optional<double> layer_x_min;        // [m]
  std::optional<double> layer_x_max;        // [m]
  std::optional<double> d90;                // [m]
  std::optional<double> surface_energy;     // [J m-2]
  std::optional<std::string> surface_energy_convention;  // "edem" | "work_of_adhesion"
  std::optional<std::int64_t> seed;
};

// A wall/gran/local file: all its contacts with the wall `name`, or (name empty) each
// with the wall its mesh column names through ImportOptions::mesh_walls.
struct WallContacts {
  std::string name;
  std::string path;
};

struct ImportOptions {
  std::string particles;  // dump custom
  // Further dump custom files of the same run (one snapshot per file, as `dump ... dump*.txt`
  // writes them): all are read in the order of their first step.
  std::vector<std::string> more_particles;

  std::string pair_contacts;  // dump local of pair/gran/local; empty: none
  // Meaning of each column, space-separated ("-" or an unknown name: ignored). Known:
  // id1 id2, fx fy fz, fnx fny fnz, ftx fty ftz, delta, cpx cpy cpz, x1 y1 z1 x2 y2 z2.
  // Empty: the ENTRIES header's names.
  std::string pair_columns;

  // A `dump custom` snapshot (id type x y z vx vy vz radius) of the spheres that form the
  // base, such as a rough base of frozen caps: pair contacts with one of them become
  // contacts with the base (wall id -1, forces on the particle); they are no particles of
  // the dump. Empty: none.
  std::string base_particles;

  std::vector<WallContacts> wall_contacts;
  // Known: id (the particle), mesh, fx fy fz, fnx fny fnz, ftx fty ftz, delta,
  // cpx cpy cpz (the contact point: the first three values of wall/gran/local's pos),
  // x y z (the particle: the next three).
  std::string wall_columns;
  // Mesh id -> wall name, for wall files without a name ("0=base 1=blade").
  std::vector<std::pair<std::int64_t, std::string>> mesh_walls;

  std::string signals;  // table; empty: none
  // Known: step, time, base_fx base_fy base_fz, blade_fx blade_fy blade_fz, blade_x,
  // blade_z; "-name" for a column holding minus the quantity. Empty: the header's names.
  std::string signal_columns;

  double time_step = 0.0;  // [s] required, > 0: time = step * time_step
  CaseParameters parameters;

  // Stored in /parameters config with the input file names.
  std::string command_line;
  std::string author;  // /h5md/author; empty: $USER, else "unknown"

  std::string output;      // the dump to write
  bool overwrite = false;  // replace an existing output
  // A last snapshot that the end of its file cuts short (a run killed or still running)
  // is dropped with a note instead of failing the import.
  bool drop_incomplete_last = false;
};

struct ImportReport {
  std::string output;
  std::size_t slots = 0;                // N
  std::size_t particle_frames = 0;      // T
  std::size_t contact_frames = 0;       // C
  std::size_t contact_rows = 0;         // M
  std::size_t samples = 0;              // S
  std::size_t slots_sometimes_empty = 0;  // particles absent from some snapshot
  // What was filled in, computed or skipped (also stored as /parameters attr import_notes).
  std::vector<std::string> notes;
};

// Wall id of a wall name in the dump: base -1, blade -2; others are given -3, -4, ... in
// the order of `others` (names met so far, appended to).
std::int64_t wall_id_for(const std::string& name, std::vector<std::string>& others);

// Parses "0=base 1=blade" (ImportOptions::mesh_walls); ConfigError naming `option`.
std::vector<std::pair<std::int64_t, std::string>> parse_mesh_walls(const std::string& text,
                                                                   const std::string& option);

// Converts and writes. Throws jam::IoError for bad input ("<file>: line <n>: <what>"), an
// existing output without overwrite, or a write failure; jam::ConfigError for bad options.
ImportReport import_liggghts(const ImportOptions& options);

}  // namespace jam::io_import
