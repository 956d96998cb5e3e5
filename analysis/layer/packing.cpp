#include "analysis/layer/packing.hpp"

#include <algorithm>
#include <stdexcept>

#include "sim/schema/layer_criterion.hpp"

namespace jam::layer {

double volume_per_area(std::span<const double> x, std::span<const double> r, double x_min,
                       double x_max, double width) {
  if (x.size() != r.size()) throw std::invalid_argument("volume_per_area: one radius per position");
  const double area = (x_max - x_min) * width;
  if (!(area > 0.0)) throw std::invalid_argument("volume_per_area: expected a region with area");
  double v = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) v += schema::sphere_volume_between(x[i], r[i], x_min, x_max);
  return v / area;
}

std::vector<double> volume_per_area_profile(std::span<const double> x, std::span<const double> r,
                                            std::span<const double> edges, double width) {
  if (x.size() != r.size()) throw std::invalid_argument("volume_per_area_profile: one radius per position");
  if (edges.size() < 2) return {};
  std::vector<double> v(edges.size() - 1, 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    // Only the bins the sphere reaches.
    const auto lo = std::upper_bound(edges.begin(), edges.end(), x[i] - r[i]);
    std::size_t k = lo == edges.begin() ? 0 : static_cast<std::size_t>(lo - edges.begin()) - 1;
    for (; k + 1 < edges.size() && edges[k] < x[i] + r[i]; ++k)
      v[k] += schema::sphere_volume_between(x[i], r[i], edges[k], edges[k + 1]);
  }
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) v[k] /= (edges[k + 1] - edges[k]) * width;
  return v;
}

}  // namespace jam::layer
