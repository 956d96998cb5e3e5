#pragma once
// Statistics of a layer's empty patches as Nan et al. (2018) compare layers by: how many
// patches, their mean area, length along x and width along y, and how often a patch at
// least as large as a given area occurs per length of layer - the rate per metre and the
// probability that a 1 mm stretch holds at least one (a Poisson count at that rate).
//
// The thresholds a caller passes are named areas; `analyse` uses the discs of the layer's
// D10, D50 and D90 (a patch a particle of that size would fit in by area), so the numbers
// scale with the powder rather than with a fixed area.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "analysis/layer/empty_patches.hpp"

namespace jam::layer {

struct PatchExceedance {
  std::string name;             // what the area is ("D50 disc")
  double area = 0.0;            // [m2]
  std::size_t count = 0;        // patches with area >= area
  double per_metre = 0.0;       // count / layer length [m-1]
  double probability_per_mm = 0.0;  // 1 - exp(-per_metre * 1 mm)
};

struct PatchStatistics {
  std::size_t count = 0;
  double mean_area = 0.0, mean_length = 0.0, mean_width = 0.0;  // [m2], [m], [m]; 0 without patches
  double longest = 0.0;                                         // [m] along x
  std::vector<PatchExceedance> exceedance;
};

// std::invalid_argument when the length is not positive or a threshold area is negative.
PatchStatistics patch_statistics(const PatchMap& patches, double layer_length,
                                 const std::vector<std::pair<std::string, double>>& thresholds);

}  // namespace jam::layer
