// The batched contact law against the scalar one: every lane must give the same bits as
// evaluate_contact on the same contact, for JKR and Hertz pairs, with and without rolling,
// either friction and rolling cap, at rest, sliding and rolling past its cap, and on the
// lanes the batch hands to the scalar code (no warm start, a stale one left of the JKR
// turning point, a history too small for the shared division).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "sim/contact/contact_batch.hpp"
#include "sim/contact/contact_law.hpp"
#include "sim/contact/jkr.hpp"
#include "sim/contact/pair_table.hpp"

using namespace jam;

namespace test_contact_batch {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

PairParams random_params(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PairParams p;
  p.e_star = 1e6 + 1e8 * u(rng);
  p.g_star = p.e_star * (0.3 + 0.2 * u(rng));
  p.beta = damping_ratio_from_restitution(0.1 + 0.85 * u(rng));
  p.friction = u(rng) < 0.1 ? 0.0 : 0.1 + u(rng);
  p.rolling_friction = u(rng) < 0.3 ? 0.0 : 0.5 * u(rng);
  p.rolling_damping = 0.3 * u(rng);
  p.rolling_stiffness_factor = u(rng) < 0.5 ? 3.0 : 2.25;
  p.work_of_adhesion = u(rng) < 0.25 ? 0.0 : 0.05 * u(rng);
  p.net_friction_pairs = u(rng) < 0.5;
  p.hertz_rolling_limit = u(rng) < 0.3;
  // The "offset" caps (2 F_pull-off / R* = 3 pi w added to the net force).
  p.friction_offset = u(rng) < 0.3 ? 3.0 * std::numbers::pi * p.work_of_adhesion : 0.0;
  p.rolling_offset = !p.hertz_rolling_limit && u(rng) < 0.4 ? 3.0 * std::numbers::pi * p.work_of_adhesion : 0.0;
  finish_pair_params(p);
  return p;
}

Vec3 random_vec(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> g(0.0, scale);
  return Vec3(g(rng), g(rng), g(rng));
}

struct Case {
  PairParams pp;
  Vec3 d;  // x_i - x_j
  double ri, rj, inv_mi, inv_mj, inv_ri_roll, inv_rj_roll;
  Vec3 vi, wi, vj, wj;
  ContactHistory h;
};

Case random_case(std::mt19937_64& rng, int kind) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Case c;
  c.pp = random_params(rng);
  c.ri = 20e-6 + 120e-6 * u(rng);
  c.rj = 20e-6 + 120e-6 * u(rng);
  const double mi = 2600.0 * 4.18879 * c.ri * c.ri * c.ri, mj = 2600.0 * 4.18879 * c.rj * c.rj * c.rj;
  c.inv_mi = 1.0 / mi;
  c.inv_mj = 1.0 / mj;
  c.inv_ri_roll = 1.0 / (1.4 * mi * c.ri * c.ri);
  c.inv_rj_roll = 1.0 / (1.4 * mj * c.rj * c.rj);
  // Overlaps from a stretched neck to 5 % of the smaller radius.
  const double overlap = (u(rng) - 0.05) * 0.05 * std::min(c.ri, c.rj);
  const Vec3 dir = random_vec(rng, 1.0).normalized();
  c.d = dir * (c.ri + c.rj - overlap);
  const double v = kind == 1 ? 1.0 : 0.01;  // kind 1: fast sliding and rolling
  c.vi = random_vec(rng, v);
  c.vj = random_vec(rng, v);
  c.wi = random_vec(rng, v / c.ri);
  c.wj = random_vec(rng, v / c.rj);
  const double r_eff = c.ri * c.rj / (c.ri + c.rj);
  const double a = std::sqrt(r_eff * std::max(overlap, 1e-9));
  c.h.xi = random_vec(rng, kind == 2 ? 1e-160 : 1e-7);  // kind 2: the shared division underflows
  c.h.m_roll = random_vec(rng, kind == 2 ? 1e-160 : 1e-10);
  if (u(rng) < 0.1) c.h.xi = c.h.m_roll = Vec3::Zero();
  if (u(rng) < 0.05) c.h.xi = Vec3::Zero();
  // The warm start: last step's root nearby, none, or a stale one left of the turning point.
  const double w = u(rng);
  c.h.sqrt_a = w < 0.1 ? 0.0 : w < 0.15 ? 1e-6 * std::sqrt(a) : std::sqrt(a) * (1.0 + 0.01 * (u(rng) - 0.5));
  return c;
}


