// jamscope calibrate: funnel tests over a grid of inputs (or a list of model choices) and
// seeds, the angle-of-repose map and its iso-target curve (docs/calibration.md).
#include <cstdio>
#include <memory>

#include "apps/calibration_sweep.hpp"
#include "apps/child_jobs.hpp"
#include "apps/commands.hpp"
#include "sim/schema/errors.hpp"

namespace jam::app {

void add_calibrate_command(CLI::App& app) {
  auto plan = std::make_shared<CalibrationPlan>();
  auto vary = std::make_shared<std::vector<std::string>>();
  auto points = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "Funnel tests (jamscope repose --preset funnel) over a grid of one or two inputs, or a list of "
                   "model choices, each over seeds: the angle of repose and bulk density per point, and where the "
                   "angle meets the target");
  cmd->footer(
      "Each test runs as a child process in OUT/points/NAME/seed-S; rerun the same command to continue after an "
      "interruption (finished tests are kept). Inputs are the funnel test's --set keys, in SI units.\n"
      "Examples:\n"
      "  jamscope calibrate --vary rolling_friction=0.4:1.2:5 --seeds 1,2,3 --jobs 2 --out cal-mur\n"
      "  jamscope calibrate --vary rolling_friction=0.4:1.2 --vary surface_energy=4e-3:12e-3 --jobs 2 --out cal-2d\n"
      "  jamscope calibrate --point default --point friction_limit=offset --point rolling_stiffness_factor=2.25 "
      "--out choices");
  cmd->add_option("--vary", *vary, "key=lo:hi[:n] (n evenly spaced values, default 3) or key=a,b,c; once or twice");
  cmd->add_option("--point", *points, "instead of --vary: one point, key=value[,key=value] or 'default'; repeatable");
  cmd->add_option("--target-angle", plan->target_angle, "the angle to meet [deg]")->capture_default_str();
  cmd->add_option("--seeds", plan->seeds, "seeds of each point (sizes and positions of the fill)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--preset", plan->preset, "the funnel test's preset (funnel, funnel-smoke)")->capture_default_str();
  cmd->add_option("--set", plan->sets, "funnel test override for every test, key=value (SI); repeatable");
  cmd->add_option("--jobs", plan->jobs, "tests at a time")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--threads", plan->threads, "OpenMP threads per test")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--retries", plan->retries, "extra attempts for a failing test")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", *out, "the calibration's folder (created when missing)")->required();
  cmd->callback([=] {
    CalibrationPlan p = *plan;
    for (const auto& v : *vary) p.vary.push_back(parse_vary(v));
    for (const auto& v : *points) p.points.push_back(parse_point(v));
    const CalibrationOutcome o = run_calibration(p, *out, self_executable());
    if (o.interrupted) {
      std::printf("jamscope calibrate: interrupted: %zu of %zu tests done; rerun the same command to continue\n", o.done,
                  o.tests);
      throw CLI::RuntimeError(130);
    }
    if (o.failed > 0) throw IoError(std::to_string(o.failed) + " of " + std::to_string(o.tests) + " funnel tests failed; see their log.txt");
  });
}

}  // namespace jam::app
