// jamscope import: LIGGGHTS / LAMMPS text output (dump custom, dump local of
// pair/gran/local and wall/gran/local, a fix print table) -> a dump in schema v1 that
// `jamscope analyse` reads unchanged. The conversion is analysis/io_import; this file maps
// the command line onto its options and prints what it did (docs/import.md).
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/io_import/exported_deck.hpp"
#include "analysis/io_import/import_dump.hpp"
#include "apps/commands.hpp"
#include "apps/shell_text.hpp"
#include "sim/schema/errors.hpp"

namespace jam::app {

namespace {

// The command as typed (options in CLI11's order), for /parameters config.
std::string command_line(const CLI::App& cmd) {
  std::string line = "jamscope import";
  for (const CLI::Option* o : cmd.get_options()) {
    if (o->count() == 0 || o->get_name() == "--help") continue;
    const bool positional = o->get_lnames().empty() && o->get_snames().empty();
    const std::string flag = positional ? "" : (o->get_lnames().empty() ? "-" + o->get_snames()[0]
                                                                         : "--" + o->get_lnames()[0]);
    if (o->get_expected_min() == 0) {
      line += " " + flag;
      continue;
    }
    for (const auto& r : o->results()) line += (positional ? " " : " " + flag + " ") + shell_word(r);
  }
  return line;
}

// "NAME=FILE" or "FILE" (a file named by mesh id through --mesh-walls).
io_import::WallContacts wall_spec(const std::string& spec) {
  std::error_code ec;
  const std::size_t eq = spec.find('=');
  if (std::filesystem::exists(spec, ec) || eq == std::string::npos ||
      spec.substr(0, eq).find('/') != std::string::npos) {
    return {"", spec};
  }
  if (eq == 0) throw ConfigError("command line", "--wall-contacts", "expected NAME=FILE, got '" + spec + "'");
  return {spec.substr(0, eq), spec.substr(eq + 1)};
}

void print_import(const io_import::ImportReport& r, bool quiet) {
  if (quiet) return;
  std::cout << "jamscope import: wrote " << r.output << ": " << r.slots << " particles";
  if (r.slots_sometimes_empty > 0) std::cout << " (" << r.slots_sometimes_empty << " absent from some frames)";
  std::cout << ", " << r.particle_frames << " particle frames, " << r.contact_frames << " contact frames ("
            << r.contact_rows << " contacts), " << r.samples << " wall-signal samples\n";
  for (const auto& n : r.notes) std::cout << "  note: " << n << "\n";
  std::cout << "Analyse it with: jamscope analyse " << r.output << " --out "
            << std::filesystem::path(r.output).replace_extension("").string() << "-analysis\n";
}

}  // namespace

void add_import_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "import",
      "Convert LIGGGHTS/LAMMPS text output (dump custom particles, dump local contacts of "
      "pair/gran/local and wall/gran/local, a fix print table of wall forces) into a dump that "
      "'jamscope analyse' reads");
  cmd->footer(
      "Examples:\n"
      "  jamscope import post/particles.dump --time-step 1e-6 --out run.h5\n"
      "  jamscope import post/particles.dump --time-step 1e-6 --out run.h5 \\\n"
      "    --pair-contacts post/pairs.dump \\\n"
      "    --pair-columns \"x1 y1 z1 x2 y2 z2 id1 id2 periodic fx fy fz fnx fny fnz ftx fty ftz delta\" \\\n"
      "    --wall-contacts post/walls.dump --mesh-walls \"0=base 1=blade\" \\\n"
      "    --wall-columns \"cpx cpy cpz x y z mesh tri id fx fy fz fnx fny fnz ftx fty ftz delta\" \\\n"
      "    --signals post/walls.txt \\\n"
      "    --signal-columns \"step base_fx base_fy base_fz blade_fx blade_fy blade_fz blade_x blade_z\" \\\n"
      "    --gap-height 4e-4 --blade-speed 0.05 --blade-thickness 1e-3 --base-type rough --base-top-z 0 \\\n"
      "    --motion-start-time 0.02 --blade-start-x 1e-3 --layer-x-min 5e-3 --layer-x-max 35e-3\n"
      "  jamscope analyse run.h5 --out run-analysis\n"
      "  jamscope import lmp-deck --out run.h5       (a folder of 'jamscope export lammps', after LAMMPS ran it)\n"
      "  jamscope import post/dump*.liggghts --time-step 1e-6 --out run.h5 --signals log.lammps \\\n"
      "    --signal-columns \"step time -base_fx -base_fy -base_fz blade_fx blade_fy blade_fz\" --drop-incomplete-last \\\n"
      "    --blade-start-x 1e-3 --blade-speed 0.05 --motion-start-time 0.02 --base-top-z 0 --gap-height 4e-4\n"
      "Column names: '-' (or any unknown name) skips a column; '-NAME' in --signal-columns marks a\n"
      "column holding minus NAME. Wall names: base (id -1), blade (-2), others -3, -4 ... in the\n"
      "order given. All values SI; time = step x --time-step. Formats, the LIGGGHTS commands that\n"
      "write these files and the sign conventions: docs/import.md.");

  auto o = std::make_shared<io_import::ImportOptions>();
  auto walls = std::make_shared<std::vector<std::string>>();
  auto mesh_walls = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  auto particle_files = std::make_shared<std::vector<std::string>>();
  cmd->add_option("particles", *particle_files,
                  "dump custom file(s) of the particles (id type x y z vx vy vz radius ...); several files of one "
                  "run (dump*.txt, one snapshot each) are read in the order of their first step; or the folder "
                  "of a deck 'jamscope export lammps' wrote, after its run (its manifest gives every option)")
      ->required();
  cmd->add_option("--out", o->output, "the dump to write (HDF5, dump schema v1)")->required();
  cmd->add_flag("--overwrite", o->overwrite, "replace an existing --out");
  cmd->add_flag("--drop-incomplete-last", o->drop_incomplete_last,
                "import a run that stopped early: a last snapshot cut short by the end of its file is dropped "
                "(with a note) instead of failing the import");
  auto* time_step_opt =
      cmd->add_option("--time-step", o->time_step, "the simulation's time step [s]: time = step x this (required "
                                                   "unless importing an exported deck's folder)");
  cmd->add_option("--pair-contacts", o->pair_contacts, "dump local file of compute pair/gran/local");
  cmd->add_option("--pair-columns", o->pair_columns,
                  "meaning of each of its columns: id1 id2 fx fy fz fnx fny fnz ftx fty ftz delta cpx cpy cpz "
                  "x1 y1 z1 x2 y2 z2 (default: the ENTRIES header)");
  cmd->add_option("--base-particles", o->base_particles,
                  "dump custom snapshot (id type x y z vx vy vz radius) of frozen spheres that form the base (a "
                  "rough base of caps): pair contacts with them become base contacts");
  cmd->add_option("--wall-contacts", *walls,
                  "dump local file of compute wall/gran/local (or dump custom of LAMMPS' fix wall/gran ... contacts "
                  "array, with a contact column): NAME=FILE for one wall (base, blade, ...), or FILE with a mesh "
                  "column and --mesh-walls (repeatable)");
  cmd->add_option("--wall-columns", o->wall_columns,
                  "meaning of each column of the wall files: id (the particle) mesh fx fy fz fnx fny fnz ftx fty ftz "
                  "delta cpx cpy cpz (contact point) x y z (particle centre) contact (LAMMPS' per-atom flag)");
  cmd->add_option("--mesh-walls", *mesh_walls, "wall name of each mesh id of the wall files, e.g. \"0=base 1=blade\"");
  cmd->add_option("--signals", o->signals,
                  "table of wall signals with a header line (fix print output), or a whole LAMMPS/LIGGGHTS log "
                  "(its thermo tables)");
  cmd->add_option("--signal-columns", o->signal_columns,
                  "meaning of each of its columns: step time base_fx base_fy base_fz blade_fx blade_fy blade_fz "
                  "blade_x blade_z (default: the header's names)");
  cmd->add_option("--author", o->author, "the /h5md author name (default: $USER)");
  cmd->add_flag("--quiet", *quiet, "no report on stdout");

  // /parameters, SI; absent ones are not written.
  struct Number {
    const char* flag;
    std::optional<double> io_import::CaseParameters::*member;
    const char* help;
  };
  const Number numbers[] = {
      {"--gap-height", &io_import::CaseParameters::gap_height, "blade gap above the base top [m]"},
      {"--blade-speed", &io_import::CaseParameters::blade_speed, "blade speed along +x [m/s]"},
      {"--blade-thickness", &io_import::CaseParameters::blade_thickness, "blade thickness along x [m]"},
      {"--lift-start-time", &io_import::CaseParameters::lift_start_time, "when the blade starts rising [s]"},
      {"--motion-start-time", &io_import::CaseParameters::motion_start_time, "when the blade starts moving along x [s]"},
      {"--blade-start-x", &io_import::CaseParameters::blade_start_x, "x of the blade's front face then [m]"},
      {"--base-top-z", &io_import::CaseParameters::base_top_z, "z of the base top [m]"},
      {"--base-roughness-ra", &io_import::CaseParameters::base_roughness_ra, "Ra of the base [m]"},
      {"--layer-x-min", &io_import::CaseParameters::layer_x_min, "start of the layer region along x [m]"},
      {"--layer-x-max", &io_import::CaseParameters::layer_x_max, "end of the layer region along x [m]"},
      {"--d90", &io_import::CaseParameters::d90, "D90 of the powder [m]"},
      {"--surface-energy", &io_import::CaseParameters::surface_energy, "surface energy [J/m2]"},
  };
  auto values = std::make_shared<std::vector<double>>(std::size(numbers), 0.0);
  std::vector<CLI::Option*> number_options;
  for (std::size_t i = 0; i < std::size(numbers); ++i)
    number_options.push_back(cmd->add_option(numbers[i].flag, (*values)[i], numbers[i].help));
  auto base_type = std::make_shared<std::string>();
  auto convention = std::make_shared<std::string>();
  auto seed = std::make_shared<std::int64_t>(0);
  auto* base_type_opt = cmd->add_option("--base-type", *base_type, "rough or smooth");
  auto* convention_opt =
      cmd->add_option("--surface-energy-convention", *convention, "edem (w = 2 gamma) or work_of_adhesion");
  auto* seed_opt = cmd->add_option("--seed", *seed, "the run's random seed");

  cmd->callback([=] {
    if (particle_files->size() == 1 && io_import::is_exported_deck(particle_files->front())) {
      // Everything but the output comes from the manifest; a file option would be ignored.
      for (const CLI::Option* opt : cmd->get_options()) {
        const std::string name = opt->get_name();
        if (opt->count() > 0 && name != "particles" && name != "--out" && name != "--overwrite" &&
            name != "--drop-incomplete-last" && name != "--author" && name != "--quiet")
          throw ConfigError("command line", name,
                            "not with the folder of an exported deck: its manifest (" +
                                std::string(io_import::kExportManifest) + ") gives the files and the parameters");
      }
      io_import::ImportOptions opts = io_import::exported_deck_options(particle_files->front(), o->drop_incomplete_last);
      opts.output = o->output;
      opts.overwrite = o->overwrite;
      opts.author = o->author;
      opts.command_line = command_line(*cmd);
      print_import(io_import::import_liggghts(opts), *quiet);
      return;
    }
    if (time_step_opt->count() == 0) throw CLI::RequiredError("--time-step");
    io_import::ImportOptions opts = *o;
    opts.particles = particle_files->front();
    opts.more_particles.assign(particle_files->begin() + 1, particle_files->end());
    for (std::size_t i = 0; i < number_options.size(); ++i)
      if (number_options[i]->count() > 0) opts.parameters.*(numbers[i].member) = (*values)[i];
    if (base_type_opt->count() > 0) opts.parameters.base_type = *base_type;
    if (convention_opt->count() > 0) opts.parameters.surface_energy_convention = *convention;
    if (seed_opt->count() > 0) opts.parameters.seed = *seed;
    for (const auto& w : *walls) opts.wall_contacts.push_back(wall_spec(w));
    opts.mesh_walls = io_import::parse_mesh_walls(*mesh_walls, "--mesh-walls");
    opts.command_line = command_line(*cmd);

    print_import(io_import::import_liggghts(opts), *quiet);
  });
}

}  // namespace jam::app
