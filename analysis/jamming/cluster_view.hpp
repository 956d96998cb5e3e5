#pragma once
// The jammed clusters of selected events seen from the side (paper Fig. 7):
// the particles in a slab of y around the chain, in the x-z plane under the
// blade edge, with the chain between blade and base highlighted.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "analysis/dump/dump_reader.hpp"
#include "analysis/jamming/jamming_analysis.hpp"
#include "analysis/plot/figure.hpp"

namespace jam::jamming {

struct ClusterView {
  std::size_t event = 0, cluster = 0;  // indices into JammingAnalysis::events / its clusters
  double time = 0.0;                   // [s] of the particle frame drawn
  double blade_front_x = 0.0, blade_thickness = 0.0, blade_bottom_z = 0.0, base_top_z = 0.0;  // [m]
  double y_min = 0.0, y_max = 0.0;     // [m] the slab (unwrapped around the chain)
  double x_lo = 0.0, x_hi = 0.0;       // [m] the window: around the blade edge, shifted to hold the chain
  std::vector<double> x, z, r;         // [m] particles in the slab and the window
  std::vector<bool> in_chain;
};

// Up to `max_views` events with jammed clusters, the strongest peaks first;
// for each its primary chain, drawn from the particle frame nearest the
// chain's time. Empty when the analysis has no clusters or no blade path.
std::vector<ClusterView> cluster_views(const dump::Dump& dump, const JammingAnalysis& a,
                                       std::size_t max_views = 3);

// One panel per view, x and z in mm at equal scale.
plot::Figure cluster_figure(const JammingAnalysis& a, const std::vector<ClusterView>& views, int width = 1200);

}  // namespace jam::jamming
