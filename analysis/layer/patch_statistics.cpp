#include "analysis/layer/patch_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jam::layer {

PatchStatistics patch_statistics(const PatchMap& patches, double layer_length,
                                 const std::vector<std::pair<std::string, double>>& thresholds) {
  if (!(layer_length > 0.0)) throw std::invalid_argument("patch_statistics: expected a layer length > 0");
  PatchStatistics s;
  s.count = patches.patches.size();
  for (const Patch& p : patches.patches) {
    s.mean_area += p.area;
    s.mean_length += p.x_max - p.x_min;
    s.mean_width += p.y_max - p.y_min;
    s.longest = std::max(s.longest, p.x_max - p.x_min);
  }
  if (s.count > 0) {
    const double n = static_cast<double>(s.count);
    s.mean_area /= n;
    s.mean_length /= n;
    s.mean_width /= n;
  }
  for (const auto& threshold : thresholds) {
    PatchExceedance e;
    e.name = threshold.first;
    e.area = threshold.second;
    if (!(e.area >= 0.0)) throw std::invalid_argument("patch_statistics: threshold " + e.name + ": expected an area >= 0");
    e.count = static_cast<std::size_t>(
        std::count_if(patches.patches.begin(), patches.patches.end(), [&](const Patch& p) { return p.area >= e.area; }));
    e.per_metre = static_cast<double>(e.count) / layer_length;
    e.probability_per_mm = 1.0 - std::exp(-e.per_metre * 1e-3);
    s.exceedance.push_back(e);
  }
  return s;
}

}  // namespace jam::layer
