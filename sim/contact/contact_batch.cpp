#include "sim/contact/contact_batch.hpp"

#include <cfloat>
#include <cmath>

#include "sim/contact/jkr.hpp"

// The stages are built for the baseline target and, where the CPU has it, for AVX2 (the
// loader picks one). Both give the same bits: no FMA contraction (-ffp-contract=off) and
// only correctly rounded operations.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define JAM_BATCH_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define JAM_BATCH_CLONES
#endif

namespace jam {

namespace {

using L = std::size_t;

// A lane whose warm start is missing or lies left of the turning point takes the scalar
// Newton of jkr.hpp from its start; the others iterate here in step, each stopping at the
// same test as the scalar loop.
JAM_BATCH_CLONES void newton_stage(ContactBatch& b) {
  const L n = b.size;
#pragma omp simd
  for (L l = 0; l < n; ++l) {
    const bool warm = b.sqrt_a[l] > 0.0;
    b.x_root[l] = warm ? b.sqrt_a[l] : 1.0;
    const bool jkr = b.jkr[l] != 0;
    b.newton_scalar[l] = jkr & !warm;
    b.newton_done[l] = !jkr | !warm;
  }
  for (int it = 0; it < kJkrNewtonIterations; ++it) {
    std::int64_t open = 0;
#pragma omp simd reduction(+ : open)
    for (L l = 0; l < n; ++l) {
      const double x = b.x_root[l];
      const double x2 = x * x;
      const double fx = x2 * x2 * b.sr[l] - b.jkr_c[l] * x - b.overlap[l];
      const double fp = 4.0 * x2 * x * b.sr[l] - b.jkr_c[l];
      const bool left = fp <= 0.0;
      const double dx = fx / fp;
      const double next = x - dx;
      const bool done = b.newton_done[l] != 0;
      b.newton_scalar[l] = (b.newton_scalar[l] != 0) | (!done & left);
      b.x_root[l] = done | left ? x : next;
      const bool now_done = done | left | (std::abs(dx) <= kJkrNewtonTolerance * next);
      b.newton_done[l] = now_done;
      open += !now_done;
    }
    if (open == 0) break;
  }
  for (L l = 0; l < n; ++l) {
    if (b.newton_scalar[l])
      b.x_root[l] = jkr_sqrt_contact_radius(b.overlap[l], b.r_eff[l], b.sr[l], b.jkr_c[l], b.sqrt_a[l]);
  }
}

// Normal force, relative velocity, damping, and the histories carried into the new plane.
JAM_BATCH_CLONES void normal_and_carry_stage(ContactBatch& b, double dt) {
  const L n = b.size;
#pragma omp simd
  for (L l = 0; l < n; ++l) {
    const double nx = b.nx[l], ny = b.ny[l], nz = b.nz[l];
    // JKR from the contact radius, else Hertz.
    const double x = b.x_root[l];
    const double a_jkr = x * x;
    const double a3_2 = a_jkr * x;
    const double fh_jkr = (4.0 / 3.0) * b.e_star[l] * a3_2 * a3_2 * b.sr[l];
    const double a_hz = std::sqrt(b.r_eff[l] * b.overlap[l]);
    const double fh_hz = (4.0 / 3.0) * b.e_star[l] * a_hz * a_hz * a_hz * b.sr[l];
    const bool jkr = b.jkr[l] != 0;
    const double a = jkr ? a_jkr : a_hz;
    b.a[l] = a;
    b.f_hertz[l] = jkr ? fh_jkr : fh_hz;
    const double fe_jkr = fh_jkr - b.jkr_pull[l] * a3_2;
    b.f_elastic[l] = jkr ? fe_jkr : fh_hz;
    b.sqrt_a[l] = jkr ? x : b.sqrt_a[l];

    // v_rel = (v_i - arm_i w_i x n) - (v_j + arm_j w_j x n)
    const double ai = b.arm_i[l], aj = b.arm_j[l];
    const double cix = b.wiy[l] * nz - b.wiz[l] * ny, ciy = b.wiz[l] * nx - b.wix[l] * nz,
                 ciz = b.wix[l] * ny - b.wiy[l] * nx;
    const double cjx = b.wjy[l] * nz - b.wjz[l] * ny, cjy = b.wjz[l] * nx - b.wjx[l] * nz,
                 cjz = b.wjx[l] * ny - b.wjy[l] * nx;
    const double vx = (b.vix[l] - ai * cix) - (b.vjx[l] + aj * cjx);
    const double vy = (b.viy[l] - ai * ciy) - (b.vjy[l] + aj * cjy);
    const double vz = (b.viz[l] - ai * ciz) - (b.vjz[l] + aj * cjz);
    const double vn = vx * nx + vy * ny + vz * nz;
    b.vtx[l] = vx - vn * nx;
    b.vty[l] = vy - vn * ny;
    b.vtz[l] = vz - vn * nz;

    const double s_n = 2.0 * b.e_star[l] * a;
    const double damp_n = b.damping[l] * std::sqrt(s_n * b.m_eff[l]);
    b.damp_n[l] = damp_n;
    b.fn[l] = b.f_elastic[l] + damp_n * vn;

    // carry_into_plane(xi, m_roll, n, spin dt)
    // A pair's contact frame turns with the mean spin of the two about n; a wall's does not turn.
    const double mean_spin =
        0.5 * ((b.wix[l] + b.wjx[l]) * nx + (b.wiy[l] + b.wjy[l]) * ny + (b.wiz[l] + b.wjz[l]) * nz);
    const double spin_n = b.frame_turns[l] ? mean_spin : 0.0;
    const double angle = spin_n * dt;
    double h1x = b.xix[l], h1y = b.xiy[l], h1z = b.xiz[l];
    double h2x = b.mrx[l], h2y = b.mry[l], h2z = b.mrz[l];
    b.xi0x[l] = h1x, b.xi0y[l] = h1y, b.xi0z[l] = h1z;
    b.mr0x[l] = h2x, b.mr0y[l] = h2y, b.mr0z[l] = h2z;
    double l1 = h1x * h1x + h1y * h1y + h1z * h1z;
    double l2 = h2x * h2x + h2y * h2y + h2z * h2z;
    const bool none = (l1 == 0.0) & (l2 == 0.0);
    const double t1 = nx * h1x + ny * h1y + nz * h1z;
    h1x = h1x - t1 * nx, h1y = h1y - t1 * ny, h1z = h1z - t1 * nz;
    const double c1x = ny * h1z - nz * h1y, c1y = nz * h1x - nx * h1z, c1z = nx * h1y - ny * h1x;
    h1x = h1x + angle * c1x, h1y = h1y + angle * c1y, h1z = h1z + angle * c1z;
    const double t2 = nx * h2x + ny * h2y + nz * h2z;
    h2x = h2x - t2 * nx, h2y = h2y - t2 * ny, h2z = h2z - t2 * nz;
    const double c2x = ny * h2z - nz * h2y, c2y = nz * h2x - nx * h2z, c2z = nx * h2y - ny * h2x;
    h2x = h2x + angle * c2x, h2y = h2y + angle * c2y, h2z = h2z + angle * c2z;
    double m1 = h1x * h1x + h1y * h1y + h1z * h1z;
    double m2 = h2x * h2x + h2y * h2y + h2z * h2z;
    l1 = m1 == 0.0 ? 1.0 : l1;
    m1 = m1 == 0.0 ? 1.0 : m1;
    l2 = m2 == 0.0 ? 1.0 : l2;
    m2 = m2 == 0.0 ? 1.0 : m2;
    const double m12 = m1 * m2;
    const bool normal = (m12 >= DBL_MIN) & (m12 <= DBL_MAX);  // std::isnormal for m12 >= 0 or NaN
    const double q = 1.0 / m12;
    const double s1 = std::sqrt(l1 * m2 * q), s2 = std::sqrt(l2 * m1 * q);
    b.carry_scalar[l] = !none & !normal;
    const double k1x = h1x * s1, k1y = h1y * s1, k1z = h1z * s1;
    const double k2x = h2x * s2, k2y = h2y * s2, k2z = h2z * s2;
    b.xix[l] = none ? b.xix[l] : k1x;
    b.xiy[l] = none ? b.xiy[l] : k1y;
    b.xiz[l] = none ? b.xiz[l] : k1z;
    b.mrx[l] = none ? b.mrx[l] : k2x;
    b.mry[l] = none ? b.mry[l] : k2y;
    b.mrz[l] = none ? b.mrz[l] : k2z;
  }
  for (L l = 0; l < n; ++l) {
    if (!b.carry_scalar[l]) continue;
    Vec3 h1(b.xi0x[l], b.xi0y[l], b.xi0z[l]), h2(b.mr0x[l], b.mr0y[l], b.mr0z[l]);
    const double spin_n =
        b.frame_turns[l]
            ? 0.5 * (Vec3(b.wix[l], b.wiy[l], b.wiz[l]) + Vec3(b.wjx[l], b.wjy[l], b.wjz[l])).dot(b.normal(l))
            : 0.0;
    carry_into_plane(h1, h2, b.normal(l), spin_n * dt);
    b.xix[l] = h1.x(), b.xiy[l] = h1.y(), b.xiz[l] = h1.z();
    b.mrx[l] = h2.x(), b.mry[l] = h2.y(), b.mrz[l] = h2.z();
  }
}

// Tangential spring and Coulomb cap, torques, rolling resistance.
JAM_BATCH_CLONES void tangential_and_rolling_stage(ContactBatch& b, double dt) {
  const L n = b.size;
#pragma omp simd
  for (L l = 0; l < n; ++l) {
    const double nx = b.nx[l], ny = b.ny[l], nz = b.nz[l];
    const double a = b.a[l];
    const double s_t = 8.0 * b.g_star[l] * a;
    const double xix = b.xix[l] + b.vtx[l] * dt, xiy = b.xiy[l] + b.vty[l] * dt, xiz = b.xiz[l] + b.vtz[l] * dt;
    const double dt_scale = b.damp_n[l] * b.tangential_damping_scale[l];
    double ftx = -s_t * xix + dt_scale * b.vtx[l];
    double fty = -s_t * xiy + dt_scale * b.vty[l];
    double ftz = -s_t * xiz + dt_scale * b.vtz[l];
    const double f_el = b.f_elastic[l], f_hz = b.f_hertz[l];
    const double load = b.cap_on_net[l] ? f_el + b.friction_offset[l] * b.r_eff[l] : f_hz;
    const double ft_cap = b.friction[l] * (load < 0.0 ? 0.0 : load);
    const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
    const bool slide = ft2 > ft_cap * ft_cap;
    const double scale = ft_cap / std::sqrt(ft2);
    const double sfx = ftx * scale, sfy = fty * scale, sfz = ftz * scale;
    ftx = slide ? sfx : ftx;
    fty = slide ? sfy : fty;
    ftz = slide ? sfz : ftz;
    const bool spring = s_t > 0.0;
    const double rx = -ftx / s_t, ry = -fty / s_t, rz = -ftz / s_t;
    b.xix[l] = slide ? (spring ? rx : 0.0) : xix;
    b.xiy[l] = slide ? (spring ? ry : 0.0) : xiy;
    b.xiz[l] = slide ? (spring ? rz : 0.0) : xiz;

    const double fn = b.fn[l];
    b.fx[l] = fn * nx + ftx;
    b.fy[l] = fn * ny + fty;
    b.fz[l] = fn * nz + ftz;
    const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
    const double ai = -b.arm_i[l], aj = -b.arm_j[l];
    const double tix = ai * cx, tiy = ai * cy, tiz = ai * cz;
    const double tjx = aj * cx, tjy = aj * cy, tjz = aj * cz;

    // EPSD2 rolling resistance.
    double wrx = b.wix[l] - b.wjx[l], wry = b.wiy[l] - b.wjy[l], wrz = b.wiz[l] - b.wjz[l];
    const double wn = wrx * nx + wry * ny + wrz * nz;
    wrx = wrx - wn * nx, wry = wry - wn * ny, wrz = wrz - wn * nz;
    const double s_n = 2.0 * b.e_star[l] * a;
    const double mu_r = b.rolling_friction[l], r = b.r_eff[l];
    const double k_r = b.rolling_stiffness_factor[l] * s_n * mu_r * mu_r * r * r;
    const double kdt = k_r * dt;
    double mx = b.mrx[l] - kdt * wrx, my = b.mry[l] - kdt * wry, mz = b.mrz[l] - kdt * wrz;
    const double m_cap = mu_r * r * (b.hertz_rolling[l] ? f_hz : std::abs(f_el + b.rolling_offset[l] * r));
    const double mm = mx * mx + my * my + mz * mz;
    const bool roll_slip = mm > m_cap * m_cap;
    const double m_scale = m_cap / std::sqrt(mm);
    const double damp_r = 2.0 * b.rolling_damping[l] * std::sqrt(b.inertia_r[l] * k_r);
    const double cmx = mx * m_scale, cmy = my * m_scale, cmz = mz * m_scale;
    mx = roll_slip ? cmx : mx;
    my = roll_slip ? cmy : my;
    mz = roll_slip ? cmz : mz;
    const double dmx = mx - damp_r * wrx, dmy = my - damp_r * wry, dmz = mz - damp_r * wrz;
    const double mtx = roll_slip ? mx : dmx;
    const double mty = roll_slip ? my : dmy;
    const double mtz = roll_slip ? mz : dmz;
    const bool rolling = b.rolling[l] != 0;
    b.mrx[l] = rolling ? mx : b.mrx[l];
    b.mry[l] = rolling ? my : b.mry[l];
    b.mrz[l] = rolling ? mz : b.mrz[l];
    const double rix = tix + mtx, riy = tiy + mty, riz = tiz + mtz;
    const double rjx = tjx - mtx, rjy = tjy - mty, rjz = tjz - mtz;
    b.tix[l] = rolling ? rix : tix;
    b.tiy[l] = rolling ? riy : tiy;
    b.tiz[l] = rolling ? riz : tiz;
    b.tjx[l] = rolling ? rjx : tjx;
    b.tjy[l] = rolling ? rjy : tjy;
    b.tjz[l] = rolling ? rjz : tjz;
  }
}

}  // namespace

JAM_BATCH_CLONES void contact_batch_geometry(ContactBatch& b) {
  const L n = b.size;
#pragma omp simd
  for (L l = 0; l < n; ++l) {
    const double dist = std::sqrt(b.d2[l]);
    const double overlap = b.rsum[l] - dist;
    const double sr = b.sr[l], sm = b.sm[l], si_r = b.si_r[l];
    // One division gives R*, m* and I_r: 1/R* = 1/r_i + 1/r_j and alike.
    const double q = 1.0 / (sr * sm * si_r * dist);
    b.r_eff[l] = sm * si_r * dist * q;
    const double inv_dist = sr * sm * si_r * q;
    b.nx[l] = b.dx[l] * inv_dist;
    b.ny[l] = b.dy[l] * inv_dist;
    b.nz[l] = b.dz[l] * inv_dist;
    b.overlap[l] = overlap;
    b.m_eff[l] = sr * si_r * dist * q;
    b.inertia_r[l] = sr * sm * dist * q;
    b.arm_i[l] = b.ri[l] - 0.5 * overlap;
    b.arm_j[l] = b.rj[l] - 0.5 * overlap;
  }
}

void contact_batch_law(ContactBatch& b, double dt) {
  newton_stage(b);
  normal_and_carry_stage(b, dt);
  tangential_and_rolling_stage(b, dt);
}

}  // namespace jam
