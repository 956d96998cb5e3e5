// A sphere with rotation blocked on an incline: it holds below tan(theta) = mu
// and slides above it with a = g (sin theta - mu cos theta).
#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/scenes.hpp"
#include "sim/core/integrate.hpp"
#include "sim/core/world.hpp"

using namespace jam;
using namespace jam::test;

namespace test_friction_incline {
// Measured over the second half of the run, after the start-up transient (a
// suddenly applied tangential load overshoots and may slip for a moment).
struct Slide {
  double displacement;  // along the slope, second half [m]
  double dv;            // velocity gained along the slope, second half [m s-1]
};

Slide slide(double theta, double mu, double duration) {
  const double r = 100e-6, g = 9.81;
  Scene s = sand_scene(Vec3(-5e-3, 0, -1e-3), Vec3(5e-3, 2e-3, 1e-3));
  make_hertz(s, 0.7, mu);
  // Tilting gravity instead of the plane keeps the geometry axis-aligned.
  s.run.gravity = Vec3(g * std::sin(theta), 0.0, -g * std::cos(theta));
  s.run.time_step = 1e-7;
  add_plane(s, "base", Vec3(0, 0, 0), Vec3(0, 0, 1));
  // Start at the static Hertz overlap of the normal load.
  const double fn = sphere_mass(r) * g * std::cos(theta);
  const double overlap = std::pow(3.0 * fn / (4.0 * e_star_sand() * std::sqrt(r)), 2.0 / 3.0);
  add_particle(s, Vec3(0, 1e-3, r - overlap), r);
  World w = make_world(s);
  w.p.inv_inertia[0] = 0.0;  // rolling blocked
  const auto half = static_cast<std::int64_t>(0.5 * duration / w.dt);
  advance(w, half);
  const double x1 = w.p.x[0].x(), v1 = w.p.v[0].x();
  advance(w, half);
  return {w.p.x[0].x() - x1, w.p.v[0].x() - v1};
}

TEST(Friction, InclineHoldsBelowAndSlidesAboveTanThetaEqualsMu) {
  for (double mu : {0.3, 0.65}) {
    const double theta_c = std::atan(mu);
    const double t = 0.01;
    const Slide hold = slide(0.97 * theta_c, mu, t);
    EXPECT_LT(std::abs(hold.displacement), 1e-11) << "mu=" << mu;
    EXPECT_LT(std::abs(hold.dv), 1e-7) << "mu=" << mu;
    const double theta = 1.03 * theta_c;
    const Slide go = slide(theta, mu, t);
    const double a = 9.81 * (std::sin(theta) - mu * std::cos(theta));
    EXPECT_NEAR(go.dv, 0.5 * a * t, 0.01 * 0.5 * a * t) << "mu=" << mu;
  }
}

}  // namespace test_friction_incline
