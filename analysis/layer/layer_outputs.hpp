#pragma once
// The layer's part of `jamscope analyse`'s outputs
// (../shared/docs/analysis-outputs.md): the "layer" section of
// summary.json, patches.csv and layer_profile.csv. SI units.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "analysis/layer/layer_analysis.hpp"

namespace jam::layer {

// Every key of the document's "layer" section (null where `a` is empty),
// and more: sizes per class, image size, timings, the image-vs-exact gap.
nlohmann::json layer_json(const std::optional<LayerAnalysis>& a);

// One row per empty patch, largest first: its area, centroid, box, shape (empty_patches.hpp).
std::string patches_csv(const LayerAnalysis& a);
std::string patches_csv(const PatchMap& patches);
// One row per x bin: centre, empty fraction, particle volume per area.
std::string layer_profile_csv(const LayerAnalysis& a);
// One row per image column: centre x, empty fraction over the width (the
// finest profile; what the jam windows are compared on).
std::string layer_columns_csv(const LayerAnalysis& a);
// One row per size class: heap and layer counts (Figs. 4 and 5).
std::string size_classes_csv(const LayerAnalysis& a);

// The layer-quality measures' tables (empty, header only, when `a` has none):
// one row per packing cell (its centre and solid fraction);
std::string packing_field_csv(const LayerAnalysis& a);
// one row per pixel column: centre x, mean surface height, effective depth;
std::string surface_profile_csv(const LayerAnalysis& a);
// one row per wavelength of the effective depth's periodogram;
std::string depth_spectrum_csv(const LayerAnalysis& a);
// one row per x bin: the layer's d50 and coarse share.
std::string segregation_csv(const LayerAnalysis& a);
// one row per x bin and heap size class: the class's count and its layer/heap ratio.
std::string class_ratio_csv(const LayerAnalysis& a);
// one row per Laguerre cell reported: the particle, its cell's volume and local packing.
std::string laguerre_csv(const LayerAnalysis& a);

}  // namespace jam::layer
