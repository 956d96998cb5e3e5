// jamscope simulate: run a scene file to its duration.
#include <omp.h>

#include <iostream>

#include <cstdio>
#include <cstdlib>

#include "apps/case_options.hpp"
#include "apps/commands.hpp"
#include "apps/number_option.hpp"
#include "apps/run_report.hpp"
#include "apps/run_scene.hpp"
#include "apps/shell_text.hpp"
#include "sim/scene/scene_toml.hpp"
#include "sim/scene/spreading_case.hpp"

namespace jam::app {


void add_simulate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "simulate", "Run the spreading case (a preset plus overrides) or any scene file (TOML, docs/scene-format.md)");
  cmd->footer(
      "Examples:\n"
      "  jamscope simulate --preset quick --gap 400e-6 --base rough --out run1.h5\n"
      "  jamscope simulate --preset smoke --set spread_length=3e-3 --set seed=7 --out smoke.h5 --overwrite\n"
      "  jamscope simulate --preset quick --out run1.h5 --resume      (after Ctrl-C: continue the run)\n"
      "  jamscope simulate --config docs/examples/two_particle_collision.toml --out collision\n"
      "Presets: smoke (300 particles, seconds), quick (4000, minutes), paper (30000, the full case).\n"
      "All values SI (m, s, N).\n"
      "--out RUN.h5 writes the HDF5 dump (docs/dump-format.md: particle frames, contacts, wall signals,\n"
      "case parameters), RUN.xdmf beside it (open that in ParaView; RUN.xdmf2 for its legacy XDMF Reader\n"
      "and VisIt) and RUN.h5.checkpoint, saved at\n"
      "every particle frame. Ctrl-C stops after the current step with a final frame and checkpoint;\n"
      "--resume continues from there to the same result as an uninterrupted run.\n"
      "--out DIR (no .h5) writes DIR/summary.json (run facts, wall forces per frame) and\n"
      "DIR/particles.csv (final state) instead.");
  auto config = std::make_shared<std::string>();
  auto preset = std::make_shared<std::string>();
  auto gap = std::make_shared<double>(0.0);
  auto base = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>("jamscope-run");
  auto threads = std::make_shared<int>(0);
  auto quiet = std::make_shared<bool>(false);
  auto overwrite = std::make_shared<bool>(false);
  auto resume = std::make_shared<bool>(false);
  auto* config_opt = cmd->add_option("--config", *config, "scene file (TOML)")->check(CLI::ExistingFile);
  auto* preset_opt = cmd->add_option("--preset", *preset, "spreading case preset: smoke, quick or paper");
  preset_opt->excludes(config_opt);
  add_exact_number(cmd, "--gap", *gap, "gap height of the blade above the base [m]")->needs(preset_opt);
  cmd->add_option("--base", *base, "base type: rough or smooth")->needs(preset_opt);
  cmd->add_option("--set", *sets, "override a case value, key=value (SI); repeatable")->needs(preset_opt);
  cmd->add_option("--out", *out, "output: a dump RUN.h5 (with RUN.xdmf, RUN.xdmf2, RUN.h5.checkpoint) or a directory")
      ->capture_default_str();
  auto* overwrite_opt = cmd->add_flag("--overwrite", *overwrite, "replace an existing dump (RUN.h5, .xdmf, .xdmf2, .checkpoint)");
  cmd->add_flag("--resume", *resume, "continue an interrupted dump from its checkpoint (same options as that run)")
      ->excludes(overwrite_opt);
  cmd->add_option("--threads", *threads, "OpenMP threads (0: the scene's run.threads, else the default)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet", *quiet, "no progress bar");
  cmd->callback([=] {
    if (config->empty() && preset->empty()) throw CLI::RequiredError("--config or --preset");
    Scene scene;
    SpreadingCase spreading_case;
    if (!preset->empty()) {
      SpreadingCase& c = spreading_case;
      c = spreading_case_from(*preset, *gap, *base, *sets);
      for (const auto& w : check_spreading_case(c)) std::fprintf(stderr, "jamscope: warning: %s\n", w.c_str());
      scene = build_spreading_scene(c);
    } else {
      scene = load_scene_file(*config);
    }
    if (*threads > 0) scene.run.threads = *threads;
    if (!is_dump_path(*out)) {
      if (*resume) throw CLI::ValidationError("--resume", "needs a dump to continue: --out RUN.h5");
      run_scene(scene, *out, !*quiet);
      return;
    }
    DumpRunRequest rq;
    rq.out = *out;
    rq.progress = !*quiet;
    rq.overwrite = *overwrite;
    rq.resume = *resume;
    if (!preset->empty()) rq.spreading = spreading_case;
    // The options that chose the inputs, for the resume hint (threads and quiet do not matter).
    std::string inputs;
    if (!preset->empty()) {
      inputs = case_option_words(*preset, *gap, *base, *sets);
    } else {
      inputs = "--config " + shell_word(*config);
    }
    rq.inputs = inputs;
    // Interrupted: exit 130 (128 + SIGINT) without a further message; the run said how to resume.
    if (!run_scene_to_dump(scene, rq)) throw CLI::RuntimeError(130);
  });
}

}  // namespace jam::app
