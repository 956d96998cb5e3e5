// With damping, friction, rolling resistance and cohesion off, the total
// energy (kinetic + rotational + gravitational + Hertz elastic) is conserved.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/support/scenes.hpp"
#include "sim/core/energy.hpp"
#include "sim/core/integrate.hpp"
#include "sim/core/world.hpp"

using namespace jam;
using namespace jam::test;

TEST(Energy, ConservedWithoutDissipation) {
  const double lx = 1e-3, ly = 1e-3, lz = 1e-3;
  Scene s = sand_scene(Vec3(0, 0, 0), Vec3(lx, ly, lz));
  make_hertz(s, 1.0, 0.0);
  s.run.time_step = 1e-8;
  add_plane(s, "base", Vec3(0, 0, 0), Vec3(0, 0, 1));
  add_plane(s, "top", Vec3(0, 0, lz), Vec3(0, 0, -1));
  add_plane(s, "left", Vec3(0, 0, 0), Vec3(1, 0, 0));
  add_plane(s, "right", Vec3(lx, 0, 0), Vec3(-1, 0, 0));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // A gas of 64 polydisperse spheres on a lattice (no initial overlaps).
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        const double r = 60e-6 + 40e-6 * u(rng);
        const Vec3 x(0.125e-3 + 0.25e-3 * i, 0.125e-3 + 0.25e-3 * j, 0.125e-3 + 0.25e-3 * k);
        const Vec3 v(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
        add_particle(s, x, r, 1.0 * v, Vec3(u(rng), u(rng), u(rng)) * 100.0);
      }
  World w = make_world(s);
  const double e0 = energy(w).total();
  double worst = 0.0;
  std::int64_t contact_steps = 0;
  for (int k = 0; k < 100000; ++k) {
    advance(w);
    if (k % 1000 == 999) worst = std::max(worst, std::abs(energy(w).total() - e0) / e0);
    for (auto a : w.nl.active) contact_steps += a;
  }
  EXPECT_GT(contact_steps, 1000);  // collisions happened
  EXPECT_LT(worst, 1e-6);
}
