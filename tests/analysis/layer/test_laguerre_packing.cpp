// Local packing from the Laguerre diagram (laguerre_packing.hpp) on layers whose cells are
// known: two touching spheres of different size (the cells meet at the tangent plane, not
// half way), a simple cubic lattice (every cell a cube: pi/6, and the cells tile the slab),
// the face-centred cubic lattice (whole cells are rhombic dodecahedra: pi / (3 sqrt 2)), a
// random polydisperse packing (cells tile the slab and each holds its sphere), and a small
// sphere inside a large one (no cell).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "analysis/layer/laguerre_packing.hpp"

namespace test_laguerre_packing {

using jam::layer::LaguerrePacking;
using jam::layer::Region;
using jam::layer::Sphere;
constexpr double pi = std::numbers::pi;
constexpr double kU = 1.0 / 16384.0;  // 61 µm, a power of two so lattice sums are exact

Region region_of(double length, double width, bool periodic = true) {
  Region r;
  r.x_min = 0.0;
  r.x_max = length;
  r.y_min = 0.0;
  r.width = width;
  r.periodic_y = periodic;
  return r;
}

double ball(double r) { return 4.0 / 3.0 * pi * r * r * r; }

TEST(LaguerrePacking, TwoTouchingSpheresOfDifferentSizeMeetAtTheirTangentPlane) {
  // Radius 3u at x = 4u and radius u at x = 8u touch at x = 7u. A Voronoi diagram would cut
  // at 6u; the power diagram cuts at the tangent plane, so the cells are 7u and 3u long.
  const std::vector<Sphere> s{{4 * kU, 5 * kU, 3 * kU, 3 * kU}, {8 * kU, 5 * kU, 3 * kU, kU}};
  const double width = 10 * kU, height = 6 * kU;
  const LaguerrePacking p = jam::layer::laguerre_packing(s, region_of(10 * kU, width), 0.0, height);
  ASSERT_EQ(p.cells.size(), 2u);
  EXPECT_NEAR(p.cells[0].cell_volume, 7 * kU * width * height, 1e-9 * 7 * kU * width * height);
  EXPECT_NEAR(p.cells[1].cell_volume, 3 * kU * width * height, 1e-9 * 3 * kU * width * height);
  EXPECT_NEAR(p.cells[0].solid_volume, ball(3 * kU), 1e-12 * ball(3 * kU));
  EXPECT_NEAR(p.cells[1].local_packing, ball(kU) / (3 * kU * width * height), 1e-9);
  // The same two spheres with y bounded by walls instead of images: the same cells.
  const LaguerrePacking w = jam::layer::laguerre_packing(s, region_of(10 * kU, width, false), 0.0, height);
  ASSERT_EQ(w.cells.size(), 2u);
  EXPECT_NEAR(w.cells[0].cell_volume, p.cells[0].cell_volume, 1e-9 * p.cells[0].cell_volume);
}

TEST(LaguerrePacking, ASimpleCubicLatticeGivesCubesThatTileTheSlab) {
  // 6 x 5 x 3 touching spheres of radius u, the slab 6u high, y periodic over 10u.
  std::vector<Sphere> s;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 3; ++k) s.push_back({(1 + 2 * i) * kU, (1 + 2 * j) * kU, (1 + 2 * k) * kU, kU});
  const LaguerrePacking p = jam::layer::laguerre_packing(s, region_of(12 * kU, 10 * kU), 0.0, 6 * kU);
  ASSERT_EQ(p.cells.size(), s.size());
  EXPECT_EQ(p.hidden + p.outside_slab + p.at_region_ends, 0u);
  double total = 0.0;
  for (const auto& c : p.cells) {
    EXPECT_NEAR(c.local_packing, pi / 6.0, 1e-9);
    total += c.cell_volume;
  }
  const double box = 12 * kU * 10 * kU * 6 * kU;
  EXPECT_NEAR(total, box, 1e-9 * box);
  ASSERT_TRUE(p.mean && p.sd && p.global && p.p50);
  EXPECT_NEAR(*p.mean, pi / 6.0, 1e-9);
  EXPECT_NEAR(*p.sd, 0.0, 1e-9);
  EXPECT_NEAR(*p.global, pi / 6.0, 1e-9);
}

