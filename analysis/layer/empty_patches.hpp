#pragma once
// Empty patches: the connected regions of the coverage mask where the base
// shows (OpenCV connected components, 4-connected, so two gaps that meet
// only at a pixel corner - the pinch between two touching discs - stay two
// patches). With periodic y, a patch cut by the y edge is one patch: pieces
// in the first and last rows that touch across the edge are merged and
// measured unwrapped.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "analysis/layer/coverage_raster.hpp"

namespace jam::layer {

struct Patch {
  double area = 0.0;                    // [m2]
  double centroid_x = 0.0;              // [m]
  double centroid_y = 0.0;              // [m] wrapped into the region's period
  double x_min = 0.0, x_max = 0.0;      // [m] bounding box (pixel edges)
  double y_min = 0.0, y_max = 0.0;      // [m] unwrapped: may pass the period's edges
  double aspect = 1.0;                  // bounding-box length along x / width along y
  // From the second moments of the patch's pixels (each a square, so a one-pixel line has
  // a width): the diameter of the disc of the same area, the axis ratio of the ellipse of
  // the same moments (>= 1) and the angle of its long axis from +x towards +y, in
  // (-pi/2, pi/2] [rad]. A patch that wraps round the period is measured unwrapped once.
  double equivalent_diameter = 0.0;     // [m]
  double elongation = 1.0;
  double orientation = 0.0;             // [rad]
  std::size_t pixels = 0;
  bool wraps_y = false;                 // runs all the way round the period
  bool touches_x_edge = false;          // cut by x_min or x_max: the region cuts it short
};

struct PatchMap {
  std::vector<Patch> patches;   // largest first
  std::vector<std::int32_t> label;  // per pixel (Raster::index): patch index, -1 covered
  double empty_fraction = 1.0;  // empty pixels / all pixels
};

PatchMap find_empty_patches(const Raster& raster);

}  // namespace jam::layer
