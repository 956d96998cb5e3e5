#include "analysis/layer/layer_measures.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

#include "analysis/layer/size_distribution.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::layer {

namespace {

void require_positive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("layer measures: ") + what + ": expected a finite number > 0, got " +
                                schema::number_text(v));
}

// Per pixel: the top of the highest sphere above the base top, and the solid height of the
// spheres' vertical chords, all of it and the part between the base top and `height`.
struct Columns {
  int nx = 0, ny = 0;
  double dx = 0.0, dy = 0.0;
  std::vector<double> top, solid, solid_below;
  std::size_t at(int i, int j) const { return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i); }
};

Columns sample(std::span<const Sphere> spheres, const Region& region, const MeasureSettings& s) {
  Columns c;
  c.nx = std::max(1, static_cast<int>(std::ceil(region.length() / s.pixel)));
  c.ny = std::max(1, static_cast<int>(std::ceil(region.width / s.pixel)));
  c.dx = region.length() / c.nx;
  c.dy = region.width / c.ny;
  const std::size_t n = static_cast<std::size_t>(c.nx) * static_cast<std::size_t>(c.ny);
  c.top.assign(n, 0.0);
  c.solid.assign(n, 0.0);
  c.solid_below.assign(n, 0.0);
  for (const Sphere& p : spheres) {
    const double u = (p.x - region.x_min) / c.dx, v = (p.y - region.y_min) / c.dy;
    const int i0 = std::max(0, static_cast<int>(std::ceil(u - p.r / c.dx - 0.5)));
    const int i1 = std::min(c.nx - 1, static_cast<int>(std::floor(u + p.r / c.dx - 0.5)));
    const int j0 = static_cast<int>(std::ceil(v - p.r / c.dy - 0.5));
    const int j1 = static_cast<int>(std::floor(v + p.r / c.dy - 0.5));
    for (int j = j0; j <= j1; ++j) {
      int row = j;
      if (region.periodic_y) {
        row = ((j % c.ny) + c.ny) % c.ny;
      } else if (j < 0 || j >= c.ny) {
        continue;
      }
      const double ddy = (j + 0.5 - v) * c.dy;
      for (int i = i0; i <= i1; ++i) {
        const double ddx = (i + 0.5 - u) * c.dx;
        const double rho2 = ddx * ddx + ddy * ddy;
        if (rho2 >= p.r * p.r) continue;
        const double half = std::sqrt(p.r * p.r - rho2);
        const double top = p.z + half - s.base_top_z, bottom = p.z - half - s.base_top_z;
        const std::size_t k = c.at(i, row);
        c.top[k] = std::max(c.top[k], top);
        c.solid[k] += top - bottom;
        c.solid_below[k] += std::max(0.0, std::min(top, s.height) - std::max(bottom, 0.0));
      }
    }
  }
  return c;
}

PackingField packing_field(const Columns& c, const Region& region, const MeasureSettings& s) {
  PackingField f;
  f.nx = std::max(1, static_cast<int>(std::lround(region.length() / s.cell)));
  f.ny = std::max(1, static_cast<int>(std::lround(region.width / s.cell)));
  f.cell_x = region.length() / f.nx;
  f.cell_y = region.width / f.ny;
  f.height = s.height;
  f.fraction.assign(static_cast<std::size_t>(f.nx) * static_cast<std::size_t>(f.ny), 0.0);
  for (int j = 0; j < c.ny; ++j) {
    const int cj = std::min(f.ny - 1, static_cast<int>((j + 0.5) * c.dy / f.cell_y));
    for (int i = 0; i < c.nx; ++i) {
      const int ci = std::min(f.nx - 1, static_cast<int>((i + 0.5) * c.dx / f.cell_x));
      f.fraction[static_cast<std::size_t>(cj) * static_cast<std::size_t>(f.nx) + static_cast<std::size_t>(ci)] +=
          c.solid_below[c.at(i, j)];
    }
  }
  const double per_cell = c.dx * c.dy / (f.cell_x * f.cell_y * f.height);
  double sum = 0.0, sum2 = 0.0;
  for (double& v : f.fraction) {
    v *= per_cell;
    sum += v;
    sum2 += v * v;
  }
  const double m = static_cast<double>(f.fraction.size());
  f.mean = sum / m;
  f.sd = std::sqrt(std::max(0.0, sum2 / m - f.mean * f.mean));
  f.cv = f.mean > 0.0 ? f.sd / f.mean : schema::kNaN;
  return f;
}

