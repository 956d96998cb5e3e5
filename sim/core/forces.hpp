#pragma once
#include "sim/core/simulation_error.hpp"
#include "sim/core/world.hpp"

namespace jam {

// Computes force and torque on every particle (contacts, walls, gravity) and
// the total force on every wall. Deterministic: pair results are stored per
// list entry and summed per particle in a fixed order, so 1 and N threads give
// the same bits. Throws SimulationError on a runaway overlap.
void compute_forces(World& world);

}  // namespace jam
