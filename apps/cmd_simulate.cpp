// jamscope simulate: run a scene file to its duration.
#include <omp.h>

#include <iostream>

#include "apps/commands.hpp"
#include "apps/run_report.hpp"
#include "apps/run_scene.hpp"
#include "sim/scene_toml.hpp"

namespace jam::app {

void add_simulate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate", "Run a scene file (TOML, see docs/scene-format.md)");
  cmd->footer(
      "Examples:\n"
      "  jamscope simulate --config docs/examples/two_particle_collision.toml --out collision\n"
      "  jamscope simulate --config scene.toml --threads 2 --out run1\n"
      "Writes OUT/summary.json (run facts, wall forces per frame) and OUT/particles.csv (final state, SI).");
  auto config = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>("jamscope-run");
  auto threads = std::make_shared<int>(0);
  auto quiet = std::make_shared<bool>(false);
  cmd->add_option("--config", *config, "scene file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", *out, "output directory")->capture_default_str();
  cmd->add_option("--threads", *threads, "OpenMP threads (0: the scene's run.threads, else the default)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet", *quiet, "no progress bar");
  cmd->callback([=] {
    Scene scene = load_scene_file(*config);
    if (*threads > 0) scene.run.threads = *threads;
    run_scene(scene, *out, !*quiet);
  });
}

}  // namespace jam::app