TEST(LaguerrePacking, WholeCellsOfAFaceCentredCubicLatticeHoldTheDensestPacking) {
  // Cube side a = 2 sqrt 2 r, 4 spheres per cube, 3 x 3 x 3 cubes shifted by a/4 off the walls.
  // A rhombic dodecahedron reaches a/2 from its centre along the axes, so the cells whose
  // centre is at least a/2 from the x and z walls are whole: volume a^3 / 4 each.
  const double r = kU, a = 2.0 * std::sqrt(2.0) * r;
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::vector<Sphere> s;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (const auto& b : basis)
          s.push_back({a * (0.25 + i + b[0]), a * (0.25 + j + b[1]), a * (0.25 + k + b[2]), r});
  const LaguerrePacking p = jam::layer::laguerre_packing(s, region_of(3 * a, 3 * a), 0.0, 3 * a);
  std::size_t whole = 0;
  for (const auto& c : p.cells) {
    const Sphere& q = s[c.sphere];
    const bool inner = q.x >= 0.5 * a - 1e-12 && q.x <= 2.5 * a + 1e-12 && q.z >= 0.5 * a - 1e-12 && q.z <= 2.5 * a + 1e-12;
    if (!inner) continue;
    ++whole;
    EXPECT_NEAR(c.cell_volume, a * a * a / 4.0, 1e-9 * a * a * a);
    EXPECT_NEAR(c.local_packing, pi / (3.0 * std::sqrt(2.0)), 1e-9);
  }
  // Centres sit at a/4 + k a/2 (k = 0..5) on each axis, with k_x + k_y + k_z even: 108 sites.
  // Whole cells have k_x and k_z in 1..4: 4 x 4 x 6 / 2 = 48. The spheres at x = a/4 and
  // 11a/4 cross the end walls (r > a/4) and are left out.
  EXPECT_EQ(whole, 48u);
  EXPECT_GT(p.at_region_ends, 0u);
  EXPECT_EQ(p.hidden, 0u);
}

TEST(LaguerrePacking, ARandomPolydisperseLayerTilesTheSlabAndEachCellHoldsItsSphere) {
  // Random sequential addition of radii 20-60 µm in a 2 x 1 x 0.2 mm slab, none overlapping
  // and none crossing a wall: the cells tile the slab, and a Laguerre cell holds its sphere
  // (local packing <= 1), which an unweighted Voronoi cell of a large sphere next to a small
  // one does not.
  std::mt19937_64 rng(3);
  const double length = 2e-3, width = 1e-3, height = 0.2e-3;
  std::uniform_real_distribution<double> ur(20e-6, 60e-6), u01(0.0, 1.0);
  std::vector<Sphere> s;
  for (int tries = 0; tries < 20000 && s.size() < 600; ++tries) {
    const double r = ur(rng);
    const Sphere c{r + (length - 2 * r) * u01(rng), width * u01(rng), r + (height - 2 * r) * u01(rng), r};
    bool free = true;
    for (const Sphere& o : s) {
      double dy = std::abs(c.y - o.y);
      dy = std::min(dy, width - dy);
      const double dx = c.x - o.x, dz = c.z - o.z;
      if (dx * dx + dy * dy + dz * dz < (c.r + o.r) * (c.r + o.r)) {
        free = false;
        break;
      }
    }
    if (free) s.push_back(c);
  }
  ASSERT_GT(s.size(), 300u);
  const LaguerrePacking p = jam::layer::laguerre_packing(s, region_of(length, width), 0.0, height);
  ASSERT_EQ(p.cells.size(), s.size());
  double total = 0.0, solid = 0.0;
  for (const auto& c : p.cells) {
    EXPECT_LE(c.local_packing, 1.0);
    EXPECT_NEAR(c.solid_volume, ball(s[c.sphere].r), 1e-12 * ball(s[c.sphere].r));
    total += c.cell_volume;
    solid += c.solid_volume;
  }
  const double box = length * width * height;
  EXPECT_NEAR(total, box, 1e-9 * box);
  ASSERT_TRUE(p.global && p.p10 && p.p90);
  EXPECT_NEAR(*p.global, solid / box, 1e-9);
  EXPECT_LE(*p.p10, *p.p50);
  EXPECT_LE(*p.p50, *p.p90);
}

TEST(LaguerrePacking, ASmallSphereDeepInsideALargeOneHasNoCellAndBadInputIsRefused) {
  const std::vector<Sphere> s{{5 * kU, 5 * kU, 3 * kU, 3 * kU}, {5.5 * kU, 5 * kU, 3 * kU, kU}};
  const Region region = region_of(10 * kU, 10 * kU);
  const LaguerrePacking p = jam::layer::laguerre_packing(s, region, 0.0, 6 * kU);
  ASSERT_EQ(p.cells.size(), 1u);
  EXPECT_EQ(p.cells[0].sphere, 0u);
  EXPECT_EQ(p.hidden, 1u);
  EXPECT_THROW(jam::layer::laguerre_packing(s, region, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(jam::layer::laguerre_packing(std::vector<Sphere>{{kU, kU, kU, -kU}}, region, 0.0, kU), std::invalid_argument);
  EXPECT_THROW(jam::layer::laguerre_packing(s, region_of(0.0, kU), 0.0, kU), std::invalid_argument);
}

}  // namespace test_laguerre_packing
