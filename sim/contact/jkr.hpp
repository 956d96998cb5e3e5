#pragma once
// JKR normal contact (Johnson, Kendall & Roberts 1971; paper Eq. 1), written in
// the contact radius a:
//   F(a)     = 4 E* a^3 / (3 R*) - sqrt(8 pi w E* a^3)      (repulsive > 0)
//   delta(a) = a^2 / R* - sqrt(2 pi w a / E*)
// w is the work of adhesion (w = 2 gamma in EDEM's convention, see pair_table).
// Landmarks used by the solver and checked by the tests:
//   pull-off (force minimum):       F = -(3/2) pi w R*   at a^3 = 9 pi w R*^2 / (8 E*)
//   zero force:                     a^3 = 9 pi w R*^2 / (2 E*)
//   detachment (d delta / da = 0):  a_c^3 = pi w R*^2 / (8 E*), delta_c < 0
// Under displacement control a contact that has formed stays attractive down to
// delta_c, then snaps; it forms when the surfaces touch (delta = 0).
#include <algorithm>
#include <cmath>
#include <numbers>

namespace jam {

inline double jkr_overlap(double a, double r, double e, double w) {
  return a * a / r - std::sqrt(2.0 * std::numbers::pi * w * a / e);
}

inline double jkr_force(double a, double r, double e, double w) {
  const double a3 = a * a * a;
  return 4.0 * e * a3 / (3.0 * r) - std::sqrt(8.0 * std::numbers::pi * w * e * a3);
}

inline double jkr_hertz_part(double a, double r, double e) { return 4.0 * e * a * a * a / (3.0 * r); }

inline double jkr_pulloff_force(double r, double w) { return 1.5 * std::numbers::pi * w * r; }

inline double jkr_critical_radius(double r, double e, double w) {
  return std::cbrt(std::numbers::pi * w * r * r / (8.0 * e));
}

// Most negative overlap a formed contact survives (<= 0; 0 when w = 0).
inline double jkr_detach_overlap(double r, double e, double w) {
  if (w <= 0.0) return 0.0;
  return jkr_overlap(jkr_critical_radius(r, e, w), r, e, w);
}

// delta_c = -K R^(1/3) with K >= 0 fixed by E* and w; K^3 lets the force loop
// test "delta < delta_c" as delta^3 < -K^3 R without a cube root per contact.
inline double jkr_detach_coefficient_cubed(double e, double w) {
  if (w <= 0.0) return 0.0;
  const double k = -jkr_detach_overlap(1.0, e, w);
  return k * k * k;
}

// Whether a stretched neck (delta < 0) has broken; exact for w = 0 too (any delta < 0 breaks).
inline bool jkr_neck_broken(double delta, double r, double k3) { return delta * delta * delta < -k3 * r; }

// Square root x = sqrt(a) of the contact radius on the stable branch (a >= a_c)
// for an overlap delta >= delta_c, with c = sqrt(2 pi w / E*) and w > 0.
// Newton on f(x) = x^4/R - c x - delta: f is convex and increasing for
// x >= x_c, so Newton started at any x >= x_c overshoots at most once and then
// converges monotonically from above; the iterates never fall below the root,
// hence x_c is needed only in the edge case delta <= delta_c. `guess` is the
// previous step's x (warm start: usually one iteration); pass 0 when unknown.
// Convergence is quadratic, so once a step is below 1e-7 x the result is
// exact to ~1e-14 and no confirming iteration is spent.
// The iteration's budget and its stopping rule, shared with the batched law (contact_batch).
inline constexpr int kJkrNewtonIterations = 60;
inline constexpr double kJkrNewtonTolerance = 1e-7;  // |step| <= this x the iterate

inline double jkr_sqrt_contact_radius(double delta, double r, double inv_r, double c, double guess) {
  const auto upper_bound = [&] {
    // x^4/R = delta + c x <= 2 max(delta, c x)
    return std::max(std::sqrt(std::sqrt(2.0 * r * std::abs(delta))), std::cbrt(2.0 * r * c));
  };
  double x = guess > 0.0 ? guess : upper_bound();
  bool restarted = false;
  for (int it = 0; it < kJkrNewtonIterations; ++it) {
    const double x2 = x * x;
    const double fx = x2 * x2 * inv_r - c * x - delta;
    const double fp = 4.0 * x2 * x * inv_r - c;
    if (fp <= 0.0) {
      // Left of the turning point x_c (a stale guess): restart from the upper
      // bound. Reached again from there, there is no root: delta <= delta_c
      // and the neck is at its limit.
      if (restarted) return std::cbrt(0.25 * c * r);
      x = upper_bound();
      restarted = true;
      continue;
    }
    const double dx = fx / fp;
    x -= dx;
    if (std::abs(dx) <= kJkrNewtonTolerance * x) break;
  }
  return x;
}

// Contact radius a for an overlap delta (JKR for w > 0, Hertz a = sqrt(R delta) for w = 0).
inline double jkr_contact_radius(double delta, double r, double e, double w, double guess_a) {
  if (w <= 0.0) return delta > 0.0 ? std::sqrt(r * delta) : 0.0;
  const double x = jkr_sqrt_contact_radius(delta, r, 1.0 / r, std::sqrt(2.0 * std::numbers::pi * w / e),
                                           guess_a > 0.0 ? std::sqrt(guess_a) : 0.0);
  return x * x;
}

}  // namespace jam
