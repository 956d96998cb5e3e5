#pragma once
// The full contact law for one contact, shared by particle-particle and
// particle-wall contacts (a wall is a partner of infinite mass and, for planes
// and blocks, infinite radius):
//   normal      JKR (jkr.hpp) + Hertz-Mindlin viscous damping
//               F_n^d = 2 sqrt(5/6) beta sqrt(S_n m*) v_n,  S_n = 2 E* a
//   tangential  Mindlin no-slip spring with history, S_t = 8 G* a,
//               F_t = -S_t xi + 2 sqrt(5/6) beta sqrt(S_t m*) v_t,
//               Coulomb limit mu * max(F_JKR, 0) or mu * F_Hertz (contact.friction_limit)
//   rolling     EPSD2 / Ai et al. (2011) type C (paper Eqs. 2-6):
//               M^k += -k_r omega_r dt, |M^k| <= mu_r R_r |F_n|, k_r = f k_n mu_r^2 R_r^2,
//               M^d = -2 eta sqrt(I_r k_r) omega_r only while |M^k| is below its cap.
// With a = sqrt(R* delta) (w = 0) S_n and S_t are exactly EDEM's Hertz-Mindlin
// stiffnesses 2E* sqrt(R* delta) and 8G* sqrt(R* delta); with JKR the contact
// radius replaces sqrt(R* delta), which keeps them real for negative overlaps.
// Sign conventions: n points from the partner to particle i; forces are on i.
#include <cmath>

#include "sim/contact/jkr.hpp"
#include "sim/contact/pair_table.hpp"
#include "sim/geometry/vec.hpp"

