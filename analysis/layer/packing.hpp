#pragma once
// Particle volume on the layer: the paper's phi = V_p / (L W) (Eq. 7), with
// only the part of each sphere inside the region counted, and the same per
// bin along x for the layer profile. The sphere slices are schema::sphere_volume_between
// (sim/schema/layer_criterion.hpp), which the solver's run summary uses too.
#include <span>
#include <vector>

namespace jam::layer {

// V_p / (L W) over [x_min, x_max] x width [m]: a layer thickness.
double volume_per_area(std::span<const double> x, std::span<const double> r, double x_min,
                       double x_max, double width);

// The same in consecutive bins of [edges[k], edges[k+1]] (edges ascending).
std::vector<double> volume_per_area_profile(std::span<const double> x, std::span<const double> r,
                                            std::span<const double> edges, double width);

}  // namespace jam::layer