TEST(ContactBatch, EveryLaneHasTheBitsOfTheScalarLaw) {
  std::mt19937_64 rng(20261217);
  constexpr double dt = 3e-7;
  std::size_t lanes = 0, newton_fallbacks = 0, carry_fallbacks = 0, sliding = 0, broken = 0;
  for (int round = 0; round < 300; ++round) {
    const int kind = round % 3;
    std::vector<Case> cases;
    ContactBatch b;
    for (std::size_t l = 0; l < ContactBatch::kLanes - static_cast<std::size_t>(round % 7); ++l) {
      cases.push_back(random_case(rng, kind));
      const Case& c = cases.back();
      b.dx[l] = c.d.x(), b.dy[l] = c.d.y(), b.dz[l] = c.d.z(), b.d2[l] = c.d.squaredNorm();
      b.rsum[l] = c.ri + c.rj, b.ri[l] = c.ri, b.rj[l] = c.rj;
      b.sr[l] = 1.0 / c.ri + 1.0 / c.rj;
      b.sm[l] = c.inv_mi + c.inv_mj;
      b.si_r[l] = c.inv_ri_roll + c.inv_rj_roll;
      b.set_motion(l, c.vi, c.wi, c.vj, c.wj);
      b.set_history(l, c.h);
      b.set_params(l, c.pp, c.pp.net_friction_pairs);
    }
    b.size = cases.size();
    contact_batch_geometry(b);
    contact_batch_law(b, dt);
    for (std::size_t l = 0; l < b.size; ++l) {
      const Case& c = cases[l];
      // The scalar path, as the force loop had it before the batches.
      const double dist = std::sqrt(b.d2[l]);
      const double overlap = b.rsum[l] - dist;
      const double sr = b.sr[l], sm = b.sm[l], si_r = b.si_r[l];
      const double q = 1.0 / (sr * sm * si_r * dist);
      ContactGeometry g;
      g.n = c.d * (sr * sm * si_r * q);
      g.overlap = overlap;
      g.r_eff = sm * si_r * dist * q;
      g.inv_r_eff = sr;
      g.m_eff = sr * si_r * dist * q;
      g.arm_i = c.ri - 0.5 * overlap;
      g.arm_j = c.rj - 0.5 * overlap;
      g.inertia_r = sr * sm * dist * q;
      ASSERT_TRUE(same_bits(g.n, b.normal(l))) << "lane " << l;
      ASSERT_TRUE(same_bits(g.r_eff, b.r_eff[l]) && same_bits(g.m_eff, b.m_eff[l]) &&
                  same_bits(g.inertia_r, b.inertia_r[l]) && same_bits(g.overlap, b.overlap[l]));
      if (overlap < 0.0 && jkr_neck_broken(overlap, g.r_eff, c.pp.detach_k3)) {
        ++broken;  // the force loop drops such a lane before the law
        continue;
      }
      ContactHistory h = c.h;
      const ContactMotion m{c.vi, c.wi, c.vj, c.wj, 0.5 * (c.wi + c.wj).dot(g.n)};
      const ContactResult r = evaluate_contact(c.pp, g, m, dt, h, c.pp.net_friction_pairs);
      const ContactHistory hb = b.history(l);
      ASSERT_TRUE(same_bits(r.force_i, b.force_i(l))) << "round " << round << " lane " << l << ": "
                                                      << r.force_i.transpose() << " vs " << b.force_i(l).transpose();
      ASSERT_TRUE(same_bits(r.torque_i, b.torque_i(l))) << "round " << round << " lane " << l;
      ASSERT_TRUE(same_bits(r.torque_j, b.torque_j(l))) << "round " << round << " lane " << l;
      ASSERT_TRUE(same_bits(h.xi, hb.xi) && same_bits(h.m_roll, hb.m_roll) && same_bits(h.sqrt_a, hb.sqrt_a))
          << "round " << round << " lane " << l;
      ++lanes;
      newton_fallbacks += b.newton_scalar[l] != 0;
      carry_fallbacks += b.carry_scalar[l] != 0;
      if (c.pp.work_of_adhesion > 0.0 && !r.ft.isZero(0.0)) {
        // A sliding contact's spring holds exactly the Coulomb force.
        const double s_t = 8.0 * c.pp.g_star * (hb.sqrt_a * hb.sqrt_a);
        sliding += same_bits(hb.xi, Vec3(-r.ft / s_t));
      }
    }
  }
  std::printf("lanes %zu, broken %zu, newton fallbacks %zu, carry fallbacks %zu, sliding %zu\n", lanes, broken, newton_fallbacks, carry_fallbacks, sliding);
  // The cases reach every path.
  EXPECT_GT(lanes, 15000u);
  EXPECT_GT(broken, 10u);
  EXPECT_GT(newton_fallbacks, 500u);
  EXPECT_GT(carry_fallbacks, 500u);
  EXPECT_GT(sliding, 1000u);
}

