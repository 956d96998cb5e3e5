// Binary collisions in the full solver: restitution and Hertz contact time.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/scenes.hpp"
#include "sim/core/integrate.hpp"
#include "sim/core/world.hpp"

using namespace jam;
using namespace jam::test;

namespace test_collisions {
struct Collision {
  double restitution;  // measured
  double duration;     // [s]
};

Collision collide(double e, double v, double r = 100e-6, bool against_wall = false) {
  Scene s = sand_scene(Vec3(-1e-3, 0, -1e-3), Vec3(1e-3, 2e-3, 1e-3));
  make_hertz(s, e);
  s.run.gravity = Vec3::Zero();
  s.run.time_step = 2e-9;  // ~1000 steps per contact
  const double gap = 1e-6;
  if (against_wall) {
    add_plane(s, "base", Vec3(0, 0, -r - gap), Vec3(0, 0, 1));
    add_particle(s, Vec3(0, 1e-3, 0), r, Vec3(0, 0, -v));
  } else {
    add_particle(s, Vec3(-r - gap, 1e-3, 0), r, Vec3(v, 0, 0));
    add_particle(s, Vec3(r + gap, 1e-3, 0), r, Vec3(-v, 0, 0));
  }
  World w = make_world(s);
  const auto rel = [&] {
    if (against_wall) return -w.p.v[0].z();
    const std::size_t a = index_of(w, 0), b = index_of(w, 1);
    return w.p.v[a].x() - w.p.v[b].x();
  };
  const double before = rel();
  std::int64_t in_contact = 0;
  bool touched = false;
  for (int k = 0; k < 200000; ++k) {
    advance(w);
    const bool c = against_wall ? w.wall_contacts.active[0] != 0 : w.nl.active.size() == 1 && w.nl.active[0] != 0;
    in_contact += c ? 1 : 0;
    touched |= c;
    if (touched && !c) break;
  }
  EXPECT_TRUE(touched);
  return {-rel() / before, static_cast<double>(in_contact) * w.dt};
}

// Hertz contact time for an elastic impact at relative speed v (Johnson 1985):
// t_c = 2.9432 (15 m* / (16 E* sqrt(R*)))^(2/5) v^(-1/5)
double hertz_duration(double m_eff, double r_eff, double v) {
  return 2.9432 * std::pow(15.0 * m_eff / (16.0 * e_star_sand() * std::sqrt(r_eff)), 0.4) * std::pow(v, -0.2);
}

TEST(Collision, RestitutionRecovered) {
  for (double e : {0.3, 0.7, 0.9}) {
    for (double v : {0.01, 0.2}) {
      const Collision c = collide(e, v);
      EXPECT_NEAR(c.restitution, e, 0.01 * e) << "e=" << e << " v=" << v;
    }
  }
}

TEST(Collision, RestitutionAgainstWall) {
  for (double e : {0.3, 0.7, 0.9}) {
    const Collision c = collide(e, 0.05, 100e-6, true);
    EXPECT_NEAR(c.restitution, e, 0.01 * e) << "e=" << e;
  }
}

TEST(Collision, HertzContactDuration) {
  const double r = 100e-6, m = sphere_mass(r);
  for (double v : {0.02, 0.2}) {
    // Both spheres move at v/2 ... relative speed 2 v in collide(): spheres approach at +-v.
    const Collision c = collide(1.0, v);
    const double expected = hertz_duration(0.5 * m, 0.5 * r, 2.0 * v);
    EXPECT_NEAR(c.duration, expected, 0.02 * expected) << "v=" << v;
    EXPECT_NEAR(c.restitution, 1.0, 1e-3);
  }
}

}  // namespace test_collisions
