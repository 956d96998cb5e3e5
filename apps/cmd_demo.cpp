// jamscope demo: the built-in small scene, end to end.
#include "apps/commands.hpp"
#include "apps/run_scene.hpp"
#include "sim/scene/demo_scene.hpp"

namespace jam::app {

void add_demo_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "Run the built-in demo: a small cohesive heap pushed by a blade over a rough base");
  cmd->footer(
      "Examples:\n"
      "  jamscope demo --out demo-output\n"
      "  jamscope demo --particles 600 --gap 300e-6 --threads 2\n"
      "Lengths in metres, speeds in m/s, times in seconds.");
  auto o = std::make_shared<DemoOptions>();
  auto out = std::make_shared<std::string>("demo-output");
  auto threads = std::make_shared<int>(0);
  cmd->add_option("--out", *out, "output directory")->capture_default_str();
  cmd->add_option("--particles", o->particles, "heap size")->check(CLI::Range(1, 1000000))->capture_default_str();
  cmd->add_option("--gap", o->gap, "gap height of the blade above the base [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--speed", o->blade_speed, "blade speed [m/s]")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--duration", o->duration, "simulated time [s]")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--seed", o->seed, "random seed (sizes, positions)")->capture_default_str();
  cmd->add_option("--threads", *threads, "OpenMP threads (0: default)")->check(CLI::NonNegativeNumber);
  cmd->callback([=] {
    Scene s = demo_scene(*o);
    s.run.threads = *threads;
    s.run.output_interval = 1e-3;
    run_scene(s, *out, true);
  });
}

}  // namespace jam::app
