// Walls: the force particles exert on a wall, the rough base's measured
// roughness, and the blade block's edges and corners.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/support/scenes.hpp"
#include "sim/core/integrate.hpp"
#include "sim/scene/walls.hpp"
#include "sim/core/world.hpp"

using namespace jam;
using namespace jam::test;

namespace test_walls {
WallSpec rough_spec(double cap_r, double pitch) {
  WallSpec w;
  w.kind = WallKind::rough_plane;
  w.name = "base";
  w.material = "sand";
  w.top_z = 0.0;
  w.cap_radius = cap_r;
  w.cap_spacing = pitch;
  return w;
}

TEST(Walls, RestingSphereLoadsTheBaseWithItsWeight) {
  for (bool rough : {false, true}) {
    Scene s = sand_scene(Vec3(0, 0, -1e-4), Vec3(1e-3, 1e-3, 1e-3));
    if (rough)
      s.walls.push_back(rough_spec(50e-6, 56e-6));
    else
      add_plane(s, "base", Vec3(0, 0, 0), Vec3(0, 0, 1));
    const double r = 100e-6;
    add_particle(s, Vec3(0.5e-3, 0.5e-3, r + 2e-6), r);
    World w = make_world(s);
    advance(w, static_cast<std::int64_t>(0.02 / w.dt));  // fall 2 um, bounce, settle
    // The particle pushes the base down: the force on the base is -m g.
    const double weight = sphere_mass(r) * 9.81;
    EXPECT_NEAR(w.walls[0].force.z(), -weight, 1e-3 * weight) << (rough ? "rough" : "smooth");
    EXPECT_NEAR(w.walls[0].force.x(), 0.0, 1e-3 * weight);
    EXPECT_LT(w.p.v[0].norm(), 1e-4);
    // It rests on the surface, not below it: centre about one radius above the tops.
    EXPECT_GT(w.p.x[0].z(), r - 10e-6);
    EXPECT_LT(w.p.x[0].z(), r + 1e-6);
  }
}

TEST(Walls, RoughBaseRoughnessMatchesAnIndependentEstimate) {
  Box box;
  box.lower = Vec3(0, 0, -1e-4);
  box.upper = Vec3(2e-3, 1.008e-3, 1e-3);  // 18 pitches of 56 um in y
  for (double pitch : {40e-6, 56e-6, 70e-6}) {
    const RoughBase rb = build_rough_base(rough_spec(50e-6, pitch), 0, box);
    // Monte Carlo over random points, against the grid used by measure_roughness.
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> ux(0.2e-3, 1.8e-3), uy(0.0, box.width_y());
    std::vector<double> z(200000);
    double mean = 0.0;
    for (auto& v : z) {
      v = rough_surface_height(rb, box, ux(rng), uy(rng));
      mean += v;
    }
    mean /= static_cast<double>(z.size());
    double ra = 0.0;
    for (double v : z) ra += std::abs(v - mean);
    ra /= static_cast<double>(z.size());
    EXPECT_NEAR(rb.ra, ra, 0.02 * ra) << pitch;
    EXPECT_LE(rb.rz, 50e-6 - std::sqrt(50e-6 * 50e-6 - 0.5 * pitch * pitch) + 1e-9);  // deepest: lattice cell centre
  }
  // The demo's caps: R = 50 um at 56 um gives the paper's Ra of about 3 um.
  const RoughBase demo = build_rough_base(rough_spec(50e-6, 56e-6), 0, box);
  EXPECT_NEAR(demo.ra, 3.1e-6, 0.2e-6);
}

TEST(Walls, BlockContactsFacesEdgesAndCorners) {
  Wall b;
  b.kind = WallKind::block;
  b.lower0 = Vec3(0, 0, 0);
  b.upper0 = Vec3(1, 1, 1);
  const WallHit face = block_hit(b, Vec3(0.5, 0.5, 1.2));
  EXPECT_NEAR(face.dist, 0.2, 1e-15);
  EXPECT_NEAR(face.n.z(), 1.0, 1e-15);
  const WallHit edge = block_hit(b, Vec3(1.3, 0.5, 1.4));
  EXPECT_NEAR(edge.dist, 0.5, 1e-15);
  EXPECT_NEAR(edge.n.x(), 0.6, 1e-15);
  EXPECT_NEAR(edge.n.z(), 0.8, 1e-15);
  const WallHit corner = block_hit(b, Vec3(-1, -1, -1));
  EXPECT_NEAR(corner.dist, std::sqrt(3.0), 1e-15);
  const WallHit inside = block_hit(b, Vec3(0.5, 0.9, 0.5));
  EXPECT_NEAR(inside.dist, -0.1, 1e-15);
  EXPECT_NEAR(inside.n.y(), 1.0, 1e-15);
  // A moved block: the offset shifts every face.
  b.offset = Vec3(2, 0, 0);
  EXPECT_NEAR(block_hit(b, Vec3(2.5, 0.5, 1.2)).dist, 0.2, 1e-15);
}

}  // namespace test_walls
