#pragma once
// The contact law of contact_law.hpp, for particle pairs and for particles on walls
// (frame_turns), evaluated over a batch of contacts held as structure-of-arrays, one lane
// per contact. The scalar law is one long chain of
// square roots and divisions per contact (the JKR contact radius, the damping, the history
// rotation, the caps); over a batch the compiler turns each stage into a short loop whose
// lanes are independent, vectorized where the target allows, so those latencies overlap.
//
// Every lane does exactly the operations of evaluate_contact, in the same order, with
// branches turned into selects: the results are bit-identical to the scalar law
// (tests/sim/contact/test_contact_batch.cpp checks it, lane by lane). The rare lanes a select
// cannot serve exactly (a JKR Newton iteration that must restart, a history too small for
// the shared division) are finished by the scalar code.
#include <cstddef>
#include <cstdint>

#include "sim/contact/contact_law.hpp"
#include "sim/contact/pair_table.hpp"

namespace jam {

struct alignas(64) ContactBatch {
  static constexpr std::size_t kLanes = 64;
  std::size_t size = 0;

  // Input: the pair's separation d = x_i - x_j, |d|^2, r_i + r_j, r_i, r_j and the sums
  // of reciprocals 1/r, 1/m and 1/(I + m r^2) (filled by the caller).
  alignas(64) double dx[kLanes], dy[kLanes], dz[kLanes], d2[kLanes];
  alignas(64) double rsum[kLanes], ri[kLanes], rj[kLanes];
  alignas(64) double sr[kLanes], sm[kLanes], si_r[kLanes];

  // Geometry (contact_batch_geometry): what ContactGeometry holds.
  alignas(64) double nx[kLanes], ny[kLanes], nz[kLanes];
  alignas(64) double overlap[kLanes], r_eff[kLanes], m_eff[kLanes], inertia_r[kLanes];
  alignas(64) double arm_i[kLanes], arm_j[kLanes];

  // Input for the law (filled by the caller, see set_motion, set_history, set_params).
  alignas(64) double vix[kLanes], viy[kLanes], viz[kLanes], wix[kLanes], wiy[kLanes], wiz[kLanes];
  alignas(64) double vjx[kLanes], vjy[kLanes], vjz[kLanes], wjx[kLanes], wjy[kLanes], wjz[kLanes];
  // History, updated in place.
  alignas(64) double xix[kLanes], xiy[kLanes], xiz[kLanes], mrx[kLanes], mry[kLanes], mrz[kLanes];
  alignas(64) double sqrt_a[kLanes];
  // The pair's constants.
  alignas(64) double e_star[kLanes], g_star[kLanes], damping[kLanes], friction[kLanes];
  alignas(64) double rolling_friction[kLanes], rolling_damping[kLanes], rolling_stiffness_factor[kLanes], tangential_damping_scale[kLanes];
  alignas(64) double jkr_c[kLanes], jkr_pull[kLanes], friction_offset[kLanes], rolling_offset[kLanes];
  alignas(64) std::int64_t jkr[kLanes], cap_on_net[kLanes], rolling[kLanes], hertz_rolling[kLanes];

  // Output: forces on i, torques on i and on the partner.
  alignas(64) double fx[kLanes], fy[kLanes], fz[kLanes];
  alignas(64) double tix[kLanes], tiy[kLanes], tiz[kLanes], tjx[kLanes], tjy[kLanes], tjz[kLanes];

  // Scratch between the stages of the law.
  alignas(64) double x_root[kLanes], a[kLanes], f_hertz[kLanes], f_elastic[kLanes];
  alignas(64) double vtx[kLanes], vty[kLanes], vtz[kLanes], damp_n[kLanes], fn[kLanes];
  alignas(64) std::int64_t newton_done[kLanes], newton_scalar[kLanes], carry_scalar[kLanes];
  alignas(64) double xi0x[kLanes], xi0y[kLanes], xi0z[kLanes], mr0x[kLanes], mr0y[kLanes], mr0z[kLanes];