SurfaceHeight surface_height(const Columns& c, const Region& region) {
  SurfaceHeight h;
  h.pixel = std::sqrt(c.dx * c.dy);
  h.nx = c.nx;
  h.ny = c.ny;
  double sum = 0.0;
  for (double t : c.top) sum += t;
  h.mean = sum / static_cast<double>(c.top.size());
  double abs_dev = 0.0, sq_dev = 0.0, lo = c.top.front(), hi = c.top.front();
  for (double t : c.top) {
    abs_dev += std::abs(t - h.mean);
    sq_dev += (t - h.mean) * (t - h.mean);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  h.sa = abs_dev / static_cast<double>(c.top.size());
  h.sq = std::sqrt(sq_dev / static_cast<double>(c.top.size()));
  h.sz = hi - lo;
  for (int i = 0; i < c.nx; ++i) {
    double col = 0.0;
    for (int j = 0; j < c.ny; ++j) col += c.top[c.at(i, j)];
    h.profile_x.push_back(region.x_min + (i + 0.5) * c.dx);
    h.profile_mean.push_back(col / c.ny);
  }
  return h;
}

// One-sided periodogram of the mean-removed depth: P_k = 2 |X_k|^2 dx / n (the Nyquist term
// once), so that sum_k P_k / L is the depth's variance (Parseval).
DepthSpectrum depth_spectrum(const Columns& c) {
  DepthSpectrum d;
  for (int i = 0; i < c.nx; ++i) {
    double col = 0.0;
    for (int j = 0; j < c.ny; ++j) col += c.solid[c.at(i, j)];
    d.depth.push_back(col / c.ny);
  }
  const int n = c.nx;
  if (n < 4) return d;
  double mean = 0.0;
  for (double v : d.depth) mean += v;
  mean /= n;
  cv::Mat signal(1, n, CV_64F);
  for (int i = 0; i < n; ++i) signal.at<double>(0, i) = d.depth[static_cast<std::size_t>(i)] - mean;
  cv::Mat spectrum;
  cv::dft(signal, spectrum, cv::DFT_COMPLEX_OUTPUT);
  double best = -1.0;
  for (int k = 1; k <= n / 2; ++k) {
    const cv::Vec2d z = spectrum.at<cv::Vec2d>(0, k);
    const double once = (z[0] * z[0] + z[1] * z[1]) * c.dx / n;
    const double p = (2 * k == n) ? once : 2.0 * once;
    d.wavelength.push_back(n * c.dx / k);
    d.power.push_back(p);
    if (p > best) {
      best = p;
      d.dominant_wavelength = d.wavelength.back();
    }
  }
  if (!(best > 0.0)) d.dominant_wavelength.reset();  // a flat layer has no waviness
  return d;
}

std::vector<SegregationRow> segregation(std::span<const Sphere> spheres, const Region& region, const MeasureSettings& s) {
  const auto bins = static_cast<std::size_t>(std::max(1.0, std::round(region.length() / s.bin)));
  const double width = region.length() / static_cast<double>(bins);
  std::vector<std::vector<double>> diameters(bins);
  for (const Sphere& p : spheres) {
    if (p.x < region.x_min || p.x > region.x_max) continue;
    const auto b = std::min(bins - 1, static_cast<std::size_t>((p.x - region.x_min) / width));
    diameters[b].push_back(2.0 * p.r);
  }
  std::vector<SegregationRow> rows(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    SegregationRow& r = rows[b];
    r.x_lo = region.x_min + width * static_cast<double>(b);
    r.x_hi = b + 1 == bins ? region.x_max : r.x_lo + width;
    r.x = 0.5 * (r.x_lo + r.x_hi);
    r.count = diameters[b].size();
    r.d50 = number_percentile(diameters[b], 0.5);
    if (s.heap_d50 && r.count > 0) {
      const auto coarse = std::count_if(diameters[b].begin(), diameters[b].end(), [&](double d) { return d > *s.heap_d50; });
      r.coarse_fraction = static_cast<double>(coarse) / static_cast<double>(r.count);
    }
    if (s.classes.size() == 0) continue;
    r.class_count = s.classes.counts(diameters[b]);
    for (std::size_t c = 0; c < s.classes.size(); ++c)
      r.class_ratio.push_back(r.count > 0 && s.heap_share[c] > 0.0
                                  ? std::optional(static_cast<double>(r.class_count[c]) / static_cast<double>(r.count) / s.heap_share[c])
                                  : std::nullopt);
  }
  return rows;
}

// The class ratio over the whole region, and its slope along x: bins weigh by their
// particle count, so a bin with a single particle (ratio 0 or 1/share) cannot tilt it.
std::vector<ClassTrend> class_trend(const std::vector<SegregationRow>& rows, const MeasureSettings& s) {
  std::vector<ClassTrend> out;
  std::size_t total = 0;
  for (const SegregationRow& r : rows) total += r.count;
  for (std::size_t c = 0; c < s.classes.size(); ++c) {
    ClassTrend t;
    t.diameter = s.classes.diameter[c];
    t.heap_share = s.heap_share[c];
    double w = 0.0, wx = 0.0, wy = 0.0;
    std::size_t used = 0;
    for (const SegregationRow& r : rows) {
      t.layer_count += r.class_count[c];
      if (!r.class_ratio[c]) continue;
      const auto n = static_cast<double>(r.count);
      w += n;
      wx += n * r.x;
      wy += n * *r.class_ratio[c];
      ++used;
    }
    if (total > 0 && t.heap_share > 0.0)
      t.ratio = static_cast<double>(t.layer_count) / static_cast<double>(total) / t.heap_share;
    if (used >= 2) {
      const double mx = wx / w, my = wy / w;
      double sxx = 0.0, sxy = 0.0;
      for (const SegregationRow& r : rows) {
        if (!r.class_ratio[c]) continue;
        const auto n = static_cast<double>(r.count);
        sxx += n * (r.x - mx) * (r.x - mx);
        sxy += n * (r.x - mx) * (*r.class_ratio[c] - my);
      }
      if (sxx > 0.0) t.ratio_slope = sxy / sxx;
    }
    out.push_back(t);
  }
  return out;
}

}  // namespace

LayerMeasures layer_measures(std::span<const Sphere> spheres, const Region& region, const MeasureSettings& s) {
  require_positive(s.pixel, "pixel");
  require_positive(s.cell, "cell");
  require_positive(s.height, "height");
  require_positive(s.bin, "bin");
  if (!(region.area() > 0.0)) throw std::invalid_argument("layer measures: expected a region with area");
  if (s.heap_share.size() != s.classes.size())
    throw std::invalid_argument("layer measures: expected one heap share per size class, got " +
                                std::to_string(s.heap_share.size()) + " for " + std::to_string(s.classes.size()));
  LayerMeasures m;
  m.settings = s;
  const Columns c = sample(spheres, region, s);
  m.packing = packing_field(c, region, s);
  m.surface = surface_height(c, region);
  m.depth = depth_spectrum(c);
  m.segregation = segregation(spheres, region, s);
  m.class_trend = class_trend(m.segregation, s);
  m.laguerre = laguerre_packing(spheres, region, s.base_top_z, s.height);
  return m;
}

}  // namespace jam::layer
