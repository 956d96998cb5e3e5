// A contact whose tangential and rolling load has gone: a sphere resting alone
// on a flat wall. Its Mindlin and rolling springs then decay exponentially to
// values of ~1e-77 m and ~1e-80 N m and below, where the product of their
// squared lengths underflows; the history carry must stay finite and exact
// there (it once turned the history into inf and NaN and stopped the smooth-base
// spreading case). The smoke preset on the smooth base is that case end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "tests/support/scenes.hpp"
#include "sim/contact/contact_law.hpp"
#include "sim/core/integrate.hpp"
#include "sim/contact/jkr.hpp"
#include "sim/contact/pair_table.hpp"
#include "sim/scene/spreading_case.hpp"
#include "sim/core/world.hpp"

using namespace jam;
using namespace jam::test;

namespace test_resting_contact {
constexpr double kR = 60e-6;  // the smallest sand size class, as the particle that failed
constexpr double kW = 8e-3;  // w = gamma (the default convention), gamma = 8 mJ/m2

// The history of the failing contact one step before it turned non-finite
// (smoke preset, smooth base, gap 300 um, step 74041, particle id 17).
const Vec3 kTinyXi(4.2735986948010078e-77, 4.2082393599170613e-76, 0.0);
const Vec3 kTinyRoll(6.370660564448459e-80, -7.4881561755526045e-80, 0.0);

// Whether both springs are non-zero with |xi|^2 |M|^2 below the smallest normal
// double: the regime a single shared division of the two cannot handle.
bool in_underflow_regime(const ContactHistory& h) {
  const double l1 = h.xi.squaredNorm(), l2 = h.m_roll.squaredNorm();
  return l1 > 0.0 && l2 > 0.0 && l1 * l2 < std::numeric_limits<double>::min();
}

bool finite(const ContactHistory& h) { return h.xi.allFinite() && h.m_roll.allFinite() && std::isfinite(h.sqrt_a); }

// Overlap of a resting JKR contact that carries the load f (> 0): the stable
// branch, found by bisection on the contact radius above the pull-off point.
double jkr_equilibrium_overlap(double f, double r, double e, double w) {
  double lo = std::cbrt(9.0 * std::numbers::pi * w * r * r / (8.0 * e)), hi = r;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (jkr_force(mid, r, e, w) < f ? lo : hi) = mid;
  }
  return jkr_overlap(0.5 * (lo + hi), r, e, w);
}

TEST(RestingContact, TinyHistoryIsCarriedLikeAScaledUpOne) {
  // carry_into_plane is linear in each vector apart from the length it keeps,
  // so at any scale it must give the scaled result of an ordinary-sized history;
  // 2^256 scales exactly and brings |xi| to ~5 and |M| to ~1e-2, where
  // |xi|^2 |M|^2 is near 1. With a flat wall's fixed normal it changes nothing.
  const int k = 256;
  for (const Vec3& n : {Vec3(0, 0, 1), Vec3(0.01, -0.02, 1.0).normalized()}) {
    for (double spin : {0.0, 1e-4}) {
      Vec3 t1 = kTinyXi, t2 = kTinyRoll;
      carry_into_plane(t1, t2, n, spin);
      Vec3 b1 = kTinyXi.unaryExpr([&](double v) { return std::ldexp(v, k); });
      Vec3 b2 = kTinyRoll.unaryExpr([&](double v) { return std::ldexp(v, k); });
      carry_into_plane(b1, b2, n, spin);
      ASSERT_TRUE(t1.allFinite() && t2.allFinite()) << "n = " << n.transpose() << ", spin " << spin;
      const Vec3 s1 = t1.unaryExpr([&](double v) { return std::ldexp(v, k); });
      const Vec3 s2 = t2.unaryExpr([&](double v) { return std::ldexp(v, k); });
      EXPECT_LT((s1 - b1).norm(), 1e-13 * b1.norm());
      EXPECT_LT((s2 - b2).norm(), 1e-13 * b2.norm());
      // Lengths kept, tangent plane reached.
      EXPECT_NEAR(t1.norm(), kTinyXi.norm(), 1e-13 * kTinyXi.norm());
      EXPECT_NEAR(t2.norm(), kTinyRoll.norm(), 1e-13 * kTinyRoll.norm());
      EXPECT_LT(std::abs(t1.dot(n)), 1e-13 * t1.norm());
      if (n.z() == 1.0 && spin == 0.0) {
        EXPECT_EQ(t1, kTinyXi);
        EXPECT_EQ(t2, kTinyRoll);
      }
    }
  }
}

