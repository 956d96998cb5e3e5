#pragma once
#include <cstddef>

#include "sim/core/simulation_error.hpp"
#include "sim/core/world.hpp"

namespace jam {

// Computes force and torque on every particle (contacts, walls, gravity) and
// the total force on every wall. Deterministic: pair results are stored per
// list entry and summed per particle in a fixed order, so 1 and N threads give
// the same bits. Throws SimulationError on a runaway overlap.
void compute_forces(World& world);
// compute_forces and then the closing half kick of the step (velocities and spins from the
// new forces); returns the first particle by index whose position, velocity or spin is not
// finite, or SIZE_MAX.
std::size_t compute_forces_and_close_step(World& world);

}  // namespace jam
