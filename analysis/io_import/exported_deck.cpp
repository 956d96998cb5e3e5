#include "analysis/io_import/exported_deck.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace jam::io_import {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const json& member(const json& j, const std::string& key, const std::string& path) {
  if (!j.is_object() || !j.contains(key)) throw IoError(path + ": key '" + key + "': missing");
  return j.at(key);
}

std::string text(const json& j, const std::string& key, const std::string& path) {
  const json& v = member(j, key, path);
  if (!v.is_string()) throw IoError(path + ": key '" + key + "': expected a string");
  return v.get<std::string>();
}

double number(const json& j, const std::string& key, const std::string& path) {
  const json& v = member(j, key, path);
  if (!v.is_number()) throw IoError(path + ": key '" + key + "': expected a number");
  return v.get<double>();
}

}  // namespace

bool is_exported_deck(const std::string& dir) {
  std::error_code ec;
  return fs::is_directory(dir, ec) && fs::is_regular_file(fs::path(dir) / kExportManifest, ec);
}

ImportOptions exported_deck_options(const std::string& dir, bool allow_incomplete) {
  const fs::path root(dir);
  const std::string path = (root / kExportManifest).string();
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open (expected the manifest of a `jamscope export lammps` folder)");
  json m;
  try {
    m = json::parse(in);
  } catch (const json::parse_error& e) {
    throw IoError(path + ": not valid JSON: " + e.what());
  }
  if (text(m, "format", path) != kExportFormat)
    throw IoError(path + ": key 'format': expected \"" + std::string(kExportFormat) + "\"");
  if (number(m, "version", path) != kExportFormatVersion)
    throw IoError(path + ": key 'version': expected " + std::to_string(kExportFormatVersion) +
                  " (written by another jamscope version)");
  const json& files = member(m, "files", path);
  const auto file = [&](const std::string& key) { return (root / text(files, key, path)).string(); };
  std::error_code ec;
  const auto require = [&](const std::string& f) {
    if (!fs::is_regular_file(f, ec))
      throw IoError(f + ": missing: the LAMMPS run did not write it (run the deck first: mpirun -np N lmp -in " +
                    text(files, "input", path) + ", in " + dir + ")");
  };

  ImportOptions o;
  o.particles = file("particles");
  require(o.particles);
  const std::string complete = file("complete");
  if (!fs::is_regular_file(complete, ec)) {
    if (!allow_incomplete)
      throw IoError(complete + ": missing: the LAMMPS run did not finish (killed, failed or still running; see " +
                    (root / "log.lammps").string() + "); --drop-incomplete-last imports what is there");
    o.drop_incomplete_last = true;
  }
  o.pair_contacts = file("pairs");
  require(o.pair_contacts);
  o.pair_columns = text(m, "pair_columns", path);
  if (files.contains("base_caps")) {
    o.base_particles = file("base_caps");
    require(o.base_particles);
  }
  o.wall_columns = text(m, "wall_columns", path);
  o.wall_contacts.push_back({"blade", file("blade_contacts")});
  require(o.wall_contacts.back().path);
  if (files.contains("base_contacts")) {
    o.wall_contacts.push_back({"base", file("base_contacts")});
    require(o.wall_contacts.back().path);
  }
  o.signals = file("signals");
  require(o.signals);
  o.signal_columns = text(m, "signal_columns", path);
  o.time_step = number(m, "time_step", path);
  if (!(o.time_step > 0.0)) throw IoError(path + ": key 'time_step': expected a value > 0");

  const json& p = member(m, "parameters", path);
  CaseParameters& cp = o.parameters;
  const std::pair<const char*, std::optional<double> CaseParameters::*> numbers[] = {
      {"gap_height", &CaseParameters::gap_height},
      {"blade_speed", &CaseParameters::blade_speed},
      {"blade_thickness", &CaseParameters::blade_thickness},
      {"lift_start_time", &CaseParameters::lift_start_time},
      {"motion_start_time", &CaseParameters::motion_start_time},
      {"blade_start_x", &CaseParameters::blade_start_x},
      {"base_top_z", &CaseParameters::base_top_z},
      {"base_roughness_ra", &CaseParameters::base_roughness_ra},
      {"layer_x_min", &CaseParameters::layer_x_min},
      {"layer_x_max", &CaseParameters::layer_x_max},
      {"d90", &CaseParameters::d90},
      {"surface_energy", &CaseParameters::surface_energy}};
  for (const auto& [key, field] : numbers)
    if (p.contains(key)) cp.*field = number(p, key, path);
  cp.base_type = text(p, "base_type", path);
  cp.surface_energy_convention = text(p, "surface_energy_convention", path);
  cp.seed = static_cast<std::int64_t>(number(p, "seed", path));
  return o;
}

}  // namespace jam::io_import
