#include "apps/run_report.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "sim/core/energy.hpp"
#include "sim/output/spread_layer.hpp"

namespace jam::app {

namespace {

std::size_t active_contacts(const World& world) {
  std::size_t c = 0;
  for (auto a : world.nl.active) c += a;
  return c;
}

std::string duration_text(double s) {
  char buf[64];
  if (s < 120.0)
    std::snprintf(buf, sizeof buf, "%.1f s", s);
  else
    std::snprintf(buf, sizeof buf, "%.1f min", s / 60.0);
  return buf;
}

}  // namespace

void print_progress(const World& world, double end_time, double elapsed_s) {
  const double frac = end_time > 0.0 ? std::min(1.0, world.time / end_time) : 1.0;
  const int bar = 30, filled = static_cast<int>(frac * bar);
  const double eta = frac > 0.0 ? elapsed_s * (1.0 - frac) / frac : 0.0;
  const double rate = elapsed_s > 0.0 ? static_cast<double>(world.p.size()) * static_cast<double>(world.step) / elapsed_s : 0.0;
  std::fprintf(stderr, "\r[%-*s] %5.1f%%  t = %.4f s of %.4f s  ETA %s  %.3g particle-steps/s   ", bar,
               std::string(static_cast<std::size_t>(filled), '#').c_str(), 100.0 * frac, world.time, end_time,
               duration_text(eta).c_str(), rate);
  std::fflush(stderr);
}

void print_summary(const World& world, const RunStats& st, const WallTrace& trace, double t_rayleigh) {
  const Energy e = energy(world);
  std::printf("\n== run summary ==\n");
  std::printf("  simulated time      %.6g s in %lld steps, dt = %.4g s (%.3f Rayleigh times)\n", world.time,
              static_cast<long long>(world.step), world.dt, world.dt / t_rayleigh);
  std::printf("  particles           %zu in the box, %lld removed (left the box)\n", world.p.size(),
              static_cast<long long>(world.removed));
  std::printf("  contacts            %zu particle-particle now\n", active_contacts(world));
  if (world.overlap.step >= 0) {
    std::printf("  deepest overlap     %.3f of the smaller radius, ids %lld-%lld at step %lld; %lld pair-steps beyond %.1f\n"
                "                      (a chain squeezed by the kinematic blade: a jam, not an error)\n",
                world.overlap.deepest, static_cast<long long>(world.overlap.id_i), static_cast<long long>(world.overlap.id_j),
                static_cast<long long>(world.overlap.step), static_cast<long long>(world.overlap.deep_pair_steps),
                kDeepOverlapFraction);
  }
  std::printf("  kinetic energy      %.4g J (translation) + %.4g J (rotation)\n", e.kinetic, e.rotational);
  if (!world.rough.empty())
    std::printf("  rough base          caps R = %.1f um, pitch %.1f um, measured Ra = %.2f um, Rz = %.2f um\n",
                world.rough.cap_radius * 1e6, world.rough.pitch_x * 1e6, world.rough.ra * 1e6, world.rough.rz * 1e6);
  for (std::size_t k = 0; k < world.walls.size(); ++k) {
    double peak = 0.0, mean = 0.0;
    for (const auto& f : trace.force) {
      peak = std::max(peak, f[k].norm());
      mean += f[k].norm();
    }
    if (!trace.force.empty()) mean /= static_cast<double>(trace.force.size());
    std::printf("  wall %-14s |F| mean %.4g N, peak %.4g N over %zu frames; now (%.3g, %.3g, %.3g) N\n",
                (world.walls[k].name.empty() ? "#" + std::to_string(k) : world.walls[k].name).c_str(), mean, peak,
                trace.force.size(), world.walls[k].force.x(), world.walls[k].force.y(), world.walls[k].force.z());
  }
  std::printf("  wall time           %s, %.3g particle-steps/s on %d thread(s)\n", duration_text(st.wall_seconds).c_str(),
              st.wall_seconds > 0 ? st.particle_steps / st.wall_seconds : 0.0, omp_get_max_threads());
  const double tt = world.timers.neighbor + world.timers.force + world.timers.integrate;
  if (tt > 0)
    std::printf("  time split          neighbour search %.0f%%, forces %.0f%%, integration %.0f%% (%lld list builds)\n",
                100 * world.timers.neighbor / tt, 100 * world.timers.force / tt, 100 * world.timers.integrate / tt,
                static_cast<long long>(world.timers.rebuilds));
}

void print_spread_layer(const World& world, const SpreadingCase& c) {
  const SpreadLayer l = spread_layer_of(world, c);
  std::printf("  spread layer        %zu particles in x = [%.2f, %.2f] mm with their lowest point below the gap"
              " (z < %.1f um); V_p/(L W) = %.1f um\n",
              l.particles, l.x_min * 1e3, l.x_max * 1e3, l.cut_z * 1e6, l.phi * 1e6);
}

}  // namespace jam::app
