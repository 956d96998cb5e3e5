#pragma once
// The simulation box: bounded in x and z (particles that leave are removed and
// counted), periodic in y.
#include <cmath>

#include "sim/geometry/vec.hpp"

namespace jam {

struct Box {
  Vec3 lower = Vec3::Zero();  // [m]
  Vec3 upper = Vec3::Zero();  // [m]

  double width_y() const { return upper.y() - lower.y(); }
  bool contains_xz(const Vec3& x) const {
    return x.x() >= lower.x() && x.x() <= upper.x() && x.z() >= lower.z() && x.z() <= upper.z();
  }
  // Minimum-image separation along y.
  double wrap_dy(double dy) const {
    const double width = width_y();
    if (dy > 0.5 * width) return dy - width;
    if (dy < -0.5 * width) return dy + width;
    return dy;
  }
  double wrap_y(double y) const {
    const double width = width_y();
    // Inside the box fmod would return its argument exactly: skip it (every particle, every step).
    const double inside = y - lower.y();
    if (inside >= 0.0 && inside < width) return lower.y() + inside;
    double r = std::fmod(inside, width);
    if (r < 0.0) r += width;
    return lower.y() + r;
  }
  Vec3 separation(const Vec3& a, const Vec3& b) const {  // a - b, minimum image in y
    return Vec3(a.x() - b.x(), wrap_dy(a.y() - b.y()), a.z() - b.z());
  }
};

}  // namespace jam
