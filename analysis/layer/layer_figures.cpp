#include "analysis/layer/layer_figures.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/schema/number_text.hpp"

namespace jam::layer {

namespace {

using namespace plot;

constexpr double mm = 1e3, um = 1e6;
constexpr Color base_colour{225, 225, 225};

// Viridis from OpenCV's colour map, one entry per grey level.
std::vector<Color> viridis() {
  cv::Mat grey(1, 256, CV_8U);
  for (int i = 0; i < 256; ++i) grey.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
  cv::Mat lut;
  cv::applyColorMap(grey, lut, cv::COLORMAP_VIRIDIS);
  std::vector<Color> out(256);
  for (int i = 0; i < 256; ++i) {
    const cv::Vec3b c = lut.at<cv::Vec3b>(0, i);
    out[static_cast<std::size_t>(i)] = {c[2], c[1], c[0]};
  }
  return out;
}

std::pair<double, double> diameter_range(const LayerAnalysis& a) {
  double lo = a.heap_d10 ? *a.heap_d10 : 0.0, hi = a.heap_d_max ? *a.heap_d_max : 0.0;
  if (!a.class_counts.empty()) {
    lo = a.class_counts.front().diameter;
    hi = a.class_counts.back().diameter;
  }
  for (const auto& p : a.particles) {
    lo = lo > 0.0 ? std::min(lo, 2.0 * p.r) : 2.0 * p.r;
    hi = std::max(hi, 2.0 * p.r);
  }
  if (!(hi > lo)) hi = lo * 1.1 + 1e-9;
  return {lo, hi};
}

// The top view coloured by diameter, twice the display size (the figure
// shrinks it with area averaging, which smooths the disc edges).
std::vector<std::uint8_t> diameter_picture(const LayerAnalysis& a, int nx, int ny, double d_lo, double d_hi) {
  std::vector<Disc> discs;
  std::vector<double> top;
  for (const auto& p : a.particles) {
    discs.push_back({p.x, p.y, p.r});
    top.push_back(p.z + p.r);
  }
  const std::vector<std::int32_t> seen = top_view(discs, top, a.region, nx, ny);
  const std::vector<Color> cmap = viridis();
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * 3);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      // Row 0 of the picture is the top: the largest y.
      const std::int32_t k = seen[static_cast<std::size_t>(ny - 1 - j) * static_cast<std::size_t>(nx) +
                                  static_cast<std::size_t>(i)];
      Color c = base_colour;
      if (k >= 0) {
        const double d = 2.0 * a.particles[static_cast<std::size_t>(k)].r;
        const double u = std::clamp((d - d_lo) / (d_hi - d_lo), 0.0, 1.0);
        c = cmap[static_cast<std::size_t>(std::lround(u * 255.0))];
      }
      const std::size_t o = (static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i)) * 3;
      rgb[o] = c.r;
      rgb[o + 1] = c.g;
      rgb[o + 2] = c.b;
    }
  }
  return rgb;
}

// relative_height: in the same units as the other panels' (their pixel heights).
void add_colour_bar(Figure& fig, const LayerAnalysis& a, double relative_height) {
  const auto [d_lo, d_hi] = diameter_range(a);
  const std::vector<Color> cmap = viridis();
  std::vector<std::uint8_t> bar;
  for (const Color& c : cmap) bar.insert(bar.end(), {c.r, c.g, c.b});
  Axes& cb = fig.add_axes(relative_height);
  cb.image(d_lo * um, 0.0, d_hi * um, 1.0, 256, 1, bar).xlim(d_lo * um, d_hi * um).ylim(0.0, 1.0);
  cb.grid(false).yticks(false).xlabel("particle diameter [µm]");
}

std::string percent(double f) { return schema::fixed(100.0 * f, 1) + " %"; }

}  // namespace

