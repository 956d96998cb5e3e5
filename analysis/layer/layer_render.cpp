#include "analysis/layer/layer_render.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>

namespace jam::layer {

RenderSize render_size(const LayerAnalysis& a, std::size_t max_pixels) {
  const int nx = a.raster.nx, ny = a.raster.ny;
  int k = 1;
  while (static_cast<double>(nx / k) * static_cast<double>(ny / k) > static_cast<double>(max_pixels)) ++k;
  RenderSize s{std::max(1, nx / k), std::max(1, ny / k), 0.0};
  s.pixel_size = a.region.length() / s.nx;
  return s;
}

GreyImage render_layer(const LayerAnalysis& a, const RenderSize& size) {
  std::vector<Disc> discs;
  std::vector<double> top;
  for (const auto& p : a.particles) {
    discs.push_back({p.x, p.y, p.r});
    top.push_back(p.z + p.r);
  }
  GreyImage g;
  g.width = size.nx;
  g.height = size.ny;
  g.pixels.assign(static_cast<std::size_t>(size.nx) * static_cast<std::size_t>(size.ny), 0);
  if (size.nx <= 0 || size.ny <= 0) return g;
  const std::vector<std::int32_t> seen = top_view(discs, top, a.region, size.nx, size.ny);
  const double dx = a.region.length() / size.nx, dy = a.region.width / size.ny, W = a.region.width;
  // Base: a light grey. Spheres: Lambert shading under light from straight above plus some
  // ambient, so a grain is brightest at its top and dark at its rim, as in a photo.
  constexpr double base = 225.0, albedo = 150.0, ambient = 0.25;
  for (int j = 0; j < size.ny; ++j)
    for (int i = 0; i < size.nx; ++i) {
      const std::size_t at = static_cast<std::size_t>(j) * static_cast<std::size_t>(size.nx) + static_cast<std::size_t>(i);
      const std::int32_t k = seen[at];
      double v = base;
      if (k >= 0) {
        const LayerParticle& p = a.particles[static_cast<std::size_t>(k)];
        const double x = a.region.x_min + (i + 0.5) * dx - p.x;
        double y = a.region.y_min + (j + 0.5) * dy - p.y;
        if (a.region.periodic_y) y -= W * std::round(y / W);
        const double q = std::min(1.0, (x * x + y * y) / (p.r * p.r));
        v = albedo * (ambient + (1.0 - ambient) * std::sqrt(1.0 - q));
      }
      g.pixels[at] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
    }
  return g;
}

std::vector<std::uint8_t> encode_grey_png(const GreyImage& image) {
  const cv::Mat m(image.height, image.width, CV_8U, const_cast<std::uint8_t*>(image.pixels.data()));
  std::vector<std::uint8_t> png;
  cv::imencode(".png", m, png);
  return png;
}

}  // namespace jam::layer
