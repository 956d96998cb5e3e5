// jamscope run: one case end to end (simulate -> analyse -> report).
#include <cstdio>
#include <memory>

#include "apps/case_runner.hpp"
#include "apps/commands.hpp"
#include "apps/number_option.hpp"
#include "sim/schema/errors.hpp"

namespace jam::app {

void add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "One spreading case end to end: simulate, analyse, and write its report");
  cmd->footer(
      "Examples:\n"
      "  jamscope run                                   (quick preset, gap 2.0 D90, rough base: minutes)\n"
      "  jamscope run --preset smoke --gap 300e-6 --base smooth --out smoke-run\n"
      "  jamscope run --preset quick --gap-d90 1.5 --seed 2 --threads 2 --out q15\n"
      "Writes OUT/run.h5 (+ .xdmf and .xdmf2 for ParaView, .checkpoint), OUT/analysis/ (summary.json, CSVs, figures),\n"
      "OUT/report.html (self-contained) and OUT/case.json. Ctrl-C stops the simulation with a checkpoint;\n"
      "the same command continues it, and a finished case is not redone. All values SI (m, s, N).");
  auto spec = std::make_shared<formats::CaseSpec>();
  auto gap_d90 = std::make_shared<double>(2.0);
  auto out = std::make_shared<std::string>("jamscope-run");
  auto options = std::make_shared<CaseRunOptions>();
  auto quiet = std::make_shared<bool>(false);
  cmd->add_option("--preset", spec->preset, "spreading case preset: smoke, quick or paper")->capture_default_str();
  auto* gap = add_exact_number(cmd, "--gap", spec->gap_height, "gap height of the blade above the base [m]")
                  ->check(CLI::PositiveNumber);
  cmd->add_option("--gap-d90", *gap_d90, "gap height in D90 of the heap, when --gap is not given")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->excludes(gap);
  cmd->add_option("--base", spec->base, "base type: rough or smooth")->capture_default_str();
  cmd->add_option("--seed", spec->seed, "random seed of the heap (sizes, positions)")->capture_default_str();
  cmd->add_option("--set", spec->sets, "override a case value, key=value (SI); repeatable");
  cmd->add_option("--out", *out, "case folder (created when missing)")->capture_default_str();
  cmd->add_option("--threads", options->threads, "OpenMP threads (0: default)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--overwrite", options->overwrite, "start afresh, replacing what OUT holds");
  cmd->add_flag("--quiet", *quiet, "no progress bar");
  cmd->callback([=] {
    formats::CaseSpec s = *spec;
    if (s.gap_height <= 0.0) {
      formats::CaseSpec probe = s;
      probe.gap_height = 1.0;  // any valid gap: only the heap's D90 is wanted here
      s.gap_height = *gap_d90 * heap_d90(spreading_case_of(probe));
    }
    CaseRunOptions o = *options;
    o.progress = !*quiet;
    const CaseOutcome r = run_case(s, *out, o);
    // Interrupted: exit 130 (128 + SIGINT); the run said how to continue.
    if (r.interrupted) throw CLI::RuntimeError(130);
    print_case_headline(r.record, *out);
  });
}

}  // namespace jam::app
