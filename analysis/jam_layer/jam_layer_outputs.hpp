#pragma once
// The jam-layer link's part of `jamscope analyse`'s outputs
// (../shared/docs/analysis-outputs.md): the "correlation" section of summary.json.
#include <nlohmann/json.hpp>

#include <optional>
#include <span>

#include "analysis/jam_layer/jam_layer_correlation.hpp"
#include "analysis/jam_layer/jam_placement.hpp"

namespace jam::jam_layer {

// The test's keys (null without a test), the window rule and, when any jam was placed,
// "jams": each placed jam's event and window.
nlohmann::json correlation_json(const std::optional<JamLayerCorrelation>& c, WindowMode mode,
                                std::span<const PlacedJam> jams);

}  // namespace jam::jam_layer
