// A sphere rolling on a plane: with mu_r > 0 the constant resisting moment
// mu_r R |F_n| decelerates it at (5/7) mu_r g and it stops; with mu_r = 0 it rolls on.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/scenes.hpp"
#include "sim/core/integrate.hpp"
#include "sim/core/world.hpp"

using namespace jam;
using namespace jam::test;

namespace test_rolling {
constexpr double kR = 100e-6, kG = 9.81, kV0 = 0.01;

World rolling_world(double mu_r) {
  Scene s = sand_scene(Vec3(-5e-3, 0, -1e-3), Vec3(5e-3, 2e-3, 1e-3));
  make_hertz(s, 0.7, 0.65);
  s.default_interaction.rolling_friction = mu_r;
  s.run.gravity = Vec3(0, 0, -kG);
  s.run.time_step = 8e-8;
  add_plane(s, "base", Vec3(0, 0, 0), Vec3(0, 0, 1));
  const double fn = sphere_mass(kR) * kG;
  const double overlap = std::pow(3.0 * fn / (4.0 * e_star_sand() * std::sqrt(kR)), 2.0 / 3.0);
  // Rolling without slip: omega_y = v / R.
  add_particle(s, Vec3(-4e-3, 1e-3, kR - overlap), kR, Vec3(kV0, 0, 0), Vec3(0, kV0 / kR, 0));
  return make_world(s);
}

TEST(Rolling, SlowsAndStopsAsPredicted) {
  const double mu_r = 0.5;
  World w = rolling_world(mu_r);
  const double x0 = w.p.x[0].x();
  const double a = 5.0 / 7.0 * mu_r * kG;
  const double t_stop = kV0 / a, d_stop = kV0 * kV0 / (2.0 * a);
  // Halfway in time the speed has dropped by half.
  advance(w, static_cast<std::int64_t>(0.5 * t_stop / w.dt));
  EXPECT_NEAR(w.p.v[0].x(), 0.5 * kV0, 0.03 * kV0);
  advance(w, static_cast<std::int64_t>(1.0 * t_stop / w.dt));
  EXPECT_NEAR(w.p.x[0].x() - x0, d_stop, 0.03 * d_stop);
  EXPECT_LT(std::abs(w.p.v[0].x()), 0.01 * kV0);
  EXPECT_LT(std::abs(w.p.omega[0].y()), 0.01 * kV0 / kR);
}

TEST(Rolling, KeepsRollingWithoutResistance) {
  World w = rolling_world(0.0);
  const double x0 = w.p.x[0].x();
  const double t = 0.01;
  advance(w, static_cast<std::int64_t>(t / w.dt));
  EXPECT_NEAR(w.p.v[0].x(), kV0, 1e-3 * kV0);
  EXPECT_NEAR(w.p.omega[0].y(), kV0 / kR, 1e-3 * kV0 / kR);
  EXPECT_NEAR(w.p.x[0].x() - x0, kV0 * t, 1e-3 * kV0 * t);
}

}  // namespace test_rolling
