#pragma once
// The force signal laid over the layer it was measured on (paper Fig. 8): the force
// against the blade's rear face x(t) = x_front(t) - th, the top view with each placed
// jam's window boxed, and the empty fraction along x. Lengths in mm and forces in mN on
// the labels; the data stay SI.
#include <optional>
#include <span>

#include "analysis/jam_layer/jam_layer_correlation.hpp"
#include "analysis/jam_layer/jam_placement.hpp"
#include "analysis/jamming/jamming_analysis.hpp"
#include "analysis/layer/layer_analysis.hpp"
#include "analysis/plot/figure.hpp"

namespace jam::jam_layer {

// Needs jam.blade and the blade thickness (std::invalid_argument otherwise).
plot::Figure layer_strip_figure(const jamming::JammingAnalysis& jam, const layer::LayerAnalysis& a,
                                std::span<const PlacedJam> jams,
                                const std::optional<JamLayerCorrelation>& correlation, int width = 1400);

}  // namespace jam::jam_layer
