// The conical shell (a funnel wall): its closest point against a brute-force
// search over the surface, a frictionless grain sliding down its inner face at
// g cos(alpha), and the scene file's checks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/support/scenes.hpp"
#include "sim/core/integrate.hpp"
#include "sim/core/world.hpp"
#include "sim/scene/scene_toml.hpp"
#include "sim/scene/walls.hpp"
#include "sim/schema/errors.hpp"

using namespace jam;
using namespace jam::test;

namespace test_cone_wall {

Wall funnel_wall() {
  Wall wall;
  wall.kind = WallKind::cone;
  wall.point = Vec3(0.3, -0.2, 1.0);
  wall.lower_radius = 0.25;
  wall.upper_radius = 1.0;
  wall.height = 1.3;
  return wall;
}

// The shell point at azimuth phi and meridian fraction t.
Vec3 shell_point(const Wall& wall, double phi, double t) {
  const double rho = wall.lower_radius + t * (wall.upper_radius - wall.lower_radius);
  return wall.point + Vec3(rho * std::cos(phi), rho * std::sin(phi), t * wall.height);
}


TEST(ConeWall, ClosestPointMatchesABruteForceSearchOverTheShell) {
  const Wall wall = funnel_wall();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.6, 1.6), uz(-0.5, 3.0);
  const int n_phi = 720, n_t = 600;
  const double pitch = std::max(2.0 * M_PI * wall.upper_radius / n_phi, std::hypot(0.75, 1.3) / n_t);
  for (int q = 0; q < 150; ++q) {
    // Inside, outside, below the outlet, above the rim and on the axis.
    Vec3 x = wall.point + Vec3(u(rng), u(rng), uz(rng));
    if (q == 0) x = wall.point + Vec3(0, 0, 0.4);
    const WallHit hit = wall_hit(wall, x);
    ASSERT_NEAR(hit.n.norm(), 1.0, 1e-12) << q;
    // The foot of the normal lies on the shell.
    const Vec3 foot = x - hit.dist * hit.n;
    const double rho = std::hypot(foot.x() - wall.point.x(), foot.y() - wall.point.y());
    const double t = (foot.z() - wall.point.z()) / wall.height;
    EXPECT_GE(t, -1e-12) << q;
    EXPECT_LE(t, 1.0 + 1e-12) << q;
    EXPECT_NEAR(rho, wall.lower_radius + t * (wall.upper_radius - wall.lower_radius), 1e-12) << q;
    double best = INFINITY;
    for (int i = 0; i < n_phi; ++i)
      for (int j = 0; j <= n_t; ++j)
        best = std::min(best, (x - shell_point(wall, 2.0 * M_PI * i / n_phi, static_cast<double>(j) / n_t)).norm());
    // No sample is closer than the hit, and the nearest sample is within one pitch of it.
    EXPECT_GE(best, hit.dist - 1e-12) << q;
    EXPECT_LE(best, hit.dist + pitch) << q;
  }
}

TEST(ConeWall, RimsAndFacesGiveTheirOwnNormals) {
  const Wall wall = funnel_wall();
  // Straight above the upper rim: the rim circle is the closest point.
  const WallHit rim = cone_hit(wall, wall.point + Vec3(wall.upper_radius, 0, wall.height + 0.2));
  EXPECT_NEAR(rim.dist, 0.2, 1e-12);
  EXPECT_NEAR(rim.n.z(), 1.0, 1e-12);
  // On the inner face's normal line: the normal points inwards and up.
  const double len = std::hypot(0.75, 1.3);
  const Vec3 inward(-1.3 / len, 0.0, 0.75 / len);
  const WallHit face = cone_hit(wall, shell_point(wall, 0.0, 0.5) + 0.05 * inward);
  EXPECT_NEAR(face.dist, 0.05, 1e-12);
  EXPECT_NEAR((face.n - inward).norm(), 0.0, 1e-12);
  // The same point outside the shell: the normal flips.
  const WallHit out = cone_hit(wall, shell_point(wall, 0.0, 0.5) - 0.05 * inward);
  EXPECT_NEAR((out.n + inward).norm(), 0.0, 1e-12);
  // A lifted cone carries its rims with it.
  Wall lifted = wall;
  lifted.offset = Vec3(0, 0, 0.5);
  EXPECT_NEAR(cone_hit(lifted, wall.point + Vec3(wall.upper_radius, 0, wall.height + 0.7)).dist, 0.2, 1e-12);
}

