#include "sim/schema/layer_criterion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace jam::schema {

namespace {

// Volume of the sphere below the plane x = p.
double below(double x, double r, double p) {
  const double h = std::clamp(p - (x - r), 0.0, 2.0 * r);
  return std::numbers::pi * h * h * (3.0 * r - h) / 3.0;
}

}  // namespace

double sphere_volume_between(double x, double r, double a, double b) {
  if (b < a) throw std::invalid_argument("sphere_volume_between: expected a <= b");
  return std::max(0.0, below(x, r, b) - below(x, r, a));
}

}  // namespace jam::schema
