// contact.friction_limit: which normal force caps the Coulomb friction of a
// cohesive (JKR) contact. On the Hertz part a contact at rest, held only by
// adhesion, can carry a shear of mu F_Hertz, up to 4 mu times its pull-off force;
// on the net force only mu times the load beyond the adhesion.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "tests/support/scenes.hpp"
#include "sim/contact/contact_law.hpp"
#include "sim/schema/errors.hpp"
#include "sim/contact/jkr.hpp"
#include "sim/contact/pair_table.hpp"
#include "sim/scene/scene_toml.hpp"

using namespace jam;
using namespace jam::test;

namespace test_friction_limit {
constexpr double kR = 70e-6;   // a 140 um sand particle on a flat wall (R* = r)
constexpr double kW = 8e-3;    // w = gamma (the default adhesion_convention)

// A sliding contact: a tangential spring stretched far beyond any Coulomb limit.
ContactResult sliding(const PairParams& p, double overlap, bool cap_on_net) {
  const double m = sphere_mass(kR), inertia = 0.4 * m * kR * kR;
  const ContactGeometry g{Vec3(0, 0, 1), overlap, kR, 1.0 / kR, m, kR - overlap, 0.0, inertia + m * kR * kR};
  const ContactMotion rest{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.0};
  ContactHistory h{Vec3(1e-5, 0, 0), Vec3::Zero(), 0.0};
  return evaluate_contact(p, g, rest, 3e-7, h, cap_on_net);
}

TEST(FrictionLimit, CapsOnTheHertzPartOrOnTheNetJkrForce) {
  const PairTable table = build_pair_table(sand_scene(Vec3::Zero(), Vec3::Ones()));
  const PairParams& p = table(0, 0);
  ASSERT_EQ(p.work_of_adhesion, kW);
  const double pull_off = 1.5 * std::numbers::pi * kW * kR;
  // Overlaps from just touching to a contact loaded well beyond its adhesion.
  for (const double overlap : {0.0, 0.2e-6, 1e-6, 4e-6}) {
    const double a = jkr_contact_radius(overlap, kR, p.e_star, kW, 0.0);
    const double f_hertz = 4.0 * p.e_star * a * a * a / (3.0 * kR);
    const double f_net = jkr_force(a, kR, p.e_star, kW);
    const ContactResult hertz = sliding(p, overlap, false), net = sliding(p, overlap, true);
    EXPECT_NEAR(hertz.ft.norm(), p.friction * f_hertz, 1e-9 * p.friction * f_hertz) << overlap;
    EXPECT_NEAR(net.ft.norm(), p.friction * std::max(f_net, 0.0), 1e-9 * p.friction * f_hertz + 1e-18) << overlap;
    // The normal force itself is the same law either way.
    EXPECT_EQ(hertz.fn, net.fn);
    // At zero overlap (a^3 = 2 pi w R^2 / E*) the contact pulls (F_net < 0):
    // it holds a shear of mu F_Hertz = mu 8 pi w R / 3 = mu 16/9 pull-off on
    // the Hertz part, none on the net force.
    if (overlap == 0.0) {
      EXPECT_LT(f_net, 0.0);
      EXPECT_NEAR(f_hertz, 16.0 / 9.0 * pull_off, 1e-6 * pull_off);
      EXPECT_EQ(net.ft.norm(), 0.0);
    }
  }
}

TEST(FrictionLimit, SceneKeyChoosesItForPairsAndWalls) {
  const Scene def = load_scene_string(sand_scene_toml(""), "f.toml");
  EXPECT_EQ(def.contact.friction_limit, FrictionLimit::net);
  struct Case {
    const char* word;
    FrictionLimit limit;
    bool pairs, walls;
  };
  for (const Case c : {Case{"hertz", FrictionLimit::hertz, false, false}, Case{"net", FrictionLimit::net, true, true},
                       Case{"net_on_walls", FrictionLimit::net_on_walls, false, true}}) {
    const Scene s = load_scene_string(sand_scene_toml("friction_limit = \"" + std::string(c.word) + "\"\n"), "f.toml");
    EXPECT_EQ(s.contact.friction_limit, c.limit) << c.word;
    const PairParams p = build_pair_table(s)(0, 0);  // a copy: the table is a temporary
    EXPECT_EQ(p.net_friction_pairs, c.pairs) << c.word;
    EXPECT_EQ(p.net_friction_walls, c.walls) << c.word;
  }
  try {
    load_scene_string(sand_scene_toml("friction_limit = \"net-walls\"\n"), "f.toml");
    FAIL() << "expected an error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("f.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("contact.friction_limit"), std::string::npos) << m;
    EXPECT_NE(m.find("net_on_walls"), std::string::npos) << m;
  }
}

