#pragma once
// The `jamscope.run/1` outputs of a run without a dump: OUT/summary.json (what happened:
// time, steps, removals, deep overlaps, energies, each wall's force at every output frame)
// and OUT/particles.csv (the final state by id), SI units throughout.
#include <string>
#include <vector>

#include "sim/core/run_loop.hpp"
#include "sim/core/world.hpp"

namespace jam {

// Wall forces gathered at every output frame.
struct WallTrace {
  std::vector<double> time;
  std::vector<std::vector<Vec3>> force;  // [frame][wall]
  void record(const World& world);
};

// Both files go through temporary files renamed into place, so no half-written file is left
// behind. Throws IoError naming the folder or file.
void write_run_summary(const std::string& out_dir, const World& world, const RunStats& st, const WallTrace& trace,
                       double t_rayleigh, const std::string& scene_name);

}  // namespace jam
