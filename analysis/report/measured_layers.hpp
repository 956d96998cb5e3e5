#pragma once
// Empty areas measured on real layers (photos), to draw beside the simulated ones as the
// paper's Fig. 3 does. One CSV, one row per measured layer:
//
//   base,gap_height,empty_area_fraction,source
//   rough,3.13e-4,0.58,bench photo 12
//   rough,6.27e-4,,photos/p17          <- or a `jamscope layer-image` output folder:
//
// Columns (by name, any order; '#' starts a comment line):
//   base                   rough or smooth (required)
//   gap_height [m]  or  gap_over_d90      (at least one)
//   empty_area_fraction [0..1]  or  layer_image (a folder with summary.json written by
//                          `jamscope layer-image`; relative to the CSV)   (exactly one per row)
//   source                 free text naming the photo (optional)
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace jam::report {

struct MeasuredLayer {
  std::string base;
  std::optional<double> gap_height, gap_over_d90;
  double empty_area_fraction = 0.0;
  std::string source;  // the row's source, else the layer_image folder, else "FILE:LINE"
};

// Throws jam::IoError naming the file, the line and the column for anything else.
std::vector<MeasuredLayer> read_measured_layers(const std::filesystem::path& csv);

// A measured layer where a figure of empty area against the gap draws it.
struct MeasuredPoint {
  std::string base, source;
  double x = 0.0, empty = 0.0;  // x: gap / D90, or the gap in um; empty: 0..1
};

// The heap D90 every case shares (within 1e-9 relative), or nothing when one is unknown
// (NaN or <= 0), the cases disagree, or there are none.
std::optional<double> shared_heap_d90(const std::vector<double>& case_d90s);

// x for each layer: gap / D90 (given, or gap_height over `heap_d90`, the cases' one heap
// D90 when they share one) when in_d90, else the gap in um. A layer that cannot be placed
// is left out with a line in `unplaced`.
std::vector<MeasuredPoint> place_measured(const std::vector<MeasuredLayer>& measured, std::optional<double> heap_d90,
                                          bool in_d90, std::vector<std::string>& unplaced);

// To and from study.json's "measured" array, so a rewritten report keeps them.
nlohmann::json measured_json(const std::vector<MeasuredLayer>& m);
std::vector<MeasuredLayer> measured_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace jam::report