// Wall lanes (planes, blocks and rough-base caps): a partner of infinite mass that does not
// spin, the geometry set by the caller; the same bits as evaluate_contact.
TEST(ContactBatch, WallLanesHaveTheBitsOfTheScalarLaw) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr double dt = 3e-7;
  std::size_t lanes = 0;
  for (int round = 0; round < 100; ++round) {
    ContactBatch b;
    std::vector<Case> cases;
    std::vector<ContactGeometry> geo;
    std::vector<Vec3> wall_v;
    for (std::size_t l = 0; l < ContactBatch::kLanes; ++l) {
      cases.push_back(random_case(rng, round % 3));
      const Case& c = cases.back();
      const bool cap = u(rng) < 0.5;
      const double cap_r = 250e-6;
      ContactGeometry g;
      g.n = random_vec(rng, 1.0).normalized();
      g.overlap = (u(rng) - 0.02) * 0.05 * c.ri;
      g.r_eff = cap ? c.ri * cap_r / (c.ri + cap_r) : c.ri;
      g.inv_r_eff = 1.0 / g.r_eff;
      g.m_eff = 1.0 / c.inv_mi;
      g.arm_j = cap ? cap_r - 0.5 * g.overlap : 0.0;
      g.arm_i = g.arm_j > 0.0 ? c.ri - 0.5 * g.overlap : c.ri - g.overlap;
      g.inertia_r = 1.0 / c.inv_ri_roll;
      geo.push_back(g);
      wall_v.push_back(u(rng) < 0.5 ? Vec3(0.05, 0.0, 0.0) : Vec3::Zero());
      b.nx[l] = g.n.x(), b.ny[l] = g.n.y(), b.nz[l] = g.n.z();
      b.overlap[l] = g.overlap, b.r_eff[l] = g.r_eff, b.sr[l] = g.inv_r_eff, b.m_eff[l] = g.m_eff;
      b.arm_i[l] = g.arm_i, b.arm_j[l] = g.arm_j, b.inertia_r[l] = g.inertia_r;
      b.set_motion(l, c.vi, c.wi, wall_v.back(), Vec3::Zero(), false);
      b.set_history(l, c.h);
      b.set_params(l, c.pp, c.pp.net_friction_walls);
    }
    b.size = cases.size();
    contact_batch_law(b, dt);
    for (std::size_t l = 0; l < b.size; ++l) {
      const Case& c = cases[l];
      if (geo[l].overlap < 0.0 && jkr_neck_broken(geo[l].overlap, geo[l].r_eff, c.pp.detach_k3)) continue;
      ContactHistory h = c.h;
      const ContactMotion m{c.vi, c.wi, wall_v[l], Vec3::Zero(), 0.0};
      const ContactResult r = evaluate_contact(c.pp, geo[l], m, dt, h, c.pp.net_friction_walls);
      ASSERT_TRUE(same_bits(r.force_i, b.force_i(l))) << "round " << round << " lane " << l;
      ASSERT_TRUE(same_bits(r.torque_i, b.torque_i(l))) << "round " << round << " lane " << l;
      const ContactHistory hb = b.history(l);
      ASSERT_TRUE(same_bits(h.xi, hb.xi) && same_bits(h.m_roll, hb.m_roll) && same_bits(h.sqrt_a, hb.sqrt_a));
      ++lanes;
    }
  }
  EXPECT_GT(lanes, 5000u);
}

}  // namespace test_contact_batch
