#pragma once
// Where each jam of the jamming analysis lies in the layer: the window of
// layer laid from its x_layer (the blade's rear face at the peak) onwards.
#include <optional>
#include <string>
#include <vector>

#include "analysis/jamming/jamming_analysis.hpp"
#include "analysis/jam_layer/jam_layer_correlation.hpp"

namespace jam::jam_layer {

struct PlacedJam {
  std::size_t event = 0;  // index into JammingAnalysis::events
  JamWindow window;
};

// WindowMode::after_peak: the events whose window [x_layer, x_layer + w],
// w >= min_window, lies whole in [x_min, x_max]. WindowMode::footprint: the
// events whose footprint [x_front(t_start) - th, x_front(t_end)] lies whole
// in the region (it needs the blade path and its thickness; without them no
// event is placed, with a note). Events that started before constant speed
// get no window in either mode. The others are noted, by reason.
std::vector<PlacedJam> place_jams(const jamming::JammingAnalysis& a, double x_min, double x_max,
                                  WindowMode mode, double min_window, std::vector<std::string>& notes);

// The footprint of event i, or nullopt without a blade path or thickness.
std::optional<JamWindow> jam_footprint(const jamming::JammingAnalysis& a, std::size_t i);

}  // namespace jam::jam_layer
