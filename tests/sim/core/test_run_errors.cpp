// Scenes that cannot be run safely are refused; a run whose state breaks stops
// with the step and the particle id.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/support/scenes.hpp"
#include "sim/core/simulation_error.hpp"
#include "sim/core/integrate.hpp"
#include "sim/core/world.hpp"

using namespace jam;
using namespace jam::test;

namespace test_run_errors {
Scene one_sphere() {
  Scene s = sand_scene(Vec3(-1e-3, 0, -1e-3), Vec3(1e-3, 2e-3, 1e-3));
  s.source_file = "case.toml";
  add_plane(s, "base", Vec3(0, 0, -1e-4), Vec3(0, 0, 1));
  add_particle(s, Vec3(0, 1e-3, 0), 1e-4);
  return s;
}

template <class E, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

TEST(RunErrors, TimeStepAboveSafeBoundIsRefusedUnlessForced) {
  Scene s = one_sphere();
  const double t_r = rayleigh_time(s);
  EXPECT_NEAR(t_r, M_PI * 1e-4 * std::sqrt(2650.0 / (50e6 / 2.6)) / (0.1631 * 0.3 + 0.8766), 1e-15);
  s.run.time_step = 0.5 * t_r;
  const std::string msg = message_of<ConfigError>([&] { make_world(s); });
  EXPECT_NE(msg.find("case.toml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("run.time_step"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Rayleigh"), std::string::npos) << msg;
  EXPECT_NE(msg.find("force_time_step"), std::string::npos) << msg;
  s.run.force_time_step = true;
  EXPECT_NO_THROW(make_world(s));
  // Automatic: a safe fraction of the Rayleigh time.
  s.run.time_step = 0.0;
  s.run.force_time_step = false;
  EXPECT_NEAR(make_world(s).dt, 0.2 * t_r, 1e-18);
}

TEST(RunErrors, NonFiniteStateStopsWithStepAndId) {
  Scene s = one_sphere();
  s.particles[0].id = 42;
  World w = make_world(s);
  advance(w, 10);
  w.p.v[0].x() = std::numeric_limits<double>::quiet_NaN();
  try {
    advance(w);
    FAIL() << "expected SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_EQ(e.step(), 11);
    EXPECT_EQ(e.particle_id(), 42);
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos);
  }
}

TEST(RunErrors, PeriodicWidthTooSmallIsRefused) {
  Scene s = one_sphere();
  s.domain.upper.y() = 3e-4;  // less than two interaction ranges of a 100 um sphere
  s.particles[0].position.y() = 1e-4;
  const std::string msg = message_of<ConfigError>([&] { make_world(s); });
  EXPECT_NE(msg.find("domain.upper"), std::string::npos) << msg;
  EXPECT_NE(msg.find("periodic width"), std::string::npos) << msg;
}

TEST(RunErrors, ParticlesLeavingTheBoxAreRemovedAndCounted) {
  Scene s = one_sphere();
  s.walls.clear();
  s.particles[0].velocity = Vec3(0, 0, -1.0);  // falls out through the bottom
  add_particle(s, Vec3(5e-4, 1e-3, 0), 1e-4);
  World w = make_world(s);
  advance(w, static_cast<std::int64_t>(2e-3 / w.dt));
  EXPECT_EQ(w.removed, 1);
  EXPECT_EQ(w.p.size(), 1u);
  ASSERT_EQ(w.removed_ids.size(), 1u);
  EXPECT_EQ(w.removed_ids[0], 0);
}

}  // namespace test_run_errors
