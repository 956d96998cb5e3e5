#pragma once
// Velocity Verlet for translation and rotation (spheres: scalar inertia).
//   v(t+dt/2) = v(t) + dt/2 F(t)/m;  x(t+dt) = x(t) + dt v(t+dt/2)
//   F(t+dt) from x(t+dt) (velocity-dependent terms use v(t+dt/2))
//   v(t+dt) = v(t+dt/2) + dt/2 F(t+dt)/m          (same for omega with T/I)
#include <cstdint>

#include "sim/core/simulation_error.hpp"
#include "sim/core/world.hpp"

namespace jam {

// Moves walls to time world.time (their prescribed paths).
void update_walls(World& world);

// One step. Throws SimulationError with the step and particle id when the
// state turns non-finite.
void advance(World& world);

// n steps.
void advance(World& world, std::int64_t n);

}  // namespace jam
