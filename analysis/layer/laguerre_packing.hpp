#pragma once
// Local packing from the power (Laguerre, "radical Voronoi") diagram of the layer's spheres
// (Pöschel et al. 2024 report local Voronoi packing; the Laguerre weights r^2 suit a
// polydisperse layer: the plane between two touching spheres is their tangent plane, so
// each sphere lies inside its own cell, which an unweighted Voronoi diagram does not
// guarantee when the sizes differ).
//
// A thin layer's cells are all open upwards, so every cell is cut by the layer's slab:
// the base top below, `height` above it on top, the region's ends in x (walls, as voro++
// treats a container). With periodic y the spheres near the y edges are repeated one
// period over, so a cell across y = y_min is whole. The local packing of a sphere is its
// volume inside the slab over its cell's volume.
//
// Reported are the spheres whose centre lies inside the slab and whose sphere lies inside
// [x_min, x_max] (a sphere cut by an end wall would overfill its cut cell). The rest still
// shape their neighbours' cells. The power diagram is CGAL's regular triangulation
// (weights r^2); each cell is the intersection of its neighbours' radical half-spaces and
// the slab's, by CGAL's halfspace_intersection_3, and its volume CGAL's.
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "analysis/layer/layer_region.hpp"

namespace jam::layer {

struct LaguerreCell {
  std::size_t sphere = 0;    // index into the spheres given
  double cell_volume = 0.0;  // [m^3] inside the slab
  double solid_volume = 0.0; // [m^3] of the sphere inside the slab
  double local_packing = 0.0;  // solid_volume / cell_volume
};

struct LaguerrePacking {
  double base_top_z = 0.0, height = 0.0;  // [m] the slab
  std::vector<LaguerreCell> cells;        // the reported spheres, in input order
  std::size_t outside_slab = 0;   // centre below the base top or above the slab's top
  std::size_t at_region_ends = 0; // sphere crossing x_min or x_max (or centre outside)
  std::size_t hidden = 0;         // no cell: its centre lies in a neighbour's cell (a small
                                  // sphere deep inside a large one) or a degenerate cell
  // Over the reported cells (nullopt when none):
  std::optional<double> mean, sd, p10, p50, p90;  // of local_packing (sd: population)
  std::optional<double> global;  // sum solid / sum cell: the packing of the cells' union
};

// Throws std::invalid_argument for a height that is not positive, a region without area,
// or a sphere whose radius is not positive and finite.
LaguerrePacking laguerre_packing(std::span<const Sphere> spheres, const Region& region, double base_top_z,
                                 double height);

}  // namespace jam::layer
