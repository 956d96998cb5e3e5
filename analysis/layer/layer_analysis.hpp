#pragma once
// The spread layer of a dump (paper section 3.1), from the dump schema only.
//
// Which particles are the layer: those of the analysed particle frame (the
// last, unless chosen) whose lowest point z - r lies below the cut height
// base_top_z + gap_height (the blade's bottom face: nothing above it can have
// passed under the blade, so it is still heap or in flight), and whose disc
// reaches the region [x_min, x_max] (/parameters layer_x_min, layer_x_max)
// times one period of y (from the box). Counts, sizes and the PSD take the
// particles whose centre lies in the region; coverage and phi take every
// layer disc, cut by the region's edges.
//
// Coverage two ways: the image (coverage_raster.hpp, pixel-centre sampling;
// default pixel D10/25 of the layer, so about 2,000 pixels per D10 disc,
// where the empty fraction is within 0.2 % of the exact value - see the
// tests) and the exact union area (exact_coverage.hpp). Empty patches come
// from the image (empty_patches.hpp).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/dump/dump_reader.hpp"
#include "analysis/layer/coverage_raster.hpp"
#include "analysis/layer/empty_patches.hpp"
#include "analysis/layer/exact_coverage.hpp"
#include "analysis/layer/layer_measures.hpp"
#include "analysis/layer/patch_statistics.hpp"
#include "analysis/layer/size_distribution.hpp"

namespace jam::layer {

struct LayerParams {
  std::optional<double> x_min, x_max;  // [m] region; default /parameters layer_x_min/max
  std::optional<double> height_cut;    // [m] above base_top_z; default gap_height
  std::optional<double> pixel_size;    // [m] image pixel; default D10 of the layer / 25
  std::optional<double> profile_bin;   // [m] x bins of layer_profile.csv; default heap D90
  // The layer-quality measures (layer_measures.hpp):
  std::optional<double> measure_pixel;   // [m] their sampling pixel; default D10 of the layer / 16
  std::optional<double> packing_cell;    // [m] side of a packing cell; default 2 x heap D90
  std::optional<double> packing_height;  // [m] packing counts volume up to this above the base top;
                                         // default height_cut (the gap height)
  std::int64_t frame = -1;             // particle frame; -1: the last
  std::size_t max_pixels = 50'000'000; // a default pixel that would give more is enlarged, with a note
};

struct LayerParticle {
  std::int64_t id = 0;
  double x = 0.0, y = 0.0, z = 0.0, r = 0.0;  // [m]
};

struct SizeClassRow {
  double diameter = 0.0;  // [m]
  std::size_t heap = 0, layer = 0;
};

struct LayerAnalysis {
  Region region;
  std::string region_source;  // "parameters" | "command line"
  std::size_t frame = 0;
  double time = 0.0;        // [s] of the analysed frame
  double base_top_z = 0.0;  // [m]
  std::optional<double> cut_z;  // [m] absolute; nullopt: no height cut (no gap height known)
  std::vector<LayerParticle> particles;  // the layer discs (reaching the region)
  std::size_t particle_count = 0;        // of those, centre inside the region
  std::size_t above_cut = 0;             // centre in the region but above the cut: left out
  std::size_t heap_particles = 0;        // particles of the first frame

  double pixel_size = 0.0;  // [m] asked
  Raster raster;
  PatchMap patches;
  ExactCoverage exact;
  std::size_t patches_larger_than_d10_disc = 0;  // patches a D10 particle would fit in by area
  PatchStatistics patch_stats;  // exceedance at the discs of the layer's D10, D50, D90 (those known)

  double phi = 0.0;  // [m] V_p / (L W), parts inside the region

  std::optional<double> d10, d50, d90, d_max;                   // layer, number-based [m]
  std::optional<double> heap_d10, heap_d50, heap_d90, heap_d_max;  // first frame [m]
  SizeClasses classes;
  std::vector<SizeClassRow> class_counts;
  std::optional<double> largest_class_in_layer;  // [m] diameter of the largest class present

  double profile_bin = 0.0;               // [m]
  std::vector<double> profile_x;          // [m] bin centres
  std::vector<double> profile_empty;      // empty fraction per bin
  std::vector<double> profile_phi;        // [m] particle volume per area per bin
  std::vector<double> column_empty;       // empty fraction of each image column

  std::optional<LayerMeasures> measures;  // none when the layer has no particle to size them by

  double image_seconds = 0.0, exact_seconds = 0.0;
};

// nullopt (with a note saying why) when the dump has no particle frame or
// the region cannot be placed: no layer_x_min/max, a region outside the
// domain, an empty region. Zero particles on the layer is a result: 100 %
// empty, d10.. null, with a note. Throws jam::IoError naming the dump and
// dataset for a particle with a radius that is not finite and positive or a
// non-finite position, and std::invalid_argument for a pixel or bin that is
// not positive; a region given in `params` that lies outside the domain is an
// IoError too (the user asked for it).
std::optional<LayerAnalysis> analyse_layer(const dump::Dump& dump, const LayerParams& params,
                                           std::vector<std::string>& notes);

}  // namespace jam::layer