// A frictionless grain on the inner face of a funnel whose wall makes alpha with the
// vertical axis slides down its meridian at a = g cos(alpha) and stays in its plane.
TEST(ConeWall, AFrictionlessGrainSlidesDownTheInnerFaceAtGCosAlpha) {
  const double r = 100e-6, g = 9.81;
  for (double alpha_deg : {20.0, 35.0}) {
    const double alpha = alpha_deg * M_PI / 180.0;
    Scene s = sand_scene(Vec3(-6e-3, -6e-3, -1e-3), Vec3(6e-3, 6e-3, 8e-3));
    make_hertz(s, 0.7, 0.0);
    s.run.time_step = 1e-7;
    WallSpec c;
    c.kind = WallKind::cone;
    c.name = "funnel";
    c.material = "sand";
    c.point = Vec3(0, 0, 0);
    c.lower_radius = 0.5e-3;
    c.height = 6e-3;
    c.upper_radius = c.lower_radius + c.height * std::tan(alpha);
    s.walls.push_back(c);
    // At the static Hertz overlap of the normal load m g sin(alpha).
    const double fn = sphere_mass(r) * g * std::sin(alpha);
    const double overlap = std::pow(3.0 * fn / (4.0 * e_star_sand() * std::sqrt(r)), 2.0 / 3.0);
    const Vec3 down_slope = -Vec3(std::sin(alpha), 0.0, std::cos(alpha));
    const Vec3 inward(-std::cos(alpha), 0.0, std::sin(alpha));
    const double h = 5e-3;
    add_particle(s, Vec3(c.lower_radius + h * std::tan(alpha), 0.0, h) + (r - overlap) * inward, r);
    World wall = make_world(s);
    const double t = 6e-3;
    const auto half = static_cast<std::int64_t>(0.5 * t / wall.dt);
    advance(wall, half);
    const double v1 = wall.p.v[0].dot(down_slope);
    advance(wall, half);
    const double dv = wall.p.v[0].dot(down_slope) - v1;
    const double a = g * std::cos(alpha);
    EXPECT_NEAR(dv, 0.5 * a * t, 0.01 * 0.5 * a * t) << alpha_deg;
    EXPECT_NEAR(wall.p.x[0].y(), 0.0, 1e-12) << alpha_deg;
    EXPECT_GT(wall.walls[0].force.norm(), 0.5 * fn) << "the grain presses on the funnel";
  }
}

TEST(ConeWall, SceneFileReadsAConeAndNamesItsBadKeys) {
  const std::string head =
      "[run]\nduration = 1e-3\n[domain]\nlower = [0, 0, 0]\nupper = [1e-2, 1e-2, 1e-2]\n"
      "[[materials]]\nname = \"sand\"\ndensity = 2650\nyoungs_modulus = 50e6\npoisson_ratio = 0.3\n"
      "[[particles]]\nposition = [5e-3, 5e-3, 5e-3]\nradius = 1e-4\nmaterial = \"sand\"\n"
      "[[walls]]\ntype = \"cone\"\nname = \"funnel\"\nmaterial = \"sand\"\n";
  const Scene s = load_scene_string(
      head + "point = [5e-3, 5e-3, 2e-3]\nlower_radius = 1e-3\nupper_radius = 3e-3\nheight = 4e-3\n", "cone.toml");
  ASSERT_EQ(s.walls.size(), 1u);
  EXPECT_EQ(s.walls[0].kind, WallKind::cone);
  EXPECT_DOUBLE_EQ(s.walls[0].upper_radius, 3e-3);
  EXPECT_DOUBLE_EQ(s.walls[0].height, 4e-3);
  const auto error_of = [&](const std::string& body) -> std::string {
    try {
      load_scene_string(head + body, "cone.toml");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  {
    const std::string none = error_of("point = [5e-3, 5e-3, 2e-3]\nlower_radius = 1e-3\nupper_radius = 1e-3\nheight = 0\n");
    EXPECT_NE(none.find("walls[0].height"), std::string::npos) << none;
    const std::string across =
        error_of("point = [5e-3, 1e-3, 2e-3]\nlower_radius = 1e-3\nupper_radius = 3e-3\nheight = 4e-3\n");
    EXPECT_NE(across.find("walls[0].point"), std::string::npos) << across;
    EXPECT_NE(across.find("periodic"), std::string::npos) << across;
    const std::string missing = error_of("point = [5e-3, 5e-3, 2e-3]\nlower_radius = 1e-3\nheight = 4e-3\n");
    EXPECT_NE(missing.find("upper_radius"), std::string::npos) << missing;
    // A cone may be lifted; its segments are checked like a block's.
    const Scene lifted = load_scene_string(
        head + "point = [5e-3, 5e-3, 2e-3]\nlower_radius = 1e-3\nupper_radius = 3e-3\nheight = 4e-3\n"
               "[[walls.motion]]\nt_begin = 0\nt_end = 0.1\nvelocity = [0, 0, 0.02]\n",
        "cone.toml");
    ASSERT_EQ(lifted.walls[0].motion.segments.size(), 1u);
    const std::string backwards = error_of(
        "point = [5e-3, 5e-3, 2e-3]\nlower_radius = 1e-3\nupper_radius = 3e-3\nheight = 4e-3\n"
        "[[walls.motion]]\nt_begin = 0.1\nt_end = 0.05\nvelocity = [0, 0, 1]\n");
    EXPECT_NE(backwards.find("walls[0].motion[0].t_end"), std::string::npos) << backwards;
  }
}

}  // namespace test_cone_wall
