#pragma once
// What a finished run tells a person (the terminal summary) and a program
// (summary.json, final particle table).
#include <string>

#include "sim/core/run_loop.hpp"
#include "sim/scene/spreading_case.hpp"
#include "sim/core/world.hpp"

namespace jam::app {

// Wall-force statistics gathered at every output frame.
struct WallTrace {
  std::vector<double> time;
  std::vector<std::vector<Vec3>> force;  // [frame][wall]
  void record(const World& w);
};

void print_progress(const World& w, double end_time, double elapsed_s);
void print_summary(const World& w, const RunStats& st, const WallTrace& trace, double t_rayleigh);
// Particles left on the base behind the blade: those in the case's layer region
// [layer_x_min, layer_x_max] below the gap height, and their volume per base area.
void print_spread_layer(const World& w, const SpreadingCase& c);
// Writes OUT/summary.json and OUT/particles.csv (final state, SI units) via
// temporary files renamed into place, so no half-written file is left behind.
void write_outputs(const std::string& out_dir, const World& w, const RunStats& st, const WallTrace& trace,
                   double t_rayleigh, const std::string& scene_name);

}  // namespace jam::app
