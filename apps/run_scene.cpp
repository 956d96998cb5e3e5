#include "apps/run_scene.hpp"

#include <omp.h>

#include <cstdio>

#include "apps/run_report.hpp"
#include "sim/world.hpp"

namespace jam::app {

void run_scene(const Scene& scene, const std::string& out_dir, bool progress) {
  if (scene.run.threads > 0) omp_set_num_threads(scene.run.threads);
  World w = make_world(scene);
  const double t_r = rayleigh_time(scene);
  std::printf("jamscope: %s: %zu particles, %zu walls, dt = %.4g s (%.3f t_R), %.4g s to simulate\n",
              scene.source_file.c_str(), w.p.size(), w.walls.size(), w.dt, w.dt / t_r, scene.run.duration);
  std::fflush(stdout);  // before the progress bar on stderr
  WallTrace trace;
  RunCallbacks cb;
  cb.on_output = [&](const World& ww) { trace.record(ww); };
  if (progress) cb.on_progress = [&](const World& ww, double el) { print_progress(ww, scene.run.duration, el); };
  const RunStats st = run_until(w, scene.run.duration, scene.run.output_interval, cb);
  if (progress) print_progress(w, scene.run.duration, st.wall_seconds);
  print_summary(w, st, trace, t_r);
  write_outputs(out_dir, w, st, trace, t_r, scene.source_file);
  std::printf("  outputs             %s/summary.json, %s/particles.csv\n", out_dir.c_str(), out_dir.c_str());
}

}  // namespace jam::app
