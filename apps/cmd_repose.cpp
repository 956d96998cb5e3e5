// jamscope repose: the angle of repose of the heap in a dump's particle frame (any code's
// dump in the schema), measured from the particles (analysis/repose, docs/calibration.md).
#include <toml++/toml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <string>

#include "analysis/dump/dump_reader.hpp"
#include "analysis/repose/repose_angle.hpp"
#include "analysis/repose/repose_outputs.hpp"
#include "analysis/formats/staged_files.hpp"
#include "apps/commands.hpp"
#include "apps/funnel_runner.hpp"
#include "apps/shell_text.hpp"
#include "apps/number_option.hpp"
#include "sim/schema/errors.hpp"

namespace jam::app {

namespace {

struct ReposeOptions {
  std::string dump, out, base_z = "dump";
  long frame = -1;
  repose::ReposeParams params;
  bool density_given = false;
  // The funnel test (--preset): simulate, then measure.
  std::string preset;
  std::vector<std::string> sets;
  int threads = 0;
  bool overwrite = false, quiet = false;
  std::vector<std::string> argv;  // the command line, for the resume hint
};

// The particle density of the dump's own scene: every [[materials]] density in
// /parameters/config, when they agree. nullopt with the reason otherwise.
std::optional<double> density_from_config(const dump::Parameters& p, std::string& why) {
  if (!p.config) {
    why = "the dump has no /parameters/config";
    return std::nullopt;
  }
  toml::table t;
  try {
    t = toml::parse(*p.config);
  } catch (const toml::parse_error&) {
    why = "/parameters/config is not a jamscope scene (TOML)";
    return std::nullopt;
  }
  std::set<double> densities;
  if (const toml::array* m = t["materials"].as_array())
    for (const toml::node& n : *m)
      if (const auto* tab = n.as_table())
        if (auto d = (*tab)["density"].value<double>()) densities.insert(*d);
  if (densities.size() != 1) {
    why = densities.empty() ? "/parameters/config names no material density"
                            : "/parameters/config has " + std::to_string(densities.size()) + " material densities";
    return std::nullopt;
  }
  return *densities.begin();
}

nlohmann::json run_repose(ReposeOptions o) {
  const dump::Dump d = dump::open_dump(o.dump);
  const std::size_t frames = d.particle_frame_count();
  if (frames == 0) throw IoError(o.dump + ": /particles/grains/position: expected at least one particle frame, got none");
  if (o.frame >= static_cast<long>(frames))
    throw ConfigError("command line", "--frame",
                      "expected a particle frame of " + o.dump + " (0 .. " + std::to_string(frames - 1) + "), got " +
                          std::to_string(o.frame));
  const std::size_t k = o.frame < 0 ? frames - 1 : static_cast<std::size_t>(o.frame);
  const dump::ParticleFrame f = d.read_particle_frame(k);

  repose::HeapInput heap;
  heap.source = o.dump;
  heap.position = f.position;
  heap.radius = f.radius;
  heap.period_y = f.period[1];
  if (o.base_z == "dump") {
    heap.base_z = d.parameters().base_top_z;
    heap.base_from = "/parameters/base_top_z";
  } else if (o.base_z == "lowest") {
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double bottom = f.position[i][2] - f.radius[i];
      if (!heap.base_z || bottom < *heap.base_z) heap.base_z = bottom;
    }
    heap.base_from = "the lowest particle bottom (--base-z lowest)";
  } else {
    double z = 0.0;
    std::size_t used = 0;
    try {
      z = std::stod(o.base_z, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != o.base_z.size() || !std::isfinite(z))
      throw ConfigError("command line", "--base-z", "expected a height [m], 'dump' or 'lowest', got '" + o.base_z + "'");
    heap.base_z = z;
    heap.base_from = "--base-z";
  }
  std::string density_note;
  if (!o.density_given) {
    if (auto rho = density_from_config(d.parameters(), density_note)) o.params.particle_density = *rho;
  }
  repose::Repose r = repose::measure_repose(heap, o.params);
  if (!density_note.empty()) r.notes.push_back("no bulk density: the particle density is unknown (" + density_note + "); give --particle-density");

  const repose::FrameInfo info{k, frames, f.time};
  // Everything is measured and drawn before anything is written.
  const std::string json = repose::repose_json(r, info).dump(2) + "\n";
  const std::string csv = repose::repose_profile_csv(r);
  const std::vector<std::uint8_t> png = repose::repose_profile_png(r);
  const std::string page = repose::repose_page(r, info, png);
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) throw IoError(o.out + ": cannot create the output folder: " + ec.message());
  formats::StagedFiles staged(o.out);
  staged.add("repose_profile.csv", csv);
  staged.add("repose_profile.png", png.data(), png.size());
  staged.add("repose.html", page);
  staged.add("repose.json", json);
  staged.commit();

