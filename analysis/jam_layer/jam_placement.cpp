#include "analysis/jam_layer/jam_placement.hpp"

#include <algorithm>

namespace jam::jam_layer {

std::optional<JamWindow> jam_footprint(const jamming::JammingAnalysis& a, std::size_t i) {
  const std::optional<double> th = a.case_parameters.blade_thickness;
  if (!a.blade || !th) return std::nullopt;
  const auto& e = a.events.at(i).event;
  const double x0 = a.blade->front_x(e.t_start) - *th;
  const double x1 = a.blade->front_x(e.t_end);
  return JamWindow{x0, std::max(0.0, x1 - x0)};
}

std::vector<PlacedJam> place_jams(const jamming::JammingAnalysis& a, double x_min, double x_max,
                                  WindowMode mode, double min_window, std::vector<std::string>& notes) {
  std::vector<PlacedJam> out;
  std::size_t outside = 0, unplaced = 0, early = 0;
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    const WindowPlacement p =
        place_window(mode, a.events[i].x_layer, jam_footprint(a, i), a.case_parameters.blade_thickness, min_window,
                     x_min, x_max, a.events[i].before_constant_speed);
    if (!p.placeable) {
      ++unplaced;
    } else if (p.before_constant_speed) {
      ++early;
    } else if (!p.window) {
      ++outside;
    } else {
      out.push_back({i, *p.window});
    }
  }
  if (unplaced) {
    notes.push_back(std::to_string(unplaced) +
                    (mode == WindowMode::footprint
                         ? " jamming events have no footprint (no blade path or blade_thickness): not placed on the layer"
                         : " jamming events have no x_layer: not placed on the layer"));
  }
  if (early) {
    notes.push_back(std::to_string(early) +
                    " jamming events started before the blade reached constant speed (lift or acceleration): left "
                    "out of the jam-layer correlation");
  }
  if (outside) {
    notes.push_back(std::to_string(outside) +
                    (mode == WindowMode::footprint
                         ? " jamming events have a footprint not whole inside the layer region: left out of the "
                           "jam-layer correlation"
                         : " jamming events have a window not whole inside the layer region: left out of the "
                           "jam-layer correlation"));
  }
  return out;
}

}  // namespace jam::jam_layer