namespace jam {

// Per-contact memory, carried from step to step while the contact lasts.
struct ContactHistory {
  Vec3 xi = Vec3::Zero();      // tangential spring elongation [m]
  Vec3 m_roll = Vec3::Zero();  // rolling spring moment on i [N m]
  double sqrt_a = 0.0;         // square root of the last step's contact radius [m^1/2] (JKR warm start)
};

struct ContactGeometry {
  Vec3 n;              // unit normal, partner -> i
  double overlap;      // delta [m] (negative while a JKR neck is stretched)
  double r_eff;        // R* [m]
  double inv_r_eff;    // 1 / R* [m-1]
  double m_eff;        // m* [kg]
  double arm_i;        // centre of i to the contact point [m]
  double arm_j;        // centre of the partner to the contact point [m] (0 for flat walls)
  double inertia_r;    // I_r [kg m2], rolling vibration mode about the contact point
};

struct ContactMotion {
  Vec3 v_i, w_i;  // particle i
  Vec3 v_j, w_j;  // partner (wall: its velocity, zero spin)
  double spin_n;  // rate at which the contact frame turns about n [rad s-1]
};

struct ContactResult {
  Vec3 force_i;      // total force on i [N]
  Vec3 torque_i;     // [N m]
  Vec3 torque_j;     // torque on the partner about its centre [N m]
  double fn;         // signed normal force incl. damping [N] (> 0 repulsive)
  Vec3 ft;           // tangential force on i [N]
};

// Rotate the history vectors that live in the tangent plane into the current
// plane: drop the component along the new normal, keep the length (tilt), and
// turn them with the frame about n (spin). Rigid rotations of a loaded pair then
// rotate its forces with it (objectivity). Both vectors are rescaled with one
// shared division while that is exact (see below).
inline void carry_into_plane(Vec3& h1, Vec3& h2, const Vec3& n, double spin_angle) {
  double l1 = h1.squaredNorm(), l2 = h2.squaredNorm();
  if (l1 == 0.0 && l2 == 0.0) return;
  h1 -= n.dot(h1) * n;
  h1 += spin_angle * n.cross(h1);
  h2 -= n.dot(h2) * n;
  h2 += spin_angle * n.cross(h2);
  // A vector that was all along the new normal has no tangential part left.
  double m1 = h1.squaredNorm(), m2 = h2.squaredNorm();
  if (m1 == 0.0) m1 = l1 = 1.0;
  if (m2 == 0.0) m2 = l2 = 1.0;
  // The shared division needs m1 m2 to be a normal number. A contact whose load
  // has gone (a sphere resting alone on a flat wall) lets both springs decay
  // exponentially, to |xi| ~ 1e-76 m and |M| ~ 1e-79 N m after some 10^4 steps:
  // their product of squares then underflows, 1 / (m1 m2) is inf and the
  // history becomes inf and NaN. Each ratio l/m stays near 1 at any scale, so
  // such a pair (or, in principle, one that overflows) takes two divisions.
  const double m12 = m1 * m2;
  if (std::isnormal(m12)) {
    const double q = 1.0 / m12;
    h1 *= std::sqrt(l1 * m2 * q);
    h2 *= std::sqrt(l2 * m1 * q);
  } else {
    h1 *= std::sqrt(l1 / m1);
    h2 *= std::sqrt(l2 / m2);
  }
}

// Hertz-Mindlin's damping factor: F_damp = -2 sqrt(5/6) beta sqrt(S m*) v (EDEM's form).
inline constexpr double kTwoSqrtFiveSixths = 1.8257418583505538;

// The scalar law, one contact at a time: the reference the batched law (contact_batch)
// reproduces bit for bit (tests/sim/contact/test_contact_batch.cpp), and the physics tests'
// own call.
[[gnu::always_inline]] inline ContactResult evaluate_contact(const PairParams& p, const ContactGeometry& g, const ContactMotion& m,
                                      double dt, ContactHistory& h, bool cap_on_net = false) {
  const Vec3& n = g.n;
  double a, f_hertz, f_elastic;
  if (p.work_of_adhesion > 0.0) {
    const double x = jkr_sqrt_contact_radius(g.overlap, g.r_eff, g.inv_r_eff, p.jkr_c, h.sqrt_a);
    h.sqrt_a = x;
    a = x * x;
    const double a3_2 = a * x;
    f_hertz = (4.0 / 3.0) * p.e_star * a3_2 * a3_2 * g.inv_r_eff;
    f_elastic = f_hertz - p.jkr_pull * a3_2;  // sqrt(8 pi w E* a^3)
  } else {
    a = std::sqrt(g.r_eff * g.overlap);
    f_hertz = (4.0 / 3.0) * p.e_star * a * a * a * g.inv_r_eff;
    f_elastic = f_hertz;
  }

  // Relative velocity of i's surface against the partner's at the contact point.
  const Vec3 v_rel = (m.v_i - g.arm_i * m.w_i.cross(n)) - (m.v_j + g.arm_j * m.w_j.cross(n));
  const double vn = v_rel.dot(n);
  const Vec3 vt = v_rel - vn * n;

  const double s_n = 2.0 * p.e_star * a;
  const double damp_n = kTwoSqrtFiveSixths * p.beta * std::sqrt(s_n * g.m_eff);
  const double fn = f_elastic + damp_n * vn;

  // Tangential: spring with history, viscous part, Coulomb cap.
  // S_t / S_n = 4 G* / E*, so the damping coefficient needs no second square root.
  const double s_t = 8.0 * p.g_star * a;
  const double spin_angle = m.spin_n * dt;
  carry_into_plane(h.xi, h.m_roll, n, spin_angle);
  h.xi += vt * dt;
  Vec3 ft = -s_t * h.xi + (damp_n * p.tangential_damping_scale) * vt;
  // On the net force only the load beyond the adhesion resists sliding (the
  // scene default); on the Hertz term a contact held by adhesion resists shear as
  // if pressed by it, up to 4 mu pull-off forces at rest (contact.friction_limit).
  const double ft_cap =
      p.friction * std::max(cap_on_net ? f_elastic + p.friction_offset * g.r_eff : f_hertz, 0.0);
  const double ft2 = ft.squaredNorm();
  if (ft2 > ft_cap * ft_cap) {
    ft *= ft_cap / std::sqrt(ft2);
    // Sliding: the spring holds exactly the Coulomb force, so un-loading starts from it.
    h.xi = s_t > 0.0 ? Vec3(-ft / s_t) : Vec3::Zero();
  }

  ContactResult out;
  out.fn = fn;
  out.ft = ft;
  out.force_i = fn * n + ft;
  const Vec3 n_x_ft = n.cross(ft);
  out.torque_i = -g.arm_i * n_x_ft;
  out.torque_j = -g.arm_j * n_x_ft;

  if (p.rolling_friction > 0.0) {
    Vec3 w_r = m.w_i - m.w_j;
    w_r -= w_r.dot(n) * n;  // rolling only; twisting is left free
    const double k_r = p.rolling_stiffness_factor * s_n * p.rolling_friction * p.rolling_friction * g.r_eff * g.r_eff;
    h.m_roll -= k_r * dt * w_r;
    const double m_cap = p.rolling_friction * g.r_eff *
                         (p.hertz_rolling_limit ? f_hertz : std::abs(f_elastic + p.rolling_offset * g.r_eff));
    const double m2 = h.m_roll.squaredNorm();
    Vec3 m_total;
    if (m2 > m_cap * m_cap) {
      h.m_roll *= m_cap / std::sqrt(m2);
      m_total = h.m_roll;
    } else {
      m_total = h.m_roll - 2.0 * p.rolling_damping * std::sqrt(g.inertia_r * k_r) * w_r;
    }
    out.torque_i += m_total;
    out.torque_j -= m_total;
  }
  return out;
}

}  // namespace jam
