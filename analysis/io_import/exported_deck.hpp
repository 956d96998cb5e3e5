#pragma once
// The folder of a LAMMPS deck that `jamscope export lammps` wrote, after LAMMPS ran it:
// its manifest (jamscope-export.json) names the files the run writes, their columns, the
// time step and the case parameters, so `jamscope import DIR` needs no other option.
// The manifest is the contract between export and import; the solver side writes it
// (apps/cmd_export.cpp), this side reads it, and neither includes the other.
#include <string>

#include "analysis/io_import/import_dump.hpp"

namespace jam::io_import {

inline constexpr const char* kExportManifest = "jamscope-export.json";
inline constexpr const char* kExportFormat = "jamscope-lammps-export";
inline constexpr int kExportFormatVersion = 1;

// Whether `dir` is such a folder (it holds the manifest).
bool is_exported_deck(const std::string& dir);

// ImportOptions for the folder: files, columns, time step, parameters. output and
// overwrite are left to the caller. A run that did not finish (no completion marker, or a
// file the deck writes is missing) is an IoError naming the file, unless
// `allow_incomplete`: then what is there is imported, the cut last snapshot dropped.
ImportOptions exported_deck_options(const std::string& dir, bool allow_incomplete);

}  // namespace jam::io_import
