#pragma once
// The spread layer as the layer analyses see it: a rectangle of the base,
// [x_min, x_max] along the spreading direction times one period of y, and
// the particles on it projected onto the base plane as discs.
#include <cstddef>
#include <span>
#include <vector>

namespace jam::layer {

struct Region {
  double x_min = 0.0, x_max = 0.0;  // [m] along the spreading direction
  double y_min = 0.0, width = 0.0;  // [m] one period of y: [y_min, y_min + width)
  bool periodic_y = true;           // false: y is bounded by walls, no images

  double length() const { return x_max - x_min; }
  double area() const { return length() * width; }
};

// A layer particle in 3D, for the measures that need its height.
struct Sphere {
  double x = 0.0, y = 0.0, z = 0.0, r = 0.0;  // [m]
};

// A sphere seen from above: its centre on the base plane and its radius.
struct Disc {
  double x = 0.0, y = 0.0, r = 0.0;  // [m]
};

// The discs as they cover the region: y wrapped into [y_min, y_min + width)
// and, with periodic y, a copy shifted by a multiple of the width for every
// disc that crosses an edge (so a particle across y = 0 shows on both sides).
// Discs that cannot reach [x_min, x_max] are dropped. source[k] is the index
// in `discs` of output disc k.
struct PeriodicDiscs {
  std::vector<Disc> discs;
  std::vector<std::size_t> source;
};
PeriodicDiscs periodic_discs(std::span<const Disc> discs, const Region& region);

// y wrapped into [y_min, y_min + width) (unchanged without periodic y).
double wrap_y(double y, const Region& region);

}  // namespace jam::layer
