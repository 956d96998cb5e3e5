// JKR adhesion in the full solver: quasi-static separation reaches the pull-off
// force; a sphere hangs under a ceiling until it is pulled harder than that.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/support/scenes.hpp"
#include "sim/core/integrate.hpp"
#include "sim/contact/jkr.hpp"
#include "sim/core/world.hpp"

using namespace jam;
using namespace jam::test;

namespace test_jkr_adhesion {
constexpr double kR = 100e-6;
constexpr double kW = 8e-3;  // the default convention: w = gamma = 8 mJ/m^2

Scene ceiling_scene() {
  Scene s = sand_scene(Vec3(-1e-3, 0, -1e-3), Vec3(1e-3, 2e-3, 1e-3));
  s.default_interaction.rolling_friction = 0.0;
  s.run.gravity = Vec3::Zero();
  // A ceiling at z = R: the sphere centre at 0 just touches it.
  add_plane(s, "ceiling", Vec3(0, 0, kR), Vec3(0, 0, -1));
  // Slightly pressed in (2e-8 m), so the contact exists from the start.
  add_particle(s, Vec3(0, 1e-3, 2e-8), kR);
  return s;
}

TEST(JkrAdhesion, QuasiStaticSeparationReachesPullOff) {
  Scene s = ceiling_scene();
  s.run.time_step = 5e-8;
  World w = make_world(s);
  // Displacement control: the sphere is moved down at a slow fixed speed.
  w.p.inv_mass[0] = 0.0;
  // Slow enough that viscous damping is below 0.1% of the pull-off force.
  const double speed = 2e-5;
  w.p.v[0] = Vec3(0, 0, -speed);
  double f_min = 0.0;
  bool released = false;
  for (int k = 0; k < 400000 && !released; ++k) {
    advance(w);
    // The ceiling's normal is -z: its z force is the signed JKR normal force
    // (> 0 pushed, < 0 pulled by the neck). The overlap equals the centre's z.
    f_min = std::min(f_min, w.walls[0].force.z());
    released = !w.wall_contacts.active[0];
  }
  ASSERT_TRUE(released);
  const double pull_off = jkr_pulloff_force(kR, kW);
  EXPECT_NEAR(f_min, -pull_off, 0.01 * pull_off);
  // The neck snaps at the detachment overlap delta_c < 0 (d delta / d a = 0).
  const double dc = jkr_detach_overlap(kR, e_star_sand(), kW);
  EXPECT_LT(dc, 0.0);
  EXPECT_NEAR(w.p.x[0].z(), dc, 0.01 * std::abs(dc));
}

TEST(JkrAdhesion, HangsUnderCeilingUntilPulledHarderThanPullOff) {
  const double pull_off = jkr_pulloff_force(kR, kW);
  const double m = sphere_mass(kR);
  for (double load : {0.95, 1.05}) {
    Scene s = ceiling_scene();
    s.run.time_step = 5e-8;
    World w = make_world(s);
    // Ramp the pull (gravity) slowly to its final value, then hold.
    const double g_final = load * pull_off / m;
    const int ramp = 40000, hold = 40000;
    for (int k = 0; k < ramp + hold; ++k) {
      const double u = std::min(1.0, static_cast<double>(k) / ramp);
      w.gravity = Vec3(0, 0, -u * g_final);
      advance(w);
    }
    // A sphere that let go falls out of the box and is removed.
    const bool attached = w.p.size() == 1 && w.wall_contacts.active[0] != 0;
    if (load < 1.0) {
      EXPECT_TRUE(attached) << "load " << load;
      EXPECT_NEAR(w.p.v[0].norm(), 0.0, 1e-3);
    } else {
      EXPECT_FALSE(attached) << "load " << load;
      EXPECT_TRUE(w.p.size() == 0 || w.p.v[0].z() < 0.0);
    }
  }
}

}  // namespace test_jkr_adhesion