  // Which constants each lane holds: a lane that gets the same pair type as in the last
  // batch (every lane, in a bed of one material) keeps them instead of copying 14 values.
  // Each lane array is named for the PairParams field it holds (damping: 2 sqrt(5/6) beta).
  const PairParams* lane_params[kLanes] = {};
  alignas(64) std::int64_t lane_net_cap[kLanes] = {};

  void set_params(std::size_t l, const PairParams& p, bool net_cap) {
    if (lane_params[l] == &p && lane_net_cap[l] == net_cap) return;
    lane_params[l] = &p;
    lane_net_cap[l] = net_cap;
    e_star[l] = p.e_star;
    g_star[l] = p.g_star;
    damping[l] = kTwoSqrtFiveSixths * p.beta;  // grouped as evaluate_contact groups it
    friction[l] = p.friction;
    rolling_friction[l] = p.rolling_friction;
    rolling_damping[l] = p.rolling_damping;
    rolling_stiffness_factor[l] = p.rolling_stiffness_factor;
    tangential_damping_scale[l] = p.tangential_damping_scale;
    jkr_c[l] = p.jkr_c;
    jkr_pull[l] = p.jkr_pull;
    jkr[l] = p.work_of_adhesion > 0.0;
    cap_on_net[l] = net_cap;
    rolling[l] = p.rolling_friction > 0.0;
    hertz_rolling[l] = p.hertz_rolling_limit;
    friction_offset[l] = p.friction_offset;
    rolling_offset[l] = p.rolling_offset;
  }
  // 1: a pair (the contact frame turns with the pair's mean spin about n); 0: a wall.
  alignas(64) std::int64_t frame_turns[kLanes];

  void set_motion(std::size_t l, const Vec3& v_i, const Vec3& w_i, const Vec3& v_j, const Vec3& w_j,
                  bool pair = true) {
    frame_turns[l] = pair;
    vix[l] = v_i.x(), viy[l] = v_i.y(), viz[l] = v_i.z();
    wix[l] = w_i.x(), wiy[l] = w_i.y(), wiz[l] = w_i.z();
    vjx[l] = v_j.x(), vjy[l] = v_j.y(), vjz[l] = v_j.z();
    wjx[l] = w_j.x(), wjy[l] = w_j.y(), wjz[l] = w_j.z();
  }
  void set_history(std::size_t l, const ContactHistory& h) {
    xix[l] = h.xi.x(), xiy[l] = h.xi.y(), xiz[l] = h.xi.z();
    mrx[l] = h.m_roll.x(), mry[l] = h.m_roll.y(), mrz[l] = h.m_roll.z();
    sqrt_a[l] = h.sqrt_a;
  }
  ContactHistory history(std::size_t l) const {
    ContactHistory h;
    h.xi = Vec3(xix[l], xiy[l], xiz[l]);
    h.m_roll = Vec3(mrx[l], mry[l], mrz[l]);
    h.sqrt_a = sqrt_a[l];
    return h;
  }
  Vec3 force_i(std::size_t l) const { return Vec3(fx[l], fy[l], fz[l]); }
  Vec3 torque_i(std::size_t l) const { return Vec3(tix[l], tiy[l], tiz[l]); }
  Vec3 torque_j(std::size_t l) const { return Vec3(tjx[l], tjy[l], tjz[l]); }
  Vec3 normal(std::size_t l) const { return Vec3(nx[l], ny[l], nz[l]); }
};

// From the inputs d, d2, rsum, r_i, r_j, sr, sm, si_r: the unit normal, the overlap and
// the reduced quantities of ContactGeometry, in the operations the scalar law's callers use
// (tests/sim/contact). Wall lanes set the geometry themselves: nx ... arm_j and sr = 1 / R*.
void contact_batch_geometry(ContactBatch& b);

// The law of evaluate_contact for every lane (motion, history and constants set): fills
// the forces and torques and updates the history.
void contact_batch_law(ContactBatch& b, double dt);

}  // namespace jam
