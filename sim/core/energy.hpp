#pragma once
// Energy bookkeeping for the conservation tests and run summaries.
#include "sim/core/world.hpp"

namespace jam {

struct Energy {
  double kinetic = 0.0;     // translational [J]
  double rotational = 0.0;  // [J]
  double potential = 0.0;   // gravitational, relative to z = 0 [J]
  double elastic = 0.0;     // stored in Hertz contacts, (8/15) E* sqrt(R*) delta^(5/2) [J]
  double total() const { return kinetic + rotational + potential + elastic; }
};

// The elastic term counts the normal Hertz energy of particle-particle and
// flat-wall contacts (exact for omega = 0; tangential springs are not counted).
Energy energy(const World& world);

}  // namespace jam
