// The marks of which walls a particle may reach (World::wall_near) only save work: a
// blade that sweeps across a row of resting, cohesive particles, faster than the list
// would ever be rebuilt for it, gives the same bits as a world that checks every wall
// for every particle at every step.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "sim/core/integrate.hpp"
#include "sim/core/neighbor_update.hpp"
#include "sim/core/world.hpp"
#include "tests/support/scenes.hpp"

using namespace jam;
using namespace jam::test;

namespace test_wall_marks {

constexpr double kRadius = 50e-6;
constexpr double kSpeed = 2.0;  // [m/s]: the blade crosses a skin (25 um) in some 40 steps

World sweep() {
  Scene s = sand_scene(Vec3(0, 0, -1e-4), Vec3(4e-3, 1e-3, 1e-3));
  add_plane(s, "base", Vec3::Zero(), Vec3(0, 0, 1));
  // A row along x, resting on the base (cohesive: the default sand has JKR necks).
  for (int k = 0; k < 12; ++k) add_particle(s, Vec3(0.6e-3 + k * 2.5e-4, 0.5e-3, kRadius), kRadius);
  WallSpec b;
  b.kind = WallKind::block;
  b.name = "blade";
  b.material = "sand";
  b.lower = Vec3(0.1e-3, -1.0, 0.4 * kRadius);  // its edge lower than the particles' tops
  b.upper = Vec3(0.4e-3, 2.0, 1e-3);
  b.motion.segments.push_back({0.0, 1.0, Vec3(kSpeed, 0, 0), Vec3(kSpeed, 0, 0)});
  s.walls.push_back(b);
  return make_world(s);
}

void expect_same_bits(const World& a, const World& b) {
  ASSERT_EQ(a.p.size(), b.p.size());
  for (std::size_t i = 0; i < a.p.size(); ++i) {
    ASSERT_EQ(a.p.id[i], b.p.id[i]);
    for (int c = 0; c < 3; ++c) {
      ASSERT_EQ(a.p.x[i][c], b.p.x[i][c]) << "particle " << i << " step " << a.step;
      ASSERT_EQ(a.p.v[i][c], b.p.v[i][c]) << "particle " << i << " step " << a.step;
      ASSERT_EQ(a.p.omega[i][c], b.p.omega[i][c]) << "particle " << i << " step " << a.step;
    }
  }
  for (std::size_t k = 0; k < a.walls.size(); ++k)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(a.walls[k].force[c], b.walls[k].force[c]) << "wall " << k;
}

TEST(WallMarks, ABladeSweepingFasterThanTheRebuildsGivesTheBitsOfCheckingEveryWall) {
  World marked = sweep(), every = sweep();
  const std::size_t blade = 1;
  const std::uint64_t bit = std::uint64_t{1} << blade;
  bool skipped_some = false, pushed = false;
  double largest_gap_since_mark = 0.0;
  const auto steps = static_cast<std::int64_t>(1.2e-3 / kSpeed / marked.dt);  // 1.2 mm of travel
  for (std::int64_t s = 0; s < steps; ++s) {
    for (std::uint64_t& m : every.wall_near) m = ~std::uint64_t{0};
    advance(marked);
    advance(every);
    ASSERT_NO_FATAL_FAILURE(expect_same_bits(marked, every));
    for (std::uint64_t m : marked.wall_near) skipped_some |= !(m & bit);
    pushed |= marked.walls[blade].force.norm() > 0.0;
    largest_gap_since_mark = std::max(
        largest_gap_since_mark, (marked.walls[blade].offset - marked.wall_mark_offset[blade]).norm());
  }
  EXPECT_TRUE(skipped_some) << "the marks never skipped the blade: the test shows nothing";
  EXPECT_TRUE(pushed) << "the blade never touched a particle";
  // The blade moved on between markings, and never more than its slack (one skin) since one.
  EXPECT_GT(largest_gap_since_mark, 0.5 * marked.skin);
  EXPECT_LE(largest_gap_since_mark, marked.skin);
  EXPECT_GT(marked.walls[blade].offset.x(), 1.0e-3);
}

}  // namespace test_wall_marks
