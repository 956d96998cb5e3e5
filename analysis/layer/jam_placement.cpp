#include "analysis/layer/jam_placement.hpp"

#include <algorithm>

namespace jam::layer {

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
  const std::optional<double> th = a.case_parameters.blade_thickness;
  std::size_t outside = 0, unplaced = 0;
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    const auto& ev = a.events[i];
    if (mode == WindowMode::footprint) {
      const std::optional<JamWindow> f = jam_footprint(a, i);
      if (!f) {
        ++unplaced;
        continue;
      }
      const double lo = std::max(f->x_start, x_min), hi = std::min(f->x_start + f->width, x_max);
      if (!(hi > lo)) {
        ++outside;
        continue;
      }
      out.push_back({i, {lo, hi - lo}});
      continue;
    }
    if (!ev.x_layer) {
      ++unplaced;
      continue;
    }
    if (*ev.x_layer < x_min || *ev.x_layer >= x_max) {
      ++outside;
      continue;
    }
    double rest = 0.0;
    if (a.blade && th) rest = (a.blade->front_x(ev.event.t_end) - *th) - *ev.x_layer;
    out.push_back({i, {*ev.x_layer, std::max(min_window, rest)}});
  }
  if (unplaced) {
    notes.push_back(std::to_string(unplaced) +
                    (mode == WindowMode::footprint
                         ? " jamming events have no footprint (no blade path or blade_thickness): not placed on the layer"
                         : " jamming events have no x_layer: not placed on the layer"));
  }
  if (outside) {
    notes.push_back(std::to_string(outside) +
                    (mode == WindowMode::footprint
                         ? " jamming events have a footprint outside the layer region (acceleration phase or past its "
                           "end): left out of the jam-layer correlation"
                         : " jamming events peak while the blade's rear face is outside the layer region "
                           "(acceleration phase or past its end): left out of the jam-layer correlation"));
  }
  return out;
}

}  // namespace jam::layer
