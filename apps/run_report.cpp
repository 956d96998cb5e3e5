#include "apps/run_report.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "sim/core/energy.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/atomic_file.hpp"

namespace jam::app {

void WallTrace::record(const World& w) {
  time.push_back(w.time);
  std::vector<Vec3> f;
  for (const Wall& wall : w.walls) f.push_back(wall.force);
  force.push_back(std::move(f));
}

namespace {

std::size_t active_contacts(const World& w) {
  std::size_t c = 0;
  for (auto a : w.nl.active) c += a;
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

void print_progress(const World& w, double end_time, double elapsed_s) {
  const double frac = end_time > 0.0 ? std::min(1.0, w.time / end_time) : 1.0;
  const int bar = 30, filled = static_cast<int>(frac * bar);
  const double eta = frac > 0.0 ? elapsed_s * (1.0 - frac) / frac : 0.0;
  const double rate = elapsed_s > 0.0 ? static_cast<double>(w.p.size()) * static_cast<double>(w.step) / elapsed_s : 0.0;
  std::fprintf(stderr, "\r[%-*s] %5.1f%%  t = %.4f s of %.4f s  ETA %s  %.3g particle-steps/s   ", bar,
               std::string(static_cast<std::size_t>(filled), '#').c_str(), 100.0 * frac, w.time, end_time,
               duration_text(eta).c_str(), rate);
  std::fflush(stderr);
}

void print_summary(const World& w, const RunStats& st, const WallTrace& trace, double t_rayleigh) {
  const Energy e = energy(w);
  std::printf("\n== run summary ==\n");
  std::printf("  simulated time      %.6g s in %lld steps, dt = %.4g s (%.3f Rayleigh times)\n", w.time,
              static_cast<long long>(w.step), w.dt, w.dt / t_rayleigh);
  std::printf("  particles           %zu in the box, %lld removed (left the box)\n", w.p.size(),
              static_cast<long long>(w.removed));
  std::printf("  contacts            %zu particle-particle now\n", active_contacts(w));
  if (w.overlap.step >= 0) {
    std::printf("  deepest overlap     %.3f of the smaller radius, ids %lld-%lld at step %lld; %lld pair-steps beyond %.1f\n"
                "                      (a chain squeezed by the kinematic blade: a jam, not an error)\n",
                w.overlap.deepest, static_cast<long long>(w.overlap.id_i), static_cast<long long>(w.overlap.id_j),
                static_cast<long long>(w.overlap.step), static_cast<long long>(w.overlap.deep_pair_steps),
                kDeepOverlapFraction);
  }
  std::printf("  kinetic energy      %.4g J (translation) + %.4g J (rotation)\n", e.kinetic, e.rotational);
  if (!w.rough.empty())
    std::printf("  rough base          caps R = %.1f um, pitch %.1f um, measured Ra = %.2f um, Rz = %.2f um\n",
                w.rough.cap_radius * 1e6, w.rough.pitch_x * 1e6, w.rough.ra * 1e6, w.rough.rz * 1e6);
  for (std::size_t k = 0; k < w.walls.size(); ++k) {
    double peak = 0.0, mean = 0.0;
    for (const auto& f : trace.force) {
      peak = std::max(peak, f[k].norm());
      mean += f[k].norm();
    }
    if (!trace.force.empty()) mean /= static_cast<double>(trace.force.size());
    std::printf("  wall %-14s |F| mean %.4g N, peak %.4g N over %zu frames; now (%.3g, %.3g, %.3g) N\n",
                (w.walls[k].name.empty() ? "#" + std::to_string(k) : w.walls[k].name).c_str(), mean, peak,
                trace.force.size(), w.walls[k].force.x(), w.walls[k].force.y(), w.walls[k].force.z());
  }
  std::printf("  wall time           %s, %.3g particle-steps/s on %d thread(s)\n", duration_text(st.wall_seconds).c_str(),
              st.wall_seconds > 0 ? st.particle_steps / st.wall_seconds : 0.0, omp_get_max_threads());
  const double tt = w.timers.neighbor + w.timers.force + w.timers.integrate;
  if (tt > 0)
    std::printf("  time split          neighbour search %.0f%%, forces %.0f%%, integration %.0f%% (%lld list builds)\n",
                100 * w.timers.neighbor / tt, 100 * w.timers.force / tt, 100 * w.timers.integrate / tt,
                static_cast<long long>(w.timers.rebuilds));
}

void print_spread_layer(const World& w, const SpreadingCase& c) {
  const SpreadingLayout l = spreading_layout(c);
  std::size_t n = 0;
  double volume = 0.0;
  for (std::size_t i = 0; i < w.p.size(); ++i) {
    const Vec3& x = w.p.x[i];
    if (x.x() < l.layer_x_min || x.x() > l.layer_x_max || x.z() >= c.gap_height) continue;
    ++n;
    volume += 4.0 / 3.0 * std::numbers::pi * std::pow(w.p.radius[i], 3);
  }
  const double area = (l.layer_x_max - l.layer_x_min) * c.width;
  std::printf("  spread layer        %zu particles on the base in x = [%.2f, %.2f] mm below the gap;"
              " V_p/(L W) = %.1f um (whole spheres)\n",
              n, l.layer_x_min * 1e3, l.layer_x_max * 1e3, area > 0 ? volume / area * 1e6 : 0.0);
}


void write_outputs(const std::string& out_dir, const World& w, const RunStats& st, const WallTrace& trace,
                   double t_rayleigh, const std::string& scene_name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw IoError(out_dir + ": cannot create output directory (" + ec.message() + ")");
  nlohmann::json j;
  j["schema"] = "jamscope.run/1";
  j["scene"] = scene_name;
  j["time"] = w.time;
  j["steps"] = w.step;
  j["time_step"] = w.dt;
  j["rayleigh_time"] = t_rayleigh;
  j["particles"] = w.p.size();
  j["removed"] = w.removed;
  j["removed_ids"] = w.removed_ids;
  j["deep_overlaps"] = {{"threshold", kDeepOverlapFraction},
                        {"deepest", w.overlap.deepest},
                        {"step", w.overlap.step},
                        {"ids", {w.overlap.id_i, w.overlap.id_j}},
                        {"pair_steps", w.overlap.deep_pair_steps}};
  j["wall_seconds"] = st.wall_seconds;
  j["particle_steps_per_second"] = st.wall_seconds > 0 ? st.particle_steps / st.wall_seconds : 0.0;
  j["threads"] = omp_get_max_threads();
  if (!w.rough.empty()) j["base_roughness_ra"] = w.rough.ra;
  const Energy e = energy(w);
  j["kinetic_energy"] = e.kinetic;
  j["rotational_energy"] = e.rotational;
  nlohmann::json walls = nlohmann::json::array();
  for (std::size_t k = 0; k < w.walls.size(); ++k) {
    nlohmann::json f = nlohmann::json::array();
    for (const auto& fr : trace.force) f.push_back({fr[k].x(), fr[k].y(), fr[k].z()});
    walls.push_back({{"name", w.walls[k].name}, {"force", f}});
  }
  j["walls"] = walls;
  j["frame_times"] = trace.time;
  schema::write_file_atomically(fs::path(out_dir) / "summary.json", j.dump(2) + "\n");

  std::string csv = "id,x,y,z,vx,vy,vz,wx,wy,wz,radius\n";
  std::vector<std::size_t> order(w.p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return w.p.id[a] < w.p.id[b]; });
  char line[512];
  for (std::size_t i : order) {
    const Vec3 &x = w.p.x[i], &v = w.p.v[i], &om = w.p.w[i];
    std::snprintf(line, sizeof line, "%lld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                  static_cast<long long>(w.p.id[i]), x.x(), x.y(), x.z(), v.x(), v.y(), v.z(), om.x(), om.y(), om.z(),
                  w.p.radius[i]);
    csv += line;
  }
  schema::write_file_atomically(fs::path(out_dir) / "particles.csv", csv);
}

}  // namespace jam::app
