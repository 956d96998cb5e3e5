#include "sim/core/run_loop.hpp"

#include <omp.h>

#include <cmath>

#include "sim/core/integrate.hpp"

namespace jam {

RunStats run_until(World& w, double end_time, double output_interval, const RunCallbacks& cb) {
  RunStats st;
  const double t0 = omp_get_wtime();
  double last_progress = t0;
  // Outputs fall on whole steps: the step count of each output time is exact,
  // so runs of equal input write equal frames.
  const auto step_of = [&](double t) { return static_cast<std::int64_t>(std::llround(t / w.dt)); };
  const std::int64_t end_step = step_of(end_time);
  const std::int64_t every = output_interval > 0.0 ? std::max<std::int64_t>(1, step_of(output_interval)) : 0;
  if (cb.on_output) cb.on_output(w);
  while (w.step < end_step) {
    advance(w);
    ++st.steps;
    st.particle_steps += static_cast<double>(w.p.size());
    const bool output_now = (every > 0 && w.step % every == 0) || w.step == end_step;
    if (output_now && cb.on_output) cb.on_output(w);
    if (cb.on_progress && (w.step & 63) == 0) {
      const double now = omp_get_wtime();
      if (now - last_progress >= cb.progress_period) {
        cb.on_progress(w, now - t0);
        last_progress = now;
      }
    }
  }
  st.wall_seconds = omp_get_wtime() - t0;
  return st;
}

}  // namespace jam
