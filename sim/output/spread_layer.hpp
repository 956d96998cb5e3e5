#pragma once
// The spread layer at the end of a spreading run, by the criterion `jamscope analyse` uses
// (sim/schema/layer_criterion.hpp): what the run's terminal summary reports agrees with the
// analysis of its dump's last frame.
#include <cstddef>

#include "sim/core/world.hpp"
#include "sim/scene/spreading_case.hpp"

namespace jam {

struct SpreadLayer {
  double x_min = 0.0, x_max = 0.0;  // [m] the case's layer region
  double base_top_z = 0.0;          // [m]
  double cut_z = 0.0;               // [m] base top + gap height
  std::size_t particles = 0;        // layer particles whose centre lies in the region
  double phi = 0.0;                 // [m] V_p / (L W), the parts of spheres inside the region
};

// The base top is the rough base's cap tops, or the plane named "base" (z = 0 in the case's
// scene otherwise).
SpreadLayer spread_layer_of(const World& world, const SpreadingCase& c);

}  // namespace jam
