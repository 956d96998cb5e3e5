#pragma once
// The interactive figure of a case report (issue 15): the force signal with its classified
// jams (wheel to zoom, drag to pan, double-click to reset; hovering or clicking a jam shows
// its class, duration, peak, x_layer and primary chain), above the layer's top view linked
// to it by x = U·t − th: a chosen jam shows its footprint on the layer, a cursor on the
// signal shows where the blade's rear face was then, and clicking a footprint on the layer
// chooses its jam. A Vega spec (analysis/formats/vega_bundle.hpp draws it), built from
// DIR/analysis only: summary.json, signal.csv and layer_render.png.
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace jam::report {

// The samples to draw of a long signal: every sample inside a `keep` window (the jams,
// widened), elsewhere the first, lowest and highest of each of `bins` equal time bins, so
// no peak is lost and the page stays small. Indices in increasing order.
std::vector<std::size_t> samples_to_draw(const std::vector<double>& time, const std::vector<double>& value,
                                         const std::vector<std::pair<double, double>>& keep, std::size_t bins);

// The lines the figure shows for one event of summary.json's jamming.events, in
// report units (ms, mN, mm).
std::vector<std::string> event_lines(const nlohmann::json& event, std::size_t index);

// The Vega spec; throws jam::IoError naming the file for unreadable inputs. The layer
// image is left out (with a line in the figure) when layer_render.png is missing.
nlohmann::json case_explorer_spec(const std::filesystem::path& case_dir, const nlohmann::json& summary);

}  // namespace jam::report
