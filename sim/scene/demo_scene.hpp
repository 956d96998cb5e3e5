#pragma once
// The built-in demonstration scene: a small cohesive heap of the paper's sand
// (13 sizes) dropped in front of a steel blade over a rough base, which the
// blade then pushes through a 400 um gap at 80 mm/s. Small enough for seconds
// on a laptop; the full spreading case is the case builder's job.
#include <cstdint>

#include "sim/scene/scene.hpp"

namespace jam {

struct DemoOptions {
  int particles = 300;
  double gap = 400e-6;           // [m] blade bottom above the base top
  double blade_speed = 0.08;     // [m s-1]
  double settle_time = 0.01;     // [s] before the blade starts
  double duration = 0.04;        // [s]
  std::uint64_t seed = 1;
};

Scene demo_scene(const DemoOptions& o);

}  // namespace jam