TEST(RestingContact, SphereOnAPlaneWithTinySpringsFeelsOnlyItsNormalForce) {
  // The failing contact itself: a sand sphere at rest on a sand plane (R* = r,
  // infinite wall mass), JKR with rolling resistance, the tiny history above.
  const PairTable table = build_pair_table(sand_scene(Vec3::Zero(), Vec3::Ones()));
  const PairParams& p = table(0, 0);
  ASSERT_EQ(p.work_of_adhesion, kW);
  ASSERT_GT(p.rolling_friction, 0.0);
  const double m = sphere_mass(kR), inertia = 0.4 * m * kR * kR;
  const double overlap = jkr_equilibrium_overlap(m * 9.81, kR, p.e_star, kW);
  const ContactGeometry g{Vec3(0, 0, 1), overlap, kR, 1.0 / kR, m, kR - overlap, 0.0, inertia + m * kR * kR};
  const ContactMotion rest{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.0};
  ContactHistory h{kTinyXi, kTinyRoll, 0.0};
  ASSERT_TRUE(in_underflow_regime(h));
  const ContactResult r = evaluate_contact(p, g, rest, 3.165e-7, h);
  ASSERT_TRUE(r.force_i.allFinite() && r.torque_i.allFinite() && r.torque_j.allFinite() && finite(h));
  // At rest the normal force is the JKR force at this overlap: the weight.
  const double a = jkr_contact_radius(overlap, kR, p.e_star, kW, 0.0);
  EXPECT_NEAR(r.fn, jkr_force(a, kR, p.e_star, kW), 1e-9 * m * 9.81);
  EXPECT_NEAR(r.fn, m * 9.81, 1e-9 * m * 9.81);
  EXPECT_NEAR(r.force_i.z(), r.fn, 1e-12 * m * 9.81);
  // The tangential force is the spring's, S_t |xi|, and the springs were only carried.
  EXPECT_NEAR(r.ft.norm(), 8.0 * p.g_star * a * kTinyXi.norm(), 1e-9 * 8.0 * p.g_star * a * kTinyXi.norm());
  EXPECT_NEAR(h.xi.norm(), kTinyXi.norm(), 1e-13 * kTinyXi.norm());
  EXPECT_NEAR(h.m_roll.norm(), kTinyRoll.norm(), 1e-13 * kTinyRoll.norm());
  EXPECT_LT(r.torque_i.norm(), 1e-60);
}

TEST(RestingContact, SphereSettlingOnAPlaneKeepsFiniteForcesWhileItsSpringsDecay) {
  // Dropped with a little sliding speed, so both springs load and then decay.
  Scene s = sand_scene(Vec3(0, 0, -1e-4), Vec3(1e-3, 1e-3, 1e-3));
  add_plane(s, "base", Vec3(0, 0, 0), Vec3(0, 0, 1));
  add_particle(s, Vec3(0.5e-3, 0.5e-3, kR + 1e-7), kR, Vec3(2e-3, 1e-3, 0.0));
  World w = make_world(s);
  bool went_tiny = false;
  // ~15,000 steps take the springs through the underflow regime; 25,000 leave margin.
  for (int k = 0; k < 25000; ++k) {
    ASSERT_NO_THROW(advance(w)) << "step " << k;
    const ContactHistory& h = w.wall_contacts.hist[0];
    ASSERT_TRUE(finite(h) && w.wall_contacts.force[0].allFinite()) << "step " << k;
    went_tiny = went_tiny || in_underflow_regime(h);
  }
  ASSERT_TRUE(w.wall_contacts.active[0]);
  EXPECT_TRUE(went_tiny) << "the springs never reached the regime this test is about";
  // At rest on the plane: the base carries the weight, nothing tangential, and
  // the sphere sits at the JKR overlap of that load.
  const double weight = sphere_mass(kR) * 9.81;
  EXPECT_NEAR(w.walls[0].force.z(), -weight, 1e-6 * weight);
  EXPECT_LT(w.walls[0].force.head<2>().norm(), 1e-9 * weight);
  EXPECT_LT(w.p.v[0].norm(), 1e-9);
  const double overlap = jkr_equilibrium_overlap(weight, kR, e_star_sand(), kW);
  EXPECT_NEAR(w.p.x[0].z(), kR - overlap, 1e-6 * std::abs(overlap));
}

TEST(RestingContact, SmokePresetOnTheSmoothBaseRunsToTheEnd) {
  // The case that stopped at step 74042 with particle id 17 not finite.
  SpreadingCase c = spreading_preset("smoke");
  c.base = BaseType::smooth;
  c.gap_height = 300e-6;
  const Scene s = build_spreading_scene(c);
  World w = make_world(s);
  const auto steps = static_cast<std::int64_t>(std::llround(s.run.duration / w.dt));
  ASSERT_GT(steps, 74042);
  ASSERT_NO_THROW(advance(w, steps));
  EXPECT_GT(w.p.size(), 0.9 * static_cast<double>(c.heap_particles));
  for (std::size_t i = 0; i < w.p.size(); ++i) ASSERT_TRUE(w.p.x[i].allFinite() && w.p.v[i].allFinite());
  for (const Wall& wall : w.walls) EXPECT_TRUE(wall.force.allFinite()) << wall.name;
}

}  // namespace test_resting_contact
