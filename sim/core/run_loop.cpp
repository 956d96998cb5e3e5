#include "sim/core/run_loop.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "sim/core/integrate.hpp"

namespace jam {

StepLoopResult run_steps(World& world, std::int64_t end_step, const StepLoop& loop) {
  StepLoopResult r;
  const double t0 = omp_get_wtime();
  double last_progress = t0;
  while (world.step < end_step) {
    if (loop.stop && loop.stop(world)) {
      r.stopped = true;
      break;
    }
    advance(world);
    ++r.stats.steps;
    r.stats.particle_steps += static_cast<double>(world.p.size());
    if (loop.after_step && loop.after_step(world)) {
      r.finished_early = true;
      break;
    }
    if (loop.on_progress && (world.step & 63) == 0) {
      const double now = omp_get_wtime();
      if (now - last_progress >= loop.progress_period) {
        loop.on_progress(world, now - t0);
        last_progress = now;
      }
    }
  }
  r.stats.wall_seconds = omp_get_wtime() - t0;
  return r;
}

RunStats run_until(World& world, double end_time, double output_interval, const RunCallbacks& cb) {
  // Outputs fall on whole steps: the step count of each output time is exact,
  // so runs of equal input write equal frames.
  const auto step_of = [&](double t) { return static_cast<std::int64_t>(std::llround(t / world.dt)); };
  const std::int64_t end_step = step_of(end_time);
  const std::int64_t every = output_interval > 0.0 ? std::max<std::int64_t>(1, step_of(output_interval)) : 0;
  if (cb.on_output) cb.on_output(world);
  StepLoop loop;
  loop.after_step = [&](const World& ww) {
    if (cb.on_output && ((every > 0 && ww.step % every == 0) || ww.step == end_step)) cb.on_output(ww);
    return false;
  };
  loop.on_progress = cb.on_progress;
  loop.progress_period = cb.progress_period;
  return run_steps(world, end_step, loop).stats;
}

}  // namespace jam
