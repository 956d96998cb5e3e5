#pragma once
// What counts as the spread layer, for the solver's run summary and for the analysis alike:
// one definition, so `jamscope simulate` and `jamscope analyse` report the same layer.
//
// A particle is layer when its lowest point z - r lies below the cut height, the blade's
// bottom face (base top + gap height): nothing above it can have passed under the blade, so
// it is still heap or in flight. Over a region [x_min, x_max], phi = V_p / (L W) (paper
// Eq. 7) counts only the part of each sphere between the region's planes.
namespace jam::schema {

inline bool in_spread_layer(double z, double r, double cut_z) { return z - r < cut_z; }

// Volume of the part of a sphere (centre x along the axis, radius r) between the planes
// x = a and x = b, a <= b [m3]. std::invalid_argument when b < a.
double sphere_volume_between(double x, double r, double a, double b);

}  // namespace jam::schema
