#include "analysis/jam_layer/jam_layer_outputs.hpp"

namespace jam::jam_layer {

using nlohmann::json;

json correlation_json(const std::optional<JamLayerCorrelation>& c, WindowMode mode, std::span<const PlacedJam> jams) {
  json j = {{"method", nullptr}, {"statistic", nullptr}, {"p_value", nullptr}};
  if (c) {
    j = {{"method", c->method},
        {"statistic", c->statistic},
        {"p_value", c->p_value},
        {"empty_fraction_after_jams", c->empty_inside},
        {"empty_fraction_elsewhere", c->empty_outside},
        {"windows", c->windows},
        {"permutations", c->permutations},
        {"seed", c->seed}};
  }
  j["window_mode"] = std::string(to_string(mode));
  if (!jams.empty()) {
    json placed = json::array();
    for (const auto& pj : jams)
      placed.push_back({{"event", pj.event}, {"x_start", pj.window.x_start}, {"width", pj.window.width}});
    j["jams"] = std::move(placed);
  }
  return j;
}

}  // namespace jam::jam_layer
