#pragma once
// The layer-quality measures of the spreading literature beyond the empty area and phi,
// from the layer's spheres alone (so they apply to any code's dump):
// - the packing-fraction field (Meier et al. 2019, He et al. 2020): the solid fraction of
//   square cells over the base, the particle volume between the base top and `height`
//   above it over the cell's volume (cell area x height); its mean, standard deviation and
//   coefficient of variation over the cells;
// - the surface-height map (Pöschel et al. 2024): per pixel, the height of the highest
//   particle surface above the base top, 0 where the base shows; its areal roughness
//   Sa, Sq, Sz (ISO 25178: mean absolute and RMS deviation from the mean plane, highest
//   peak to deepest pit) and its mean along x;
// - the effective depth along x (Penny et al. 2021): the particle volume per base area of
//   each pixel column [m], whose mean over the region is phi, and its periodogram
//   against wavelength (the waviness a blade leaves along the layer);
// - segregation along x: per x bin, the layer's number-based d50 and its coarse share (the
//   particles larger than the heap's d50), and each size class's layer/heap ratio: its
//   number share in the bin over its share in the heap (1: the bin holds the class as the
//   heap does; the paper's Fig. 4 ratio, resolved along the layer), with the count-weighted
//   least-squares slope of that ratio along x per class;
// - local packing from the layer's Laguerre diagram, cut by the packing field's slab
//   (laguerre_packing.hpp).
//
// The spheres are sampled at pixel centres (pixel `pixel`): a sphere's volume comes out
// within 0.5 % of 4/3 pi r^3 once r spans 8 pixels (the tests), so the default pixel is a
// sixteenth of the layer's D10.
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "analysis/layer/laguerre_packing.hpp"
#include "analysis/layer/layer_region.hpp"
#include "analysis/layer/size_distribution.hpp"

namespace jam::layer {

struct MeasureSettings {
  double pixel = 0.0;        // [m] sampling pixel (square)
  double cell = 0.0;         // [m] side of a packing cell (trimmed so whole cells tile the region)
  double height = 0.0;       // [m] packing counts volume from the base top up to this height
  double base_top_z = 0.0;   // [m]
  double bin = 0.0;          // [m] x bins of the segregation profile
  std::optional<double> heap_d50;  // [m] the coarse share's threshold; none: no coarse share
  // The heap's size classes and each one's number share of the heap (same length); none
  // (empty): no class ratios.
  SizeClasses classes;
  std::vector<double> heap_share;
};

struct PackingField {
  double cell_x = 0.0, cell_y = 0.0, height = 0.0;  // [m] as used
  int nx = 0, ny = 0;
  std::vector<double> fraction;  // solid fraction, cell (i, j) at j * nx + i; y rows from y_min
  double mean = 0.0, sd = 0.0, cv = 0.0;  // over the cells (sd: population)
};

struct SurfaceHeight {
  double pixel = 0.0;  // [m]
  int nx = 0, ny = 0;
  double sa = 0.0, sq = 0.0, sz = 0.0, mean = 0.0;  // [m]
  std::vector<double> profile_x, profile_mean;       // [m] column centres, mean height per column
};

struct DepthSpectrum {
  std::vector<double> depth;          // [m] effective depth per pixel column (profile_x's columns)
  std::vector<double> wavelength;     // [m] L / k, k = 1 .. n/2
  std::vector<double> power;          // [m^3] one-sided periodogram of depth - its mean
  std::optional<double> dominant_wavelength;  // [m] where the power is largest
};

struct SegregationRow {
  double x = 0.0, x_lo = 0.0, x_hi = 0.0;  // [m]
  std::size_t count = 0;                   // layer particles with their centre in the bin
  std::optional<double> d50;               // [m]
  std::optional<double> coarse_fraction;   // share with diameter > heap d50
  std::vector<std::size_t> class_count;     // per heap class (settings.classes)
  std::vector<std::optional<double>> class_ratio;  // (class_count / count) / heap_share; none in an empty bin
};

// One heap class over the whole layer region.
struct ClassTrend {
  double diameter = 0.0;                // [m] the class's representative diameter
  double heap_share = 0.0;              // number share in the heap
  std::size_t layer_count = 0;          // layer particles of the class (centre in the region)
  std::optional<double> ratio;          // layer share / heap share over the region
  std::optional<double> ratio_slope;    // [1/m] d ratio / dx, bins weighted by their count; none
                                        // with fewer than two non-empty bins
};

struct LayerMeasures {
  MeasureSettings settings;
  PackingField packing;
  SurfaceHeight surface;
  DepthSpectrum depth;
  std::vector<SegregationRow> segregation;
  std::vector<ClassTrend> class_trend;  // per heap class, empty without settings.classes
  LaguerrePacking laguerre;             // slab: the base top up to settings.height
};

// Throws std::invalid_argument when pixel, cell, height or bin is not positive, the
// region has no area, or heap_share does not match the classes.
LayerMeasures layer_measures(std::span<const Sphere> spheres, const Region& region, const MeasureSettings& s);

}  // namespace jam::layer