// "offset" (LAMMPS's pair granular jkr, Thornton and Yin): both caps on |F_net + 2 F_pull-off|,
// so a contact held only by adhesion (F_net = 0) resists sliding with mu 2 F_pull-off and
// rolling with mu_r R* 2 F_pull-off, and a stretched neck at pull-off still holds mu F_pull-off.
TEST(FrictionLimit, OffsetCapsAddTwicePullOffToTheNetForce) {
  const Scene s = load_scene_string(
      sand_scene_toml("friction_limit = \"offset\"\nrolling_limit = \"offset\"\n") + "rolling_friction = 0.8\n", "f.toml");
  EXPECT_EQ(s.contact.friction_limit, FrictionLimit::offset);
  EXPECT_EQ(s.contact.rolling_limit, RollingLimit::offset);
  const PairParams p = build_pair_table(s)(0, 0);
  ASSERT_EQ(p.work_of_adhesion, kW);
  EXPECT_TRUE(p.net_friction_pairs);
  EXPECT_TRUE(p.net_friction_walls);
  EXPECT_FALSE(p.hertz_rolling_limit);
  EXPECT_DOUBLE_EQ(p.friction_offset, 3.0 * std::numbers::pi * kW);
  EXPECT_DOUBLE_EQ(p.rolling_offset, 3.0 * std::numbers::pi * kW);
  ASSERT_GT(p.rolling_friction, 0.0);
  const double pull_off = 1.5 * std::numbers::pi * kW * kR;
  const double m = sphere_mass(kR), inertia = 0.4 * m * kR * kR;
  for (const double overlap : {0.0, 0.2e-6, 1e-6, 4e-6}) {
    const double a = jkr_contact_radius(overlap, kR, p.e_star, kW, 0.0);
    const double f_net = jkr_force(a, kR, p.e_star, kW);
    const double load = f_net + 2.0 * pull_off;
    const ContactResult r = sliding(p, overlap, true);
    EXPECT_NEAR(r.ft.norm(), p.friction * load, 1e-9 * p.friction * load) << overlap;
    // A rolling spring wound far beyond its cap is held at mu_r R* (F_net + 2 F_pull-off).
    const ContactGeometry g{Vec3(0, 0, 1), overlap, kR, 1.0 / kR, m, kR - overlap, 0.0, inertia + m * kR * kR};
    const ContactMotion rest{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.0};
    ContactHistory h{Vec3::Zero(), Vec3(0, 1.0, 0), 0.0};
    evaluate_contact(p, g, rest, 3e-7, h, true);
    EXPECT_NEAR(h.m_roll.norm(), p.rolling_friction * kR * load, 1e-9 * p.rolling_friction * kR * load) << overlap;
  }
  // Where the net law has nothing at zero net load, offset keeps 2 mu pull-off forces.
  Scene net_scene = sand_scene(Vec3::Zero(), Vec3::Ones());
  net_scene.contact.friction_limit = FrictionLimit::net;
  net_scene.contact.rolling_limit = RollingLimit::net;
  const PairParams net = build_pair_table(net_scene)(0, 0);
  EXPECT_EQ(net.friction_offset, 0.0);
  EXPECT_EQ(net.rolling_offset, 0.0);
}

}  // namespace test_friction_limit
