#pragma once
// The layer as a camera would see it from above: grey spheres lit from above on a light
// base, one image pixel per `pixel_size`, x along the columns and y down the rows (row 0 at
// the region's y_min). It is the image to hold against a photo of a real layer, and what
// `jamscope layer-image` of the same layer must agree with (docs/layer-image.md).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "analysis/layer/layer_analysis.hpp"
#include "analysis/layer/photo_layer.hpp"

namespace jam::layer {

struct RenderSize {
  int nx = 0, ny = 0;
  double pixel_size = 0.0;  // [m] region length / nx
};

// The analysis' own image size, shrunk by a whole factor until it has at most max_pixels.
RenderSize render_size(const LayerAnalysis& a, std::size_t max_pixels = 8'000'000);
GreyImage render_layer(const LayerAnalysis& a, const RenderSize& size);
std::vector<std::uint8_t> encode_grey_png(const GreyImage& image);

}  // namespace jam::layer
