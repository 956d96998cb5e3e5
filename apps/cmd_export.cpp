// jamscope export lammps: the spreading case as a LAMMPS deck (sim/output/lammps_deck.hpp)
// plus the manifest that lets `jamscope import DIR` read the run back without options.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/io_import/exported_deck.hpp"
#include "apps/case_options.hpp"
#include "apps/case_runner.hpp"
#include "apps/commands.hpp"
#include "apps/number_option.hpp"
#include "apps/shell_text.hpp"
#include "sim/output/lammps_deck.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/io_message.hpp"

namespace jam::app {

namespace fs = std::filesystem;

namespace {

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream o(p, std::ios::binary);
  o << text;
  o.close();
  if (!o) throw IoError(p.string() + ": cannot write");
}

nlohmann::json manifest_of(const LammpsDeck& d, const SpreadingCase& c, const std::string& command) {
  const LammpsDeckFiles& f = d.files;
  const SpreadingLayout& l = d.layout;
  nlohmann::json files = {{"input", f.input},         {"resume_input", f.resume_input},
                          {"resume_script", f.resume_script}, {"data", f.data}, {"particles", f.particles},
                          {"pairs", f.pairs},         {"blade_contacts", f.blade_contacts},
                          {"signals", f.signals},     {"complete", f.complete}};
  if (c.base == BaseType::rough)
    files["base_caps"] = f.base_caps;
  else
    files["base_contacts"] = f.base_contacts;
  nlohmann::json p = {{"gap_height", c.gap_height},
                      {"blade_speed", c.blade_speed},
                      {"blade_thickness", c.blade_thickness},
                      {"lift_start_time", l.lift_start_time},
                      {"motion_start_time", l.motion_start_time},
                      {"blade_start_x", l.blade_start_x},
                      {"base_type", c.base == BaseType::rough ? "rough" : "smooth"},
                      {"base_top_z", 0.0},
                      {"layer_x_min", l.layer_x_min},
                      {"layer_x_max", l.layer_x_max},
                      {"d90", heap_d90(c)},
                      {"surface_energy", c.surface_energy},
                      {"surface_energy_convention", adhesion_convention_name(c.contact.adhesion_convention)},
                      {"seed", c.seed}};
  if (c.base == BaseType::rough) p["base_roughness_ra"] = d.base_roughness_ra;
  return {{"format", io_import::kExportFormat},
          {"version", io_import::kExportFormatVersion},
          {"command", command},
          {"time_step", d.time_step},
          {"steps", d.steps},
          {"files", files},
          // pairs.dump: patom1 patom2, pair/local fx fy fz (the normal force on the first),
          // p1-p3 (the tangential force on it), p10-p12 (x1 - x2).
          {"pair_columns", "id1 id2 fnx fny fnz ftx fty ftz - - -"},
          // fix wall/gran ... contacts: flag, force on the particle, the wall point.
          {"wall_columns", "id x y z contact fx fy fz cpx cpy cpz"},
          {"signal_columns", "step time base_fx base_fy base_fz blade_fx blade_fy blade_fz blade_x blade_z"},
          {"parameters", p}};
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("export", "Write the spreading case for another code (LAMMPS)");
  cmd->require_subcommand(1);
  auto* lmp = cmd->add_subcommand(
      "lammps", "The spreading case as a LAMMPS deck (pair granular JKR, MPI): in.jamscope, case.data, README.txt");
  lmp->footer(
      "Examples:\n"
      "  jamscope export lammps --preset quick --gap 400e-6 --base rough --out lmp-quick\n"
      "  cd lmp-quick && mpirun -np 4 lmp -in in.jamscope && cd ..\n"
      "  jamscope import lmp-quick --out lmp-quick.h5 && jamscope analyse lmp-quick.h5 --out lmp-quick-analysis\n"
      "Takes the case options of 'jamscope simulate' (--preset, --gap, --base, --set). The deck holds the same\n"
      "deposited heap (same seed), the rough base's caps as frozen particles, the blade as a moving block\n"
      "region; DIR/README.txt maps every parameter onto LAMMPS's terms and lists what differs. All values SI.\n"
      "docs/lammps.md: running it on a cluster, the mapping, the cross-check against jamscope.");
  auto preset = std::make_shared<std::string>();
  auto gap = std::make_shared<double>(0.0);
  auto base = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto overwrite = std::make_shared<bool>(false);
  lmp->add_option("--preset", *preset, "spreading case preset: smoke, quick or paper")->required();
  add_exact_number(lmp, "--gap", *gap, "gap height of the blade above the base [m]");
  lmp->add_option("--base", *base, "base type: rough or smooth");
  lmp->add_option("--set", *sets, "override a case value, key=value (SI); repeatable");
  lmp->add_option("--out", *out, "the deck folder to write")->required();
  lmp->add_flag("--overwrite", *overwrite, "replace an existing deck folder (one that export wrote)");
  lmp->callback([=] {
    const SpreadingCase c = spreading_case_from(*preset, *gap, *base, *sets);
    // LAMMPS has one friction cap and one rolling cap, jamscope's "offset" (mu |F_ne + 2
    // F_pulloff|). The default friction cap "net" is exported with the difference listed in README.txt;
    // a cap asked for by name that LAMMPS does not have is refused.
    if (c.contact.friction_limit == FrictionLimit::hertz || c.contact.friction_limit == FrictionLimit::net_on_walls)
      throw ConfigError("--set", "friction_limit",
                        std::string("the LAMMPS export cannot express \"") + friction_limit_name(c.contact.friction_limit) +
                            "\": LAMMPS caps friction on |F_ne + 2 F_pulloff|, which is friction_limit=offset");
    if (c.contact.rolling_limit == RollingLimit::hertz)
      throw ConfigError("--set", "rolling_limit",
                        "the LAMMPS export cannot express \"hertz\": LAMMPS caps rolling on |F_ne + 2 F_pulloff|, which "
                        "is rolling_limit=offset");
    for (const auto& w : check_spreading_case(c)) std::fprintf(stderr, "jamscope: warning: %s\n", w.c_str());
    const std::string command =
        "jamscope export lammps " + case_option_words(*preset, *gap, *base, *sets) + " --out " + shell_word(*out);
    const LammpsDeck deck = make_lammps_deck(c, command);

    const fs::path dir(*out);
    std::error_code ec;
    if (fs::exists(dir, ec)) {
      if (!*overwrite) throw IoError(dir.string() + ": already exists (pass --overwrite to replace it)");
      if (!io_import::is_exported_deck(dir.string()))
        throw IoError(dir.string() + ": exists and is not a deck folder of jamscope export (no " +
                      io_import::kExportManifest + "): not replaced");
    }
    // Written beside, then moved into place: an interrupted export leaves no half deck.
    const fs::path tmp = dir.string() + ".export-tmp";
    fs::remove_all(tmp, ec);
    if (!fs::create_directories(tmp, ec) || ec)
      throw IoError(tmp.string() + ": cannot create the deck folder: " + ec.message());
    try {
      const LammpsDeckFiles& f = deck.files;
      write_text(tmp / f.input, deck.input);
      write_text(tmp / f.resume_input, deck.resume_input);
      write_text(tmp / f.resume_script, deck.resume_script);
      fs::permissions(tmp / f.resume_script, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                      fs::perm_options::add);
      write_text(tmp / f.data, deck.data);
      if (!deck.base_caps.empty()) write_text(tmp / f.base_caps, deck.base_caps);
      write_text(tmp / f.readme, deck.readme);
      write_text(tmp / f.manifest, manifest_of(deck, c, command).dump(2) + "\n");
      if (fs::exists(dir, ec)) fs::remove_all(dir, ec);
      fs::rename(tmp, dir, ec);
      if (ec) throw IoError(dir.string() + ": cannot move the deck into place: " + ec.message());
    } catch (...) {
      fs::remove_all(tmp, ec);
      throw;
    }
    std::cout << "jamscope export lammps: wrote " << dir.string() << "/ (" << deck.particles << " particles"
              << (deck.caps > 0 ? ", " + std::to_string(deck.caps) + " base caps" : std::string()) << ", "
              << deck.steps << " steps of " << schema::number_text(deck.time_step) << " s)\n"
              << "Run:    cd " << shell_word(dir.string()) << " && mpirun -np 2 lmp -in " << deck.files.input << "\n"
              << "Import: jamscope import " << shell_word(dir.string()) << " --out run.h5\n"
              << "The mapping and what differs: " << (dir / deck.files.readme).string() << "\n";
  });
}

}  // namespace jam::app