  const double deg = 180.0 / std::numbers::pi;
  std::printf("%s: frame %zu of %zu (t = %.4g s), %zu particles, a %s\n", o.dump.c_str(), k, frames, f.time,
              r.particle_count, r.geometry.c_str());
  std::printf("  angle of repose  %.2f deg, spread %.2f deg over %zu directions (r^2 %.3f)\n", r.angle_mean * deg,
              r.angle_spread * deg, r.fitted_directions, r.r_squared);
  std::printf("  heap             %.3f mm high, base radius %.3f mm; solid fraction %s\n", r.heap_height * 1e3,
              r.base_radius * 1e3, r.solid_fraction ? std::to_string(*r.solid_fraction).c_str() : "-");
  for (const std::string& n : r.notes) std::printf("  note: %s\n", n.c_str());
  std::printf("  wrote            %s/{repose.json, repose_profile.csv, repose_profile.png, repose.html}\n", o.out.c_str());
  return nlohmann::json::parse(json);
}

void run_funnel_test(const ReposeOptions& o) {
  if (!o.dump.empty()) throw ConfigError("command line", "dump", "give either a dump or --preset, not both");
  std::string command = "jamscope repose --preset " + shell_word(o.preset);
  for (const auto& s : o.sets) command += " --set " + shell_word(s);
  command += " --out " + shell_word(o.out);
  FunnelRunOptions fo;
  fo.threads = o.threads;
  fo.progress = !o.quiet;
  fo.overwrite = o.overwrite;
  fo.command = command;
  const FunnelOutcome res = run_funnel(o.preset, o.sets, o.out, fo, [&](const std::string& dump, const std::string& dir) {
    ReposeOptions m = o;
    m.dump = dump;
    m.out = dir;
    if (!m.density_given) {  // the funnel test's sand
      m.params.particle_density = funnel_case_from(o.preset, o.sets).particle_density;
      m.density_given = true;
    }
    return run_repose(m);
  });
  // Interrupted: exit 130 (128 + SIGINT); the run said how to continue.
  if (res.interrupted) throw CLI::RuntimeError(130);
  const nlohmann::json& r = res.record;
  std::printf("\njamscope: funnel test %s done: %s, %.0f s simulated at %.3g p-steps/s; %lld particles left in the "
              "funnel\n  record: %s/funnel_run.json\n",
              o.out.c_str(), r.value("end", "").c_str(), r.value("simulate_seconds", 0.0),
              r.value("particle_steps_per_second", 0.0), static_cast<long long>(r.value("retained_in_funnel", 0)),
              o.out.c_str());
}

}  // namespace

void add_repose_command(CLI::App& app) {
  auto o = std::make_shared<ReposeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "repose", "Measure the angle of repose of the heap in a dump: the surface per direction from the highest "
                "particle tops, a line fitted to each slope between 20 and 80 % of the height, their mean and spread");
  cmd->footer(
      "A heap on an open base is measured in azimuthal sectors about its apex (--sectors); a heap in a box periodic "
      "along y, as a ridge with a -x and a +x slope. Outputs are SI (angles in degrees) and listed in "
      "docs/calibration.md.\n"
      "Examples:\n"
      "  jamscope repose funnel1/run.h5 --out funnel1/repose\n"
      "  jamscope repose heap.h5 --frame 12 --sectors 12 --base-z 0 --particle-density 2650 --out heap-repose\n"
      "  jamscope repose imported.h5 --base-z lowest --out other-code-repose\n"
      "  jamscope repose --preset funnel --set rolling_friction=0.6 --out funnel-mu06   (simulate, then measure)");
  cmd->add_option("dump", o->dump, "the dump (schema v1: jamscope's, or imported from LIGGGHTS/LAMMPS)");
  cmd->add_option("--preset", o->preset,
                  "instead of a dump: run the funnel test (funnel, or funnel-smoke for a quick look) into --out, then "
                  "measure its heap; rerun the same command to continue an interrupted test");
  cmd->add_option("--set", o->sets, "funnel test override key=value (SI units), repeatable; keys: " + [] {
    std::string k;
    for (const auto& x : funnel_setting_keys()) k += (k.empty() ? "" : ", ") + x;
    return k;
  }());
  cmd->add_option("--threads", o->threads, "OpenMP threads of the funnel test (default: all)")->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", o->overwrite, "start the funnel test afresh, whatever --out holds");
  cmd->add_flag("--quiet", o->quiet, "no progress bar");
  cmd->add_option("--out", o->out, "output folder (created when missing)")->required();
  cmd->add_option("--frame", o->frame, "the particle frame to measure; default the last")->check(CLI::NonNegativeNumber);
  cmd->add_option("--base-z", o->base_z,
                  "the base's top height [m], or 'dump' (/parameters/base_top_z) or 'lowest' (the lowest particle bottom)")
      ->default_str("dump");
  cmd->add_option("--sectors", o->params.sectors, "azimuthal directions about a cone's axis")->default_str("8");
  add_exact_number(cmd, "--bin-width", o->params.bin_width,
                   "radial bin of the surface [m]; default twice the median particle diameter");
  add_exact_number(cmd, "--fit-low", o->params.fit_low, "lower end of the fit window, a fraction of the heap height (0.2)");
  add_exact_number(cmd, "--fit-high", o->params.fit_high, "upper end of the fit window, a fraction of the heap height (0.8)");
  add_exact_number(cmd, "--particle-density", o->params.particle_density,
                   "particle density [kg m-3] for the bulk density; default the dump's scene's material density")
      ->each([o](const std::string&) { o->density_given = true; });
  cmd->callback([o] {
    if (!o->preset.empty()) return run_funnel_test(*o);
    if (o->dump.empty()) throw ConfigError("command line", "dump", "expected a dump to measure, or --preset funnel");
    run_repose(*o);
  });
}

}  // namespace jam::app
