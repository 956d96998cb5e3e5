#pragma once
// What a finished run tells a person: the progress bar and the terminal summary. What it
// tells a program is sim/output/run_summary (jamscope.run/1) and the dump.
#include <string>

#include "sim/core/run_loop.hpp"
#include "sim/output/run_summary.hpp"
#include "sim/scene/spreading_case.hpp"
#include "sim/core/world.hpp"

namespace jam::app {

void print_progress(const World& world, double end_time, double elapsed_s);
void print_summary(const World& world, const RunStats& st, const WallTrace& trace, double t_rayleigh);
// The spread layer by the analysis' criterion (sim/output/spread_layer.hpp).
void print_spread_layer(const World& world, const SpreadingCase& c);

}  // namespace jam::app
