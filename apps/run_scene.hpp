#pragma once
#include <functional>
#include <optional>
#include <string>

#include "sim/core/run_loop.hpp"
#include "sim/core/world.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/spreading_case.hpp"

namespace jam::app {

// Directory mode (also `jamscope demo`): builds the world, runs it to scene.run.duration
// with progress, prints the summary and writes out_dir/summary.json and particles.csv.
void run_scene(const Scene& scene, const std::string& out_dir, bool progress);

// True for an output path that names a dump (ends in ".h5"); anything else is a directory.
bool is_dump_path(const std::string& out);

struct DumpRunRequest {
  std::string out;         // the dump, "run.h5"; beside it run.xdmf and run.h5.checkpoint
  bool progress = true;
  bool overwrite = false;  // replace an existing dump (else: an error before any work)
  bool resume = false;     // continue the dump from its checkpoint
  // The case the scene was built from: its timeline for /parameters and its output
  // intervals for the schedule. Empty for a scene file (frames every run.output_interval).
  std::optional<SpreadingCase> spreading;
  // The command-line options that chose the inputs ("--preset smoke --gap 3e-4"), for the
  // resume hint after Ctrl-C.
  std::string inputs;
  // The whole command that continues this run, when it is not `jamscope simulate
  // INPUTS --out OUT --resume` (e.g. `jamscope run ... --out DIR`).
  std::string resume_command;
  // Asked at every particle frame: true ends the run there as complete (e.g. the heap is
  // at rest). `finished_rule` describes it for the fingerprint, so a resume with another
  // rule is refused.
  std::function<bool(const World&)> finished_when;
  std::string finished_rule;
  // When set, receives this session's steps, particle-steps and wall time.
  RunStats* stats = nullptr;
};

// Dump mode: checks the outputs before any work, runs the scene writing the dump, its XDMF
// sidecar and a checkpoint at every particle frame, prints the summary. Ctrl-C (SIGINT) or
// SIGTERM ends the run after the current step with a final frame and checkpoint. Returns
// false when it was stopped that way (the run can be resumed), true when it reached the end.
bool run_scene_to_dump(const Scene& scene, const DumpRunRequest& request);

}  // namespace jam::app
