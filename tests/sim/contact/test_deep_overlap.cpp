// A chain squeezed by a kinematic wall: a blade that does not yield drives the
// overlaps of a jammed chain as deep as its path demands (the quick preset's
// 1.5 D90 case on the rough base squeezes a pair to half the smaller radius).
// That is recorded and the run goes on; only an overlap past the smaller
// radius, where the contact laws mean nothing, stops it.
#include <gtest/gtest.h>

#include <string>

#include "tests/support/scenes.hpp"
#include "sim/core/simulation_error.hpp"
#include "sim/core/integrate.hpp"
#include "sim/core/world.hpp"

using namespace jam;
using namespace jam::test;

namespace test_deep_overlap {
constexpr double kSmall = 50e-6, kBig = 100e-6, kSpeed = 0.1;

// A small sphere on the base, a big one on top of it, and a block coming down
// onto the big one at kSpeed: the overlaps must add up to the block's travel.
World squeeze() {
  Scene s = sand_scene(Vec3(-4e-4, -4e-4, -1e-4), Vec3(4e-4, 4e-4, 8e-4));
  make_hertz(s);
  s.run.gravity = Vec3::Zero();
  add_plane(s, "base", Vec3::Zero(), Vec3(0, 0, 1));
  add_particle(s, Vec3(0, 0, kSmall), kSmall);
  add_particle(s, Vec3(0, 0, 2 * kSmall + kBig), kBig);
  s.particles[0].id = 7;
  s.particles[1].id = 8;
  WallSpec b;
  b.kind = WallKind::block;
  b.name = "blade";
  b.material = "sand";
  b.lower = Vec3(-3e-4, -3e-4, 2 * kSmall + 2 * kBig);
  b.upper = Vec3(3e-4, 3e-4, 7e-4);
  b.motion.segments.push_back({0.0, 1.0, Vec3(0, 0, -kSpeed), Vec3(0, 0, -kSpeed)});
  s.walls.push_back(b);
  return make_world(s);
}

double pair_overlap(const World& world) { return kSmall + kBig - (world.p.x[1] - world.p.x[0]).norm(); }

TEST(DeepOverlap, IsRecordedWhileTheChainIsSqueezedThenStopsPastTheSmallerRadius) {
  World world = squeeze();
  ASSERT_EQ(world.overlap.step, -1);
  // Down to 0.8 of the small radius: no error, and the record follows.
  while (pair_overlap(world) < 0.8 * kSmall) ASSERT_NO_THROW(advance(world)) << "step " << world.step;
  EXPECT_GT(world.overlap.deepest, 0.79);
  EXPECT_LT(world.overlap.deepest, 0.81);
  EXPECT_EQ(world.overlap.id_i + world.overlap.id_j, 15);  // the pair 7-8
  EXPECT_GT(world.overlap.deep_pair_steps, 0);
  EXPECT_LE(world.overlap.step, world.step);
  // The three contacts in series take up the block's travel (quasi-static: the
  // block moves 0.1 m/s, far below the wave speed).
  const double travel = kSpeed * world.time;
  const double base = kSmall - world.p.x[0].z(), top = world.p.x[1].z() + kBig - (2 * kSmall + 2 * kBig - travel);
  EXPECT_NEAR(base + pair_overlap(world) + top, travel, 0.02 * travel);
  // Past the small radius: the step that gets there throws, naming it.
  try {
    for (int k = 0; k < 100000; ++k) advance(world);
    FAIL() << "no error at an overlap of " << pair_overlap(world) / kSmall << " of the smaller radius";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("past the smaller particle radius"), std::string::npos) << e.what();
    EXPECT_GT(pair_overlap(world), kSmall);
  }
}

}  // namespace test_deep_overlap
