// The contact law in isolation: Hertz and JKR against their closed forms, the
// Coulomb and rolling caps, and objectivity under rigid rotation.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "sim/contact/contact_law.hpp"
#include "sim/contact/jkr.hpp"
#include "sim/contact/pair_table.hpp"

using namespace jam;

namespace test_contact_law {
constexpr double kE = 27.47e6;  // E* of the sand pair [Pa]
constexpr double kR = 50e-6;    // R* [m]

PairParams params(double w, double mu = 0.65, double mu_r = 0.0, double e = 0.7) {
  PairParams p;
  p.e_star = kE;
  p.g_star = 0.5 * kE;
  p.beta = damping_ratio_from_restitution(e);
  p.friction = mu;
  p.rolling_friction = mu_r;
  p.rolling_damping = 0.3;
  p.work_of_adhesion = w;
  finish_pair_params(p);
  return p;
}

ContactGeometry geometry(double overlap, const Vec3& n = Vec3(0, 0, 1)) {
  return {n, overlap, kR, 1.0 / kR, 1e-8, 100e-6, 100e-6, 1e-16};
}

ContactMotion at_rest() { return {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.0}; }

TEST(Hertz, ForceMatchesFormula) {
  const PairParams p = params(0.0);
  for (double overlap : {1e-9, 1e-8, 1e-7, 1e-6}) {
    ContactHistory h;
    const ContactResult r = evaluate_contact(p, geometry(overlap), at_rest(), 1e-8, h);
    const double expected = 4.0 / 3.0 * kE * std::sqrt(kR) * std::pow(overlap, 1.5);
    EXPECT_NEAR(r.fn, expected, 1e-12 * expected) << overlap;
    EXPECT_NEAR(r.fn, expected, 1e-12 * expected);
  }
}

TEST(Jkr, ForceOverlapCurveMatchesAnalytic) {
  const double w = 16e-3;
  const double a_c = jkr_critical_radius(kR, kE, w);
  // Walk the stable branch from the detachment point to a large contact radius.
  for (int k = 0; k <= 200; ++k) {
    const double a = a_c * std::pow(100.0, k / 200.0);
    const double overlap = a * a / kR - std::sqrt(2.0 * std::numbers::pi * w * a / kE);
    const double f = 4.0 * kE * a * a * a / (3.0 * kR) - std::sqrt(8.0 * std::numbers::pi * w * kE * a * a * a);
    // At a_c itself d delta / d a = 0: a is ill-conditioned there (Newton meets a double root).
    const double tol = k == 0 ? 1e-5 : 1e-9;
    EXPECT_NEAR(jkr_contact_radius(overlap, kR, kE, w, 0.0), a, tol * a) << k;
    EXPECT_NEAR(jkr_contact_radius(overlap, kR, kE, w, 0.7 * a), a, tol * a) << k;
    ContactHistory h;
    const ContactResult r = evaluate_contact(params(w), geometry(overlap), at_rest(), 1e-8, h);
    EXPECT_NEAR(r.fn, f, (k == 0 ? 1e-5 : 1e-7) * std::abs(f) + 1e-15) << k;
  }
}

TEST(Jkr, Landmarks) {
  const double w = 16e-3;
  // Zero force at a^3 = 9 pi w R^2 / (2 E*); pull-off -(3/2) pi w R at a^3 = 9 pi w R^2 / (8 E*).
  const double a0 = std::cbrt(9.0 * std::numbers::pi * w * kR * kR / (2.0 * kE));
  EXPECT_NEAR(jkr_force(a0, kR, kE, w), 0.0, 1e-12 * jkr_pulloff_force(kR, w));
  const double a_min = std::cbrt(9.0 * std::numbers::pi * w * kR * kR / (8.0 * kE));
  EXPECT_NEAR(jkr_force(a_min, kR, kE, w), -1.5 * std::numbers::pi * w * kR, 1e-12);
  // The force minimum over the branch is the pull-off force.
  double fmin = 0.0;
  const double a_c = jkr_critical_radius(kR, kE, w);
  for (int k = 0; k <= 20000; ++k) fmin = std::min(fmin, jkr_force(a_c * (1.0 + k * 1e-4), kR, kE, w));
  EXPECT_NEAR(fmin, -jkr_pulloff_force(kR, w), 1e-6 * jkr_pulloff_force(kR, w));
  // d delta / d a = 0 at a_c: the overlap is minimal there.
  const double dc = jkr_detach_overlap(kR, kE, w);
  EXPECT_LT(dc, 0.0);
  EXPECT_GT(jkr_overlap(a_c * 1.01, kR, kE, w), dc);
  EXPECT_GT(jkr_overlap(a_c * 0.99, kR, kE, w), dc);
  // The cube-root-free break test agrees with delta_c for any R*.
  const double k3 = jkr_detach_coefficient_cubed(kE, w);
  for (double r : {20e-6, 50e-6, 208e-6}) {
    const double d = jkr_detach_overlap(r, kE, w);
    EXPECT_TRUE(jkr_neck_broken(1.001 * d, r, k3));
    EXPECT_FALSE(jkr_neck_broken(0.999 * d, r, k3));
  }
  EXPECT_TRUE(jkr_neck_broken(-1e-12, kR, jkr_detach_coefficient_cubed(kE, 0.0)));
  // EDEM convention: w = 2 gamma.
  EXPECT_DOUBLE_EQ(work_of_adhesion(8e-3, AdhesionConvention::edem), 16e-3);
  EXPECT_DOUBLE_EQ(work_of_adhesion(8e-3, AdhesionConvention::work_of_adhesion), 8e-3);
}

TEST(Friction, CoulombCapOnHertzPart) {
  for (double w : {0.0, 16e-3}) {
    const PairParams p = params(w, 0.4);
    ContactHistory h;
    ContactMotion m = at_rest();
    m.v_i = Vec3(0.3, -0.2, 0.0);  // fast sliding
    double f_hertz = 0.0;
    for (int k = 0; k < 2000; ++k) {
      const ContactResult r = evaluate_contact(p, geometry(2e-7), m, 1e-8, h);
      f_hertz = jkr_hertz_part(h.sqrt_a > 0 ? h.sqrt_a * h.sqrt_a : std::sqrt(kR * 2e-7), kR, kE);
      EXPECT_LE(r.ft.norm(), 0.4 * f_hertz * (1.0 + 1e-12));
      if (k == 1999) {
        EXPECT_NEAR(r.ft.norm(), 0.4 * f_hertz, 1e-9 * f_hertz);
        // Opposes the sliding direction.
        EXPECT_LT(r.ft.dot(m.v_i), 0.0);
        EXPECT_NEAR(r.ft.normalized().dot(-m.v_i.normalized()), 1.0, 1e-9);
      }
    }
  }
}

TEST(Rolling, TorqueCappedAtMuRTimesNormalForce) {
  const double mu_r = 0.8;
  const PairParams p = params(16e-3, 0.65, mu_r);
  ContactHistory h;
  ContactMotion m = at_rest();
  m.w_i = Vec3(0.0, 2000.0, 0.0);
  for (int k = 0; k < 5000; ++k) {
    evaluate_contact(p, geometry(3e-7), m, 1e-8, h);
    const double fe = jkr_force(h.sqrt_a * h.sqrt_a, kR, kE, 16e-3);
    const double cap = mu_r * kR * std::abs(fe);
    // torque_i = lever-arm part (zero: no tangential force) + rolling moment
    EXPECT_LE(h.m_roll.norm(), cap * (1.0 + 1e-12));
    if (k == 4999) {
      EXPECT_NEAR(h.m_roll.norm(), cap, 1e-9 * cap);
      EXPECT_LT(h.m_roll.dot(m.w_i), 0.0);  // resists the rolling
      EXPECT_NEAR(h.m_roll.normalized().dot(-m.w_i.normalized()), 1.0, 1e-9);
    }
  }
}

TEST(Objectivity, RigidlyRotatedLoadedPairRotatesItsForces) {
  // A sheared, cohesive pair with rolling moment; then the whole pair turns as
  // a rigid body about an axis with components along and across the normal.
  const PairParams p = params(16e-3, 0.65, 0.8);
  const double ri = 100e-6, rj = 100e-6, overlap = 2e-7;
  const double d = ri + rj - overlap;
  Vec3 xi(0, 0, d), xj(0, 0, 0);
  ContactHistory h;
  ContactMotion m = at_rest();
  m.v_i = Vec3(1e-3, 5e-4, 0.0);
  m.w_i = Vec3(0.0, 20.0, 0.0);
  const double dt = 1e-8;
  const auto geo = [&](const Vec3& a, const Vec3& b) {
    const Vec3 dd = a - b;
    return ContactGeometry{dd.normalized(), ri + rj - dd.norm(), kR, 1.0 / kR, 1e-8, ri - 0.5 * overlap, rj - 0.5 * overlap, 1e-16};
  };
  ContactResult r0{};
  for (int k = 0; k < 50; ++k) r0 = evaluate_contact(p, geo(xi, xj), m, dt, h);
  ASSERT_GT(r0.ft.norm(), 0.0);
  ASSERT_GT(h.m_roll.norm(), 0.0);
  // Rigid rotation: omega = Omega for both, v = Omega x (x - c). The first step
  // with zero relative motion gives the reference.
  const Vec3 omega = Vec3(6000.0, -4000.0, 7000.0);  // |omega| dt ~ 1e-4 rad per step
  const Vec3 c = 0.5 * (xi + xj);
  const auto rigid = [&](const Vec3& a, const Vec3& b) {
    ContactMotion mm{omega.cross(a - c), omega, omega.cross(b - c), omega, omega.dot((a - b).normalized())};
    return mm;
  };
  const ContactResult ref = evaluate_contact(p, geo(xi, xj), rigid(xi, xj), dt, h);
  const Vec3 mroll_ref = h.m_roll;
  const int steps = 10000;
  const double angle = omega.norm() * dt;
  const Eigen::AngleAxisd step_rot(angle, omega.normalized());
  ContactResult r = ref;
  for (int k = 0; k < steps; ++k) {
    xi = c + step_rot * (xi - c);
    xj = c + step_rot * (xj - c);
    r = evaluate_contact(p, geo(xi, xj), rigid(xi, xj), dt, h);
  }
  const Eigen::Matrix3d q = Eigen::AngleAxisd(angle * steps, omega.normalized()).toRotationMatrix();
  const Vec3 expect_f = q * ref.force_i, expect_t = q * ref.torque_i, expect_m = q * mroll_ref;
  EXPECT_LT((r.force_i - expect_f).norm(), 2e-4 * ref.force_i.norm());
  EXPECT_LT((r.torque_i - expect_t).norm(), 2e-4 * ref.torque_i.norm());
  EXPECT_LT((h.m_roll - expect_m).norm(), 2e-4 * mroll_ref.norm());
  EXPECT_GT(angle * steps, 0.5);  // a real rotation, not a tiny one
}

}  // namespace test_contact_law
