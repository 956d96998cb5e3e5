#include "sim/scene/kinematic_path.hpp"

#include <algorithm>
#include <cmath>

namespace jam {

namespace {
Vec3 velocity_in(const PathSegment& s, double t) {
  if (!std::isfinite(s.t_end)) return s.v_begin;  // open-ended segment: constant velocity
  const double span = s.t_end - s.t_begin;
  const double u = span > 0.0 ? (t - s.t_begin) / span : 1.0;
  return s.v_begin + u * (s.v_end - s.v_begin);
}
}  // namespace

Vec3 KinematicPath::velocity(double t) const {
  for (const auto& s : segments)
    if (t >= s.t_begin && t < s.t_end) return velocity_in(s, t);
  return Vec3::Zero();
}

Vec3 KinematicPath::displacement(double t) const {
  Vec3 d = Vec3::Zero();
  for (const auto& s : segments) {
    if (t <= s.t_begin) break;
    const double t1 = std::min(t, s.t_end);
    // Trapezoid of a linear velocity is its exact integral.
    d += 0.5 * (t1 - s.t_begin) * (s.v_begin + velocity_in(s, t1));
  }
  return d;
}

}  // namespace jam
