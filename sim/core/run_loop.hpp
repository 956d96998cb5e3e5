#pragma once
// The one run loop: steps a world to an end step, asking before each step whether to stop
// (Ctrl-C), after each whether the run is complete, and at most every `progress_period`
// seconds of wall clock calling back for progress displays. run_until (outputs at fixed
// intervals) and the dump writer's run (sim/output/dump_writer.hpp) both drive it.
#include <cstdint>
#include <functional>

#include "sim/core/world.hpp"

namespace jam {

struct RunStats {
  std::int64_t steps = 0;
  double wall_seconds = 0.0;
  double particle_steps = 0.0;
};

struct StepLoop {
  std::function<bool(const World&)> stop;        // before each step: true ends the run, stopped
  std::function<bool(const World&)> after_step;  // after each step: true ends the run, complete
  std::function<void(const World&, double elapsed_s)> on_progress;
  double progress_period = 1.0;  // [s] wall clock
};

struct StepLoopResult {
  RunStats stats;
  bool stopped = false;         // stop() said so before end_step
  bool finished_early = false;  // after_step() said so (possibly at end_step itself)
};

StepLoopResult run_steps(World& world, std::int64_t end_step, const StepLoop& loop);

struct RunCallbacks {
  std::function<void(const World&)> on_output;    // at t = 0, every output interval, and the end
  std::function<void(const World&, double elapsed_s)> on_progress;
  double progress_period = 1.0;  // [s] wall clock
};

// Runs from world.time to end_time; output_interval <= 0 gives outputs at the
// start and the end only.
RunStats run_until(World& world, double end_time, double output_interval, const RunCallbacks& cb);

}  // namespace jam
