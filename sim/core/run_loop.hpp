#pragma once
// Drives a world to its end time, calling back at every output time and, at
// most every `progress_period` seconds of wall clock, for progress displays.
#include <functional>

#include "sim/core/world.hpp"

namespace jam {

struct RunCallbacks {
  std::function<void(const World&)> on_output;    // at t = 0, every output interval, and the end
  std::function<void(const World&, double elapsed_s)> on_progress;
  double progress_period = 1.0;  // [s] wall clock
};

struct RunStats {
  std::int64_t steps = 0;
  double wall_seconds = 0.0;
  double particle_steps = 0.0;
};

// Runs from w.time to end_time; output_interval <= 0 gives outputs at the
// start and the end only.
RunStats run_until(World& w, double end_time, double output_interval, const RunCallbacks& cb);

}  // namespace jam
