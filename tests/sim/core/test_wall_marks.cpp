// The marks of which walls a particle may reach (World::wall_near) only save work. A blade
// that sweeps faster than the list would ever be rebuilt for it, through a gas of cohesive
// particles flying at it and across the periodic boundary, gives the same bits as a world
// in which the blade is checked for every particle at every step (there the blade is wall 64
// or later, which is never skipped).
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "sim/core/integrate.hpp"
#include "sim/core/parallel.hpp"
#include "sim/core/neighbor_update.hpp"
#include "sim/scene/walls.hpp"
#include "sim/core/world.hpp"
#include "tests/support/scenes.hpp"

using namespace jam;
using namespace jam::test;

namespace test_wall_marks {

constexpr double kRadius = 50e-6;
constexpr double kSpeed = 2.0;  // [m/s]: the blade crosses a skin (25 um) in some 40 steps

// blade_index: 63 far planes (never touched) go before the blade when it is 64, so that the
// blade is checked for every particle at every step.
World sweep(std::size_t blade_index) {
  Scene s = sand_scene(Vec3(0, 0, -1e-4), Vec3(4e-3, 1e-3, 1e-3));
  add_plane(s, "base", Vec3::Zero(), Vec3(0, 0, 1));
  while (s.walls.size() < blade_index) add_plane(s, "far" + std::to_string(s.walls.size()), Vec3(0, 0, 10.0), Vec3(0, 0, -1));
  // A lattice of 1,080 particles (more than one thread's worth), flying at the blade at
  // 0.1-0.9 m/s, and in y and z at up to 0.4 m/s (also across y's periodic boundary).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  for (int ix = 0; ix < 30; ++ix)
    for (int iy = 0; iy < 6; ++iy)
      for (int iz = 0; iz < 6; ++iz)
        add_particle(s, Vec3(0.3e-3 + ix * 1.2e-4, 0.1e-3 + iy * 1.6e-4, kRadius + iz * 1.2e-4), kRadius,
                     Vec3(u(rng) - 0.5, u(rng), u(rng)));
  WallSpec b;
  b.kind = WallKind::block;
  b.name = "blade";
  b.material = "sand";
  // Not spanning the period in y: a particle that wraps meets it at another raw position.
  b.lower = Vec3(-0.3e-3, 0.55e-3, 0.4 * kRadius);
  b.upper = Vec3(0.1e-3, 0.95e-3, 0.9e-3);
  b.motion.segments.push_back({0.0, 1.0, Vec3(kSpeed, 0, 0), Vec3(kSpeed, 0, 0)});
  s.walls.push_back(b);
  return make_world(s);
}

TEST(WallMarks, ABladeSweepingFasterThanTheRebuildsGivesTheBitsOfCheckingEveryWall) {
  World marked = sweep(1), every = sweep(64);
  ASSERT_GT(marked.p.size(), kParallelMin);
  const std::uint64_t bit = std::uint64_t{1} << 1;
  bool skipped_some = false;
  std::int64_t pushing_steps = 0;
  double largest_gap_since_mark = 0.0;
  const auto steps = static_cast<std::int64_t>(0.6e-3 / kSpeed / marked.dt);  // 0.6 mm of travel
  for (std::int64_t s = 0; s < steps; ++s) {
    advance(marked);
    advance(every);
    ASSERT_EQ(marked.p.size(), every.p.size()) << "step " << s;
    for (std::size_t i = 0; i < marked.p.size(); ++i) {
      ASSERT_EQ(marked.p.id[i], every.p.id[i]);
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(marked.p.x[i][c], every.p.x[i][c]) << "particle " << marked.p.id[i] << " step " << s;
        ASSERT_EQ(marked.p.v[i][c], every.p.v[i][c]) << "particle " << marked.p.id[i] << " step " << s;
        ASSERT_EQ(marked.p.omega[i][c], every.p.omega[i][c]) << "particle " << marked.p.id[i] << " step " << s;
      }
    }
    for (int c = 0; c < 3; ++c) ASSERT_EQ(marked.walls[1].force[c], every.walls.back().force[c]) << "step " << s;
    for (std::uint64_t m : marked.wall_near) skipped_some |= !(m & bit);
    pushing_steps += marked.walls[1].force.norm() > 0.0;
    largest_gap_since_mark =
        std::max(largest_gap_since_mark, (marked.walls[1].offset - marked.wall_mark_offset[1]).norm());
  }
  EXPECT_TRUE(skipped_some) << "the marks never skipped the blade: the test shows nothing";
  EXPECT_GT(pushing_steps, steps / 4) << "the blade hardly touched a particle";
  // The blade moved on between markings, and never more than its slack (one skin) since one.
  EXPECT_GT(largest_gap_since_mark, 0.5 * marked.skin);
  EXPECT_LE(largest_gap_since_mark, marked.skin);
}

// The guarantee itself: a particle left unmarked cannot touch the blade, wherever it moves
// within the rebuild threshold (also across the periodic boundary) and wherever the blade
// moves within its slack. Particles are sown around the blade at gaps up to three skins.
TEST(WallMarks, AnUnmarkedParticleCannotReachTheBladeBeforeTheMarksAreRenewed) {
  World w = sweep(1);
  const Wall& blade = w.walls[1];
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), gap(0.0, 3.0 * w.skin), y(0.0, w.box.width_y());
  // Sown near the blade's front face and its corners, some across the periodic boundary.
  const std::size_t n = w.p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double r = w.p.radius[i];
    const double side = unit(rng) > 0.0 ? blade.upper().x() : blade.lower().x() - 2 * r;
    w.p.x[i] = Vec3(side + r + gap(rng), y(rng), blade.lower().z() - r + 2.0 * r * unit(rng));
  }
  w.x_at_build = w.p.x;
  w.wall_contacts.active.assign(w.wall_contacts.active.size(), 0);
  mark_walls_near(w);
  const double thr = rebuild_threshold(w), slack = w.skin;
  std::size_t unmarked = 0, within_two_skins = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (w.wall_near[i] & (std::uint64_t{1} << 1)) continue;
    ++unmarked;
    const double r = w.p.radius[i];
    for (int trial = 0; trial < 64; ++trial) {
      Wall moved = blade;
      const Vec3 dw = Vec3(unit(rng), unit(rng), unit(rng)).normalized() * slack;
      moved.offset = blade.offset + (trial % 2 ? dw : Vec3(slack, 0, 0) * (unit(rng) > 0 ? 1 : -1));
      const Vec3 dx = Vec3(unit(rng), unit(rng), unit(rng)).normalized() * thr;
      Vec3 x = w.x_at_build[i] + dx;
      x.y() = w.box.wrap_y(x.y());
      const double d = wall_hit(moved, x).dist - r;
      within_two_skins += d < w.skin;
      ASSERT_GT(d, 0.0) << "particle " << i << " left unmarked reaches the blade";
    }
  }
  EXPECT_GT(unmarked, n / 4);
  EXPECT_GT(within_two_skins, 0u) << "no unmarked particle came close: the test shows nothing";
}

}  // namespace test_wall_marks