std::pair<int, int> picture_size(const Region& r, int plot_width) {
  const int nx = std::max(50, plot_width);
  const int ny = std::max(10, static_cast<int>(std::lround(nx * r.width / r.length())));
  return {nx, ny};
}

void add_layer_picture(Axes& ax, const LayerAnalysis& a, int plot_width) {
  const auto [d_lo, d_hi] = diameter_range(a);
  const auto [nx, ny] = picture_size(a.region, plot_width);
  ax.image(a.region.x_min * mm, a.region.y_min * mm, a.region.x_max * mm, (a.region.y_min + a.region.width) * mm,
           2 * nx, 2 * ny, diameter_picture(a, 2 * nx, 2 * ny, d_lo, d_hi));
  ax.xlim(a.region.x_min * mm, a.region.x_max * mm).ylim(a.region.y_min * mm, (a.region.y_min + a.region.width) * mm);
  ax.grid(false).ylabel("y [mm]");
}

int figure_height(std::initializer_list<int> plot_heights, bool title) {
  int h = title ? 34 : 6;
  for (int p : plot_heights) h += p + 28 + 52;
  return h + 10;
}

int plot_width_of(int width) { return width - 110; }

Figure layer_figure(const LayerAnalysis& a, const std::string& title, int width) {
  const int pw = plot_width_of(width);
  const int ph = picture_size(a.region, pw).second;
  Figure fig(width, std::max(300, figure_height({ph, 40}, true)));
  fig.title(title);
  Axes& ax = fig.add_axes(static_cast<double>(ph));
  add_layer_picture(ax, a, pw);
  ax.xlabel("x [mm] (spreading direction)");
  ax.title(std::to_string(a.particle_count) + " particles on the layer, empty " +
           percent(a.patches.empty_fraction) + " (exact " + percent(a.exact.empty_fraction) + "), phi " +
           schema::fixed(a.phi * um, 1) + " µm, t = " + schema::fixed(a.time, 4) + " s");
  add_colour_bar(fig, a, 40.0);
  return fig;
}

Figure patches_figure(const LayerAnalysis& a, const std::string& title, int width) {
  const int pw = plot_width_of(width);
  const auto [nx, ny] = picture_size(a.region, pw);
  const int profile_h = 220;
  Figure fig(width, std::max(400, figure_height({ny, profile_h}, true)));
  fig.title(title);

  // The mask at display size (nearest raster pixel), outlines from OpenCV.
  const Raster& r = a.raster;
  cv::Mat mask(ny, nx, CV_8U);
  for (int j = 0; j < ny; ++j) {
    const int rj = std::min(r.ny - 1, static_cast<int>((ny - 1 - j + 0.5) * r.ny / ny));
    for (int i = 0; i < nx; ++i) {
      const int ri = std::min(r.nx - 1, static_cast<int>((i + 0.5) * r.nx / nx));
      mask.at<std::uint8_t>(j, i) = r.covered[r.index(ri, rj)] ? 0 : 255;
    }
  }
  cv::Mat picture(ny, nx, CV_8UC3, cv::Scalar(150, 150, 150));
  picture.setTo(cv::Scalar(255, 255, 255), mask);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  cv::drawContours(picture, contours, -1, cv::Scalar(0, 94, 213), 1, cv::LINE_8);  // vermillion (BGR)
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * 3);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const cv::Vec3b c = picture.at<cv::Vec3b>(j, i);
      const std::size_t o = (static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i)) * 3;
      rgb[o] = c[2];
      rgb[o + 1] = c[1];
      rgb[o + 2] = c[0];
    }
  }
  Axes& ax = fig.add_axes(static_cast<double>(ny));
  ax.image(a.region.x_min * mm, a.region.y_min * mm, a.region.x_max * mm, (a.region.y_min + a.region.width) * mm,
           nx, ny, std::move(rgb));
  ax.xlim(a.region.x_min * mm, a.region.x_max * mm).ylim(a.region.y_min * mm, (a.region.y_min + a.region.width) * mm);
  ax.grid(false).ylabel("y [mm]");
  ax.title(std::to_string(a.patches.patches.size()) + " empty patches (white, outlined), " +
           std::to_string(a.patches_larger_than_d10_disc) + " larger than a D10 disc; empty " +
           percent(a.patches.empty_fraction));
  // Label the largest patches with their row in patches.csv.
  for (std::size_t k = 0; k < std::min<std::size_t>(a.patches.patches.size(), 10); ++k) {
    const Patch& p = a.patches.patches[k];
    ax.text(p.centroid_x * mm, p.centroid_y * mm, std::to_string(k), palette::black);
  }

  Axes& prof = fig.add_axes(static_cast<double>(profile_h));
  std::vector<double> cx, ce, bx, be;
  for (int i = 0; i < r.nx; ++i) {
    cx.push_back(r.x_of(i) * mm);
    ce.push_back(100.0 * a.column_empty[static_cast<std::size_t>(i)]);
  }
  for (std::size_t b = 0; b < a.profile_x.size(); ++b) {
    const double lo = a.region.x_min + a.profile_bin * static_cast<double>(b);
    const double hi = std::min(a.region.x_max, lo + a.profile_bin);
    bx.insert(bx.end(), {lo * mm, hi * mm});
    be.insert(be.end(), {100.0 * a.profile_empty[b], 100.0 * a.profile_empty[b]});
  }
  prof.plot(cx, ce, {palette::light_grey, 1, Dash::solid}, "image column");
  prof.plot(bx, be, {palette::blue, 2, Dash::solid}, "bin of " + schema::fixed(a.profile_bin * um, 0) + " µm");
  prof.hline(100.0 * a.patches.empty_fraction, {palette::vermillion, 1, Dash::dashed}, "whole layer");
  prof.xlim(a.region.x_min * mm, a.region.x_max * mm).ylim(0.0, 100.0);
  prof.xlabel("x [mm]").ylabel("empty [%]").legend(Corner::above, 3);
  return fig;
}

