#pragma once
// The coverage mask as a file (layer_mask.png beside summary.json): one
// pixel per raster pixel, 255 where a particle covers the base and 0 where
// it shows, row j at y_min + (j + 1/2) dy (row 0 at the region's y_min, as
// layer_render.png). It is what `jamscope pool` cuts two-dimensional jam
// windows from: the width-averaged columns smear a chain's 0.3 mm print
// over the whole width. Bi-level PNG, so a 2,000 x 750 mask is tens of kB.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "analysis/layer/coverage_raster.hpp"

namespace jam::layer {

std::vector<std::uint8_t> encode_coverage_png(const Raster& r);

struct CoverageMask {
  int nx = 0, ny = 0;
  std::vector<std::uint8_t> covered;  // ny rows of nx; 1 covered, 0 empty
};

// Throws jam::IoError naming the file when it cannot be read as a PNG, is
// not one grey channel, or its size is not nx x ny.
CoverageMask read_coverage_png(const std::filesystem::path& file, int nx, int ny);

}  // namespace jam::layer
