// contact.rolling_limit: which normal force caps the rolling moment of a
// cohesive (JKR) contact, |M_r| <= mu_r R* F. On the net force a contact held
// only by adhesion (zero net load) has no rolling resistance at all; on the
// Hertz part it keeps mu_r R* F_Hertz, which at zero net load is mu_r R* 6 pi w R*.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "tests/support/scenes.hpp"
#include "sim/contact/contact_law.hpp"
#include "sim/schema/errors.hpp"
#include "sim/contact/jkr.hpp"
#include "sim/contact/pair_table.hpp"
#include "sim/scene/scene_toml.hpp"

using namespace jam;
using namespace jam::test;

namespace test_rolling_limit {
constexpr double kR = 70e-6;  // a 140 um sand particle on a flat wall (R* = r)
constexpr double kW = 8e-3;  // w = gamma (the default convention)

// A contact whose rolling spring is wound far beyond any cap, with no tangential
// spring, so the torque on i is the capped rolling moment alone.
Vec3 rolling_moment(const PairParams& p, double overlap) {
  const double m = sphere_mass(kR), inertia = 0.4 * m * kR * kR;
  const ContactGeometry g{Vec3(0, 0, 1), overlap, kR, 1.0 / kR, m, kR - overlap, 0.0, inertia + m * kR * kR};
  const ContactMotion rest{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.0};
  ContactHistory h{Vec3::Zero(), Vec3(1e-6, 0, 0), 0.0};
  return evaluate_contact(p, g, rest, 3e-7, h).torque_i;
}

PairParams with_limit(RollingLimit limit) {
  Scene s = sand_scene(Vec3::Zero(), Vec3::Ones());
  s.contact.rolling_limit = limit;
  return build_pair_table(s)(0, 0);
}

TEST(RollingLimit, CapsOnTheNetJkrForceOrOnItsHertzPart) {
  const PairParams net = with_limit(RollingLimit::net), hertz = with_limit(RollingLimit::hertz);
  ASSERT_EQ(net.work_of_adhesion, kW);
  ASSERT_GT(net.rolling_friction, 0.0);
  // The overlap of zero net force: a0^3 = 9 pi w R*^2 / (2 E*), delta0 = a0^2 / (3 R*).
  const double a0 = std::cbrt(9.0 * std::numbers::pi * kW * kR * kR / (2.0 * net.e_star));
  const double delta0 = a0 * a0 / (3.0 * kR);
  for (const double overlap : {0.3 * delta0, delta0, 4.0 * delta0}) {
    const double a = jkr_contact_radius(overlap, kR, net.e_star, kW, 0.0);
    const double f_hertz = 4.0 * net.e_star * a * a * a / (3.0 * kR);
    const double f_net = jkr_force(a, kR, net.e_star, kW);
    const double cap_net = net.rolling_friction * kR * std::abs(f_net);
    const double cap_hertz = hertz.rolling_friction * kR * f_hertz;
    EXPECT_NEAR(rolling_moment(net, overlap).norm(), cap_net, 1e-9 * cap_hertz) << overlap;
    EXPECT_NEAR(rolling_moment(hertz, overlap).norm(), cap_hertz, 1e-9 * cap_hertz) << overlap;
    // The moment opposes the wound spring's sense either way.
    EXPECT_GE(rolling_moment(hertz, overlap).x(), 0.0);
  }
  // At zero net load the Hertz part is 6 pi w R* (four pull-off forces): the net cap is
  // (almost) nothing, the Hertz cap mu_r R* 6 pi w R*.
  const double at_rest = rolling_moment(hertz, delta0).norm();
  EXPECT_NEAR(at_rest, hertz.rolling_friction * kR * 6.0 * std::numbers::pi * kW * kR, 1e-6 * at_rest);
  EXPECT_LT(rolling_moment(net, delta0).norm(), 1e-6 * at_rest);
}

TEST(RollingLimit, SceneKeyChoosesItAndNamesABadWord) {
  EXPECT_EQ(load_scene_string(sand_scene_toml(""), "r.toml").contact.rolling_limit, RollingLimit::offset);
  for (const auto& [word, limit] : {std::pair{"net", RollingLimit::net}, std::pair{"hertz", RollingLimit::hertz},
                                    std::pair{"offset", RollingLimit::offset}}) {
    const Scene s = load_scene_string(sand_scene_toml("rolling_limit = \"" + std::string(word) + "\"\n"), "r.toml");
    EXPECT_EQ(s.contact.rolling_limit, limit) << word;
    EXPECT_EQ(build_pair_table(s)(0, 0).hertz_rolling_limit, limit == RollingLimit::hertz) << word;
  }
  try {
    load_scene_string(sand_scene_toml("rolling_limit = \"Hertz\"\n"), "r.toml");
    FAIL() << "expected an error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("r.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("contact.rolling_limit"), std::string::npos) << m;
    EXPECT_NE(m.find("\"hertz\""), std::string::npos) << m;
  }
}

}  // namespace test_rolling_limit