Figure quality_figure(const LayerAnalysis& a, const std::string& title, int width) {
  if (!a.measures) throw std::invalid_argument("quality_figure: the layer has no measures");
  const LayerMeasures& m = *a.measures;
  const PackingField& f = m.packing;
  const int pw = plot_width_of(width);
  const int ph = picture_size(a.region, pw).second;
  Figure fig(width, std::max(500, figure_height({ph, 40, 200, 200, 200}, true)));
  fig.title(title);

  // The field: one colour per cell, viridis from 0 to the densest cell.
  double hi = 0.0;
  for (double v : f.fraction) hi = std::max(hi, v);
  if (!(hi > 0.0)) hi = 1.0;
  const std::vector<Color> cmap = viridis();
  std::vector<std::uint8_t> rgb;
  for (int j = f.ny - 1; j >= 0; --j)  // image rows top to bottom: y from the top
    for (int i = 0; i < f.nx; ++i) {
      const double v = f.fraction[static_cast<std::size_t>(j) * static_cast<std::size_t>(f.nx) + static_cast<std::size_t>(i)];
      const Color& c = cmap[static_cast<std::size_t>(std::clamp(v / hi, 0.0, 1.0) * 255.0)];
      rgb.insert(rgb.end(), {c.r, c.g, c.b});
    }
  const double y0 = a.region.y_min * mm, y1 = (a.region.y_min + a.region.width) * mm;
  Axes& field = fig.add_axes(static_cast<double>(ph));
  field.image(a.region.x_min * mm, y0, a.region.x_max * mm, y1, f.nx, f.ny, rgb);
  field.xlim(a.region.x_min * mm, a.region.x_max * mm).ylim(y0, y1).grid(false).ylabel("y [mm]");
  field.title("solid fraction in cells of " + schema::fixed(f.cell_x * um, 0) + " x " + schema::fixed(f.cell_y * um, 0) +
              " µm up to " + schema::fixed(f.height * um, 0) + " µm: mean " + schema::fixed(f.mean, 3) + ", sd " +
              schema::fixed(f.sd, 3) + ", CV " + schema::fixed_or_dash(f.cv, 2));
  std::vector<std::uint8_t> bar;
  for (const Color& c : cmap) bar.insert(bar.end(), {c.r, c.g, c.b});
  Axes& cb = fig.add_axes(40.0);
  cb.image(0.0, 0.0, hi, 1.0, 256, 1, bar).xlim(0.0, hi).ylim(0.0, 1.0);
  cb.grid(false).yticks(false).xlabel("solid fraction");

  // Along x: the mean surface height and the effective depth, then the d50 of each bin.
  std::vector<double> x, height, depth;
  for (std::size_t i = 0; i < m.surface.profile_x.size(); ++i) {
    x.push_back(m.surface.profile_x[i] * mm);
    height.push_back(m.surface.profile_mean[i] * um);
    depth.push_back(m.depth.depth[i] * um);
  }
  Axes& prof = fig.add_axes(200.0);
  prof.plot(x, height, {palette::blue, 1, Dash::solid}, "mean surface height");
  prof.plot(x, depth, {palette::vermillion, 1, Dash::solid}, "effective depth (volume per area)");
  prof.xlim(a.region.x_min * mm, a.region.x_max * mm).ylabel("[µm]").legend(Corner::best);
  prof.title("surface: Sa " + schema::fixed(m.surface.sa * um, 1) + " µm, Sq " + schema::fixed(m.surface.sq * um, 1) +
             " µm, Sz " + schema::fixed(m.surface.sz * um, 0) + " µm" +
             (m.depth.dominant_wavelength ? "; depth's strongest wavelength " + schema::fixed(*m.depth.dominant_wavelength * mm, 2) + " mm"
                                          : std::string()));
  std::vector<double> bx, d50;
  for (const SegregationRow& r : m.segregation) {
    bx.push_back(r.x * mm);
    d50.push_back(r.d50 ? *r.d50 * um : std::nan(""));
  }
  Axes& seg = fig.add_axes(200.0);
  seg.plot(bx, d50, {palette::green, 2, Dash::solid}, "layer d50 per bin");
  seg.scatter(bx, d50, {MarkerShape::circle, palette::green, 6, true});
  if (a.heap_d50) seg.hline(*a.heap_d50 * um, {palette::black, 1, Dash::dashed}, "heap d50");
  seg.xlim(a.region.x_min * mm, a.region.x_max * mm).xlabel("x [mm] (spreading direction)").ylabel("d50 [µm]").legend(Corner::best);
  seg.title("segregation along the layer: bins of " + schema::fixed(m.settings.bin * um, 0) + " µm");

  // Each reported particle's Laguerre local packing at its x.
  const LaguerrePacking& lag = m.laguerre;
  std::vector<double> lx, lp;
  for (const LaguerreCell& c : lag.cells) {
    lx.push_back(a.particles[c.sphere].x * mm);
    lp.push_back(c.local_packing);
  }
  Axes& loc = fig.add_axes(200.0);
  loc.scatter(lx, lp, {MarkerShape::circle, palette::blue, 5, true}, "one particle");
  if (lag.mean) loc.hline(*lag.mean, {palette::black, 1, Dash::dashed}, "mean");
  loc.xlim(a.region.x_min * mm, a.region.x_max * mm).ylim(0.0, 1.0).xlabel("x [mm]").ylabel("local packing");
  loc.legend(Corner::best);
  loc.title("Laguerre local packing in the slab up to " + schema::fixed(lag.height * um, 0) + " µm: " +
            std::to_string(lag.cells.size()) + " cells" +
            (lag.mean ? ", mean " + schema::fixed(*lag.mean, 3) + ", sd " + schema::fixed(*lag.sd, 3) : std::string()));
  return fig;
}

}  // namespace jam::layer
