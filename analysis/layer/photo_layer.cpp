#include "analysis/layer/photo_layer.hpp"

#include <Eigen/Dense>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "sim/schema/errors.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::layer {

namespace {

using schema::general;

// The element at size / 2 of v once sorted (the upper median), reordering v; v not empty.
template <class T>
T upper_median(std::vector<T>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The upper median of v and 1.4826 x the upper median of |v - it| (a Gaussian's sigma),
// reordering v; v not empty.
std::pair<float, double> median_and_mad_sigma(std::vector<float>& v) {
  const float med = upper_median(v);
  for (float& x : v) x = std::abs(x - med);
  return {med, 1.4826 * static_cast<double>(upper_median(v))};
}

// Otsu's level of an 8-bit image and the share of its variance between the two classes
// (1: two spikes, 2/pi for one Gaussian cut in two).
struct Otsu {
  double level = 0.0, separability = 0.0;
};

Otsu otsu(const cv::Mat& grey) {
  std::array<double, 256> hist{};
  for (int j = 0; j < grey.rows; ++j) {
    const auto* row = grey.ptr<std::uint8_t>(j);
    for (int i = 0; i < grey.cols; ++i) hist[row[i]] += 1.0;
  }
  const double n = static_cast<double>(grey.total());
  double mean = 0.0, total_var = 0.0;
  for (int g = 0; g < 256; ++g) mean += g * hist[static_cast<std::size_t>(g)] / n;
  for (int g = 0; g < 256; ++g) total_var += (g - mean) * (g - mean) * hist[static_cast<std::size_t>(g)] / n;
  Otsu best;
  double w0 = 0.0, s0 = 0.0, best_between = -1.0;
  for (int t = 0; t < 255; ++t) {
    w0 += hist[static_cast<std::size_t>(t)] / n;
    s0 += t * hist[static_cast<std::size_t>(t)] / n;
    const double w1 = 1.0 - w0;
    if (w0 <= 0.0 || w1 <= 0.0) continue;
    const double m0 = s0 / w0, m1 = (mean - s0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best_between) {
      best_between = between;
      best.level = t;
    }
  }
  best.separability = total_var > 0.0 ? std::max(0.0, best_between) / total_var : 0.0;
  return best;
}

// Particles (dark after the inversion of light ones) are the pixels at or below the level.
cv::Mat particles_at_or_below(const cv::Mat& grey, double level) {
  cv::Mat mask;
  cv::threshold(grey, mask, level, 255, cv::THRESH_BINARY_INV);
  return mask;
}

struct FlatField {
  cv::Mat flattened;  // 8-bit, the light divided out
  cv::Mat mask;       // particles of the flattened image
  Otsu otsu;
  double range = 1.0;
  int iterations = 0;
};

// log I = c0 + c1 u + c2 v + c3 u^2 + c4 uv + c5 v^2 + c6 [particle], u, v in [-1, 1]:
// the light is the surface, the particles' darker reflectance the offset. Fitted over both
// phases, so it needs no clean view of the base anywhere.
FlatField flat_field(const cv::Mat& grey, cv::Mat mask) {
  const int w = grey.cols, h = grey.rows;
  const double n = static_cast<double>(w) * h;
  const int stride = std::max(1, static_cast<int>(std::sqrt(n / 200000.0)));
  cv::Mat logi;
  grey.convertTo(logi, CV_64F);
  cv::log(logi + 1.0, logi);
  FlatField out;
  auto terms = [&](int i, int j, double* t) {
    const double u = w > 1 ? 2.0 * i / (w - 1) - 1.0 : 0.0, v = h > 1 ? 2.0 * j / (h - 1) - 1.0 : 0.0;
    t[0] = u;
    t[1] = v;
    t[2] = u * u;
    t[3] = u * v;
    t[4] = v * v;
  };
  for (int it = 1; it <= 12; ++it) {
    Eigen::Matrix<double, 7, 7> ata = Eigen::Matrix<double, 7, 7>::Zero();
    Eigen::Matrix<double, 7, 1> atb = Eigen::Matrix<double, 7, 1>::Zero();
    for (int j = 0; j < h; j += stride) {
      const auto* lrow = logi.ptr<double>(j);
      const auto* mrow = mask.ptr<std::uint8_t>(j);
      for (int i = 0; i < w; i += stride) {
        Eigen::Matrix<double, 7, 1> a;
        double t[5];
        terms(i, j, t);
        a << 1.0, t[0], t[1], t[2], t[3], t[4], mrow[i] ? 1.0 : 0.0;
        ata.noalias() += a * a.transpose();
        atb.noalias() += a * lrow[i];
      }
    }
    const Eigen::Matrix<double, 7, 1> c = ata.ldlt().solve(atb);
    cv::Mat light(h, w, CV_64F);
    double lo = 1e300, hi = -1e300;
    for (int j = 0; j < h; ++j) {
      auto* row = light.ptr<double>(j);
      for (int i = 0; i < w; ++i) {
        double t[5];
        terms(i, j, t);
        row[i] = std::exp(c[1] * t[0] + c[2] * t[1] + c[3] * t[2] + c[4] * t[3] + c[5] * t[4]);
        lo = std::min(lo, row[i]);
        hi = std::max(hi, row[i]);
      }
    }
    cv::Mat flat;
    grey.convertTo(flat, CV_64F);
    flat = (flat + 1.0) / light;
    // Back to 8 bits over the range the base and particles span (the extreme 0.1 % clipped).
    cv::Mat flat32;
    flat.convertTo(flat32, CV_32F);
    std::vector<float> values(flat32.begin<float>(), flat32.end<float>());
    const auto at = [&](double q) {
      auto k = values.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(values.size() - 1));
      std::nth_element(values.begin(), k, values.end());
      return static_cast<double>(*k);
    };
    const double f_lo = at(0.001), f_hi = at(0.999);
    const double scale = f_hi > f_lo ? 255.0 / (f_hi - f_lo) : 1.0;
    cv::Mat flat8;
    flat.convertTo(flat8, CV_8U, scale, -f_lo * scale);
    const Otsu o = otsu(flat8);
    cv::Mat next = particles_at_or_below(flat8, o.level);
    const double changed = static_cast<double>(cv::countNonZero(next != mask));
    mask = next;
    out = FlatField{flat8, mask, o, hi / lo, it};
    if (changed <= 1e-4 * n) break;
  }
  return out;
}

// A first guess of the particles that needs no global level: the light taken as the
// brightest grey of each of 8 x 8 tiles (its 90th percentile: base, where a tile shows any),
// a quadratic surface fitted to their logarithms, and Otsu's classes of the image divided by
// it. Under light falling by half across a sparse layer one global level puts the whole
// dark side's base among the particles, and the flat field's iteration cannot recover from
// that start; from this one it can.
cv::Mat tile_light_mask(const cv::Mat& grey) {
  constexpr int tiles = 8;
  const int w = grey.cols, h = grey.rows;
  Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
  const auto terms = [&](double x, double y) {
    const double u = w > 1 ? 2.0 * x / (w - 1) - 1.0 : 0.0, v = h > 1 ? 2.0 * y / (h - 1) - 1.0 : 0.0;
    Eigen::Matrix<double, 6, 1> a;
    a << 1.0, u, v, u * u, u * v, v * v;
    return a;
  };
  for (int ty = 0; ty < tiles; ++ty)
    for (int tx = 0; tx < tiles; ++tx) {
      const int x0 = tx * w / tiles, x1 = (tx + 1) * w / tiles, y0 = ty * h / tiles, y1 = (ty + 1) * h / tiles;
      if (x1 <= x0 || y1 <= y0) continue;
      const cv::Mat tile = grey(cv::Rect(x0, y0, x1 - x0, y1 - y0));
      std::vector<std::uint8_t> v;
      for (int j = 0; j < tile.rows; ++j) v.insert(v.end(), tile.ptr<std::uint8_t>(j), tile.ptr<std::uint8_t>(j) + tile.cols);
      auto k = v.begin() + static_cast<std::ptrdiff_t>(0.9 * static_cast<double>(v.size() - 1));
      std::nth_element(v.begin(), k, v.end());
      const Eigen::Matrix<double, 6, 1> a = terms(0.5 * (x0 + x1 - 1), 0.5 * (y0 + y1 - 1));
      ata.noalias() += a * a.transpose();
      atb.noalias() += a * std::log(static_cast<double>(*k) + 1.0);
    }
  const Eigen::Matrix<double, 6, 1> c = ata.ldlt().solve(atb);
  cv::Mat flat(h, w, CV_32F);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      flat.at<float>(j, i) = static_cast<float>((grey.at<std::uint8_t>(j, i) + 1.0) / std::exp(terms(i, j).dot(c)));
  cv::Mat flat8;
  cv::normalize(flat, flat8, 0, 255, cv::NORM_MINMAX, CV_8U);
  return particles_at_or_below(flat8, otsu(flat8).level);
}

// The grey level of the phase boundary itself: along the boundary of Otsu's classes, the
// midpoint between the darkest and brightest grey within 2 px (the two sides of the edge),
// and the median of those midpoints. A pixel the edge cuts in half (anti-aliasing, blur)
// sits half-way between its two sides, so this level keeps each grain's area, where Otsu's
// level (pulled towards the middle of the grains' grey, not their rims) shrinks the base.
// The pixels along the class boundary: those whose 3x3 neighbourhood holds both classes.
cv::Mat boundary_band(const cv::Mat& mask) {
  const cv::Mat k3 = cv::Mat::ones(3, 3, CV_8U);
  cv::Mat grown, shrunk;
  cv::dilate(mask, grown, k3);
  cv::erode(mask, shrunk, k3);
  return grown != shrunk;
}

std::optional<double> edge_level(const cv::Mat& grey, const cv::Mat& band) {
  const cv::Mat k5 = cv::Mat::ones(5, 5, CV_8U);
  cv::Mat lo, hi;
  cv::erode(grey, lo, k5);
  cv::dilate(grey, hi, k5);
  std::vector<float> mids;
  for (int j = 0; j < grey.rows; ++j) {
    const auto* b = band.ptr<std::uint8_t>(j);
    const auto* l = lo.ptr<std::uint8_t>(j);
    const auto* h = hi.ptr<std::uint8_t>(j);
    for (int i = 0; i < grey.cols; ++i)
      if (b[i]) mids.push_back(0.5f * (static_cast<float>(l[i]) + static_cast<float>(h[i])));
  }
  if (mids.empty()) return std::nullopt;
  return static_cast<double>(upper_median(mids));
}

// Only the pixels along the class boundary move to the edge's level: the grains' insides
// and the open base keep Otsu's classes (a grain lit brighter at its top than its edge's
// midpoint stays a grain).
void refine_edges(const cv::Mat& grey, const cv::Mat& band, cv::Mat& mask, double level) {
  for (int j = 0; j < grey.rows; ++j) {
    const auto* g = grey.ptr<std::uint8_t>(j);
    const auto* b = band.ptr<std::uint8_t>(j);
    auto* m = mask.ptr<std::uint8_t>(j);
    for (int i = 0; i < grey.cols; ++i)
      if (b[i]) m[i] = g[i] <= level ? 255 : 0;
  }
}

// The steepest central-difference slope, per unit step, of a unit step edge blurred by a
// Gaussian of `sigma` px and then averaged over 1 px (the sensor's pixel), averaged over
// where the edge falls within a pixel. The box integral of the normal CDF has the closed
// form sigma [F(b / sigma) - F(a / sigma)], F(u) = u Phi(u) + phi(u). It falls from 1/2 (a
// sharp edge) towards 1 / (sigma sqrt(2 pi)).
double box_blur_slope(double sigma) {
  const auto pixel = [sigma](double k, double x0) {
    const double a = k - 0.5 - x0, b = k + 0.5 - x0;
    if (sigma < 1e-6) return std::clamp(b, 0.0, 1.0);
    const auto F = [](double u) {
      return u * 0.5 * std::erfc(-u / std::numbers::sqrt2) + std::exp(-0.5 * u * u) / std::sqrt(2.0 * std::numbers::pi);
    };
    return sigma * (F(b / sigma) - F(a / sigma));
  };
  constexpr int offsets = 16;
  double sum = 0.0;
  for (int o = 0; o < offsets; ++o) {
    const double x0 = (o + 0.5) / offsets;
    double best = 0.0;
    for (int k = -2; k <= 3; ++k) best = std::max(best, 0.5 * (pixel(k + 1, x0) - pixel(k - 1, x0)));
    sum += best;
  }
  return sum / offsets;
}

// The blur of the edges along the class boundary `band`: at each band pixel, the steepest
// Sobel slope within 1 px over the grey step between the two sides (the extremes within
// `reach` px), whose median is inverted through box_blur_slope. Edges with less than half
// the median step are another edge's shoulder or a grain's shading, and left out.
struct BlurFound {
  std::optional<double> sigma;
  std::size_t edges = 0;
};

BlurFound blur_from_edges(const cv::Mat& grey, const cv::Mat& band) {
  constexpr int reach = 6;  // px: both plateaus of an edge up to sigma = 2 lie within it
  cv::Mat f, gx, gy, slope, peak, lo, hi;
  grey.convertTo(f, CV_32F);
  cv::Sobel(f, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(f, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  cv::magnitude(gx, gy, slope);
  cv::dilate(slope, peak, cv::Mat::ones(3, 3, CV_8U));
  // The two sides from a 3x3 median of the image: noise would widen its bare extremes.
  cv::Mat median8, median;
  cv::medianBlur(grey, median8, 3);
  median8.convertTo(median, CV_32F);
  const cv::Mat window = cv::Mat::ones(2 * reach + 1, 2 * reach + 1, CV_8U);
  cv::erode(median, lo, window);
  cv::dilate(median, hi, window);
  std::vector<float> steps;
  for (int j = 0; j < grey.rows; ++j) {
    const auto* b = band.ptr<std::uint8_t>(j);
    for (int i = 0; i < grey.cols; ++i)
      if (b[i]) steps.push_back(hi.at<float>(j, i) - lo.at<float>(j, i));
  }
  BlurFound out;
  if (steps.empty()) return out;
  std::vector<float> sorted = steps;
  const float min_step = 0.5f * upper_median(sorted);
  std::vector<double> ratios;
  for (int j = 0; j < grey.rows; ++j) {
    const auto* b = band.ptr<std::uint8_t>(j);
    for (int i = 0; i < grey.cols; ++i) {
      if (!b[i]) continue;
      const float step = hi.at<float>(j, i) - lo.at<float>(j, i);
      if (step > 0.0f && step >= min_step) ratios.push_back(peak.at<float>(j, i) / step);
    }
  }
  if (ratios.empty()) return out;
  out.edges = ratios.size();
  const double r = upper_median(ratios);
  // box_blur_slope falls monotonically; bisect for the sigma that gives the median slope.
  double a = 0.0, z = 20.0;
  if (r >= box_blur_slope(0.0)) {
    out.sigma = 0.0;
    return out;
  }
  for (int it = 0; it < 60; ++it) {
    const double m = 0.5 * (a + z);
    (box_blur_slope(m) > r ? a : z) = m;
  }
  out.sigma = 0.5 * (a + z);
  return out;
}

// The open base's grey: the median and the noise (1.4826 x the median absolute deviation)
// of the base more than `clear` px from any grain. The base is flat, so what varies there is
// noise, JPEG's blocks included; the noise is at least the 8-bit rounding's 1/sqrt 12.
// None when fewer than 100 such pixels are left (a dense layer).
struct BaseGrey {
  double median = 0.0, noise = 0.0;
};

std::optional<BaseGrey> open_base_grey(const cv::Mat& grey, const cv::Mat& mask, int clear) {
  cv::Mat base = mask == 0, inner;
  cv::erode(base, inner, cv::Mat::ones(2 * clear + 1, 2 * clear + 1, CV_8U));
  std::vector<float> v;
  for (int j = 0; j < grey.rows; ++j)
    for (int i = 0; i < grey.cols; ++i)
      if (inner.at<std::uint8_t>(j, i)) v.push_back(grey.at<std::uint8_t>(j, i));
  if (v.size() < 100) return std::nullopt;
  const auto [median, sigma] = median_and_mad_sigma(v);
  return BaseGrey{median, std::max(1.0 / std::sqrt(12.0), sigma)};
}

// Wiener deconvolution by a Gaussian of `sigma` px: W = H / (H^2 + K), H = exp(-2 pi^2
// sigma^2 |f|^2), K = noise^2 / the image's variance. Mirrored at its edges first, so the
// DFT's wrap-around sees no step there.
cv::Mat wiener_deblur(const cv::Mat& grey, double sigma, double noise) {
  const int pad = static_cast<int>(std::ceil(4.0 * sigma)) + 2;
  cv::Mat f, padded;
  grey.convertTo(f, CV_32F);
  cv::copyMakeBorder(f, padded, pad, pad, pad, pad, cv::BORDER_REFLECT);
  cv::Scalar mean, sd;
  cv::meanStdDev(padded, mean, sd);
  padded -= mean[0];
  const double k = noise * noise / std::max(1e-9, sd[0] * sd[0]);
  cv::Mat spectrum;
  cv::dft(padded, spectrum, cv::DFT_COMPLEX_OUTPUT);
  const int rows = spectrum.rows, cols = spectrum.cols;
  const double c = 2.0 * std::numbers::pi * std::numbers::pi * sigma * sigma;
  for (int j = 0; j < rows; ++j) {
    const double fy = (j <= rows / 2 ? j : j - rows) / static_cast<double>(rows);
    auto* row = spectrum.ptr<cv::Vec2f>(j);
    for (int i = 0; i < cols; ++i) {
      const double fx = (i <= cols / 2 ? i : i - cols) / static_cast<double>(cols);
      const double h = std::exp(-c * (fx * fx + fy * fy));
      row[i] *= static_cast<float>(h / (h * h + k));
    }
  }
  cv::Mat back, out;
  cv::idft(spectrum, back, cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  back += mean[0];
  back(cv::Rect(pad, pad, grey.cols, grey.rows)).convertTo(out, CV_8U);
  return out;
}

struct Specks {
  std::size_t removed = 0, kept = 0;
};


// The noise of the open base in raw grey levels under any light: the median over tiles of
// 32 x 32 px of each tile's 1.4826 x MAD of its open base (more than `clear` px from a grain),
// so a light that varies across the photo does not count as noise. 0 with no tile of at least
// 64 such pixels.
double tiled_base_noise(const cv::Mat& grey, const cv::Mat& mask, int clear) {
  constexpr int tile = 32;
  cv::Mat base = mask == 0, inner;
  cv::erode(base, inner, cv::Mat::ones(2 * clear + 1, 2 * clear + 1, CV_8U));
  std::vector<double> mads;
  std::vector<float> v;
  for (int y0 = 0; y0 < grey.rows; y0 += tile)
    for (int x0 = 0; x0 < grey.cols; x0 += tile) {
      v.clear();
      for (int j = y0; j < std::min(grey.rows, y0 + tile); ++j)
        for (int i = x0; i < std::min(grey.cols, x0 + tile); ++i)
          if (inner.at<std::uint8_t>(j, i)) v.push_back(grey.at<std::uint8_t>(j, i));
      if (v.size() >= 64) mads.push_back(median_and_mad_sigma(v).second);
    }
  return mads.empty() ? 0.0 : upper_median(mads);
}

// Components of `phase` (255) smaller than `min_pixels` become the other phase, except
// those whose brightest grey in `grey` lies in `keep` (inclusive): there, small empty
// components that look like the open base (real patches between grains) stay.
Specks remove_specks(cv::Mat& mask, bool phase_is_particles, double min_pixels, const cv::Mat& grey,
                     std::optional<std::pair<double, double>> keep) {
  cv::Mat phase = phase_is_particles ? mask.clone() : (mask == 0);
  cv::Mat labels, stats, centroids;
  // Empty patches are 4-connected (empty_patches.hpp), so particles are 8-connected.
  const int n = cv::connectedComponentsWithStats(phase, labels, stats, centroids, phase_is_particles ? 8 : 4, CV_32S);
  std::vector<int> brightest(static_cast<std::size_t>(n), -1);
  if (keep)
    for (int j = 0; j < mask.rows; ++j) {
      const int* lrow = labels.ptr<int>(j);
      const auto* g = grey.ptr<std::uint8_t>(j);
      for (int i = 0; i < mask.cols; ++i) {
        int& b = brightest[static_cast<std::size_t>(lrow[i])];
        b = std::max(b, static_cast<int>(g[i]));
      }
    }
  std::vector<std::uint8_t> small(static_cast<std::size_t>(n), 0);
  Specks out;
  for (int c = 1; c < n; ++c) {
    if (stats.at<int>(c, cv::CC_STAT_AREA) >= min_pixels) continue;
    const int b = brightest[static_cast<std::size_t>(c)];
    if (keep && b >= keep->first && b <= keep->second) {
      ++out.kept;
      continue;
    }
    small[static_cast<std::size_t>(c)] = 1;
    ++out.removed;
  }
  if (out.removed == 0) return out;
  for (int j = 0; j < mask.rows; ++j) {
    const int* lrow = labels.ptr<int>(j);
    auto* mrow = mask.ptr<std::uint8_t>(j);
    for (int i = 0; i < mask.cols; ++i)
      if (small[static_cast<std::size_t>(lrow[i])]) mrow[i] = phase_is_particles ? 0 : 255;
  }
  return out;
}

// Twice the area-weighted median inscribed radius of the grains [px]: the distance-transform maxima of
// the particle phase, largest first, each kept only when it lies outside the inscribed
// discs of those kept before (the ridge between two overlapping grains is a maximum of its
// 3x3 neighbourhood too, but it lies inside a grain already counted).
std::pair<double, std::size_t> particle_diameter_px(const cv::Mat& mask) {
  cv::Mat dist, grown;
  cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::dilate(dist, grown, cv::Mat::ones(3, 3, CV_8U));
  struct Max {
    float r;
    int i, j;
  };
  std::vector<Max> candidates;
  for (int j = 0; j < dist.rows; ++j) {
    const auto* d = dist.ptr<float>(j);
    const auto* g = grown.ptr<float>(j);
    for (int i = 0; i < dist.cols; ++i)
      if (d[i] >= 1.0f && d[i] >= g[i]) candidates.push_back({d[i], i, j});
  }
  std::stable_sort(candidates.begin(), candidates.end(), [](const Max& a, const Max& b) { return a.r > b.r; });
  // Kept centres on a grid of cells as wide as the largest radius: a candidate is checked
  // against the kept centres of the 3x3 cells around it.
  const double cell = candidates.empty() ? 1.0 : std::max(1.0, static_cast<double>(candidates.front().r));
  const int cx = static_cast<int>(mask.cols / cell) + 1, cy = static_cast<int>(mask.rows / cell) + 1;
  std::vector<std::vector<Max>> grid(static_cast<std::size_t>(cx) * static_cast<std::size_t>(cy));
  std::vector<float> radii;
  for (const Max& c : candidates) {
    const int gi = static_cast<int>(c.i / cell), gj = static_cast<int>(c.j / cell);
    bool inside = false;
    for (int b = std::max(0, gj - 1); b <= std::min(cy - 1, gj + 1) && !inside; ++b)
      for (int a = std::max(0, gi - 1); a <= std::min(cx - 1, gi + 1) && !inside; ++a)
        for (const Max& k : grid[static_cast<std::size_t>(b) * cx + a]) {
          const double di = c.i - k.i, dj = c.j - k.j;
          if (di * di + dj * dj < static_cast<double>(k.r) * k.r) {
            inside = true;
            break;
          }
        }
    if (inside) continue;
    grid[static_cast<std::size_t>(gj) * cx + gi].push_back(c);
    radii.push_back(c.r);
  }
  if (radii.empty()) return {0.0, 0};
  // The median by covered area (weights r^2): a few hundred specks of dust cannot pull it
  // down to their size, as they would pull a median by number.
  std::sort(radii.begin(), radii.end());
  double total = 0.0;
  for (const float r : radii) total += static_cast<double>(r) * r;
  double below = 0.0;
  for (const float r : radii) {
    below += static_cast<double>(r) * r;
    if (below >= 0.5 * total) return {2.0 * static_cast<double>(r), radii.size()};
  }
  return {2.0 * static_cast<double>(radii.back()), radii.size()};
}

}  // namespace

const char* photo_threshold_name(PhotoThreshold t) {
  return t == PhotoThreshold::automatic ? "auto" : t == PhotoThreshold::otsu ? "otsu" : "flat_field";
}

GreyImage read_grey_image(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path)) throw IoError(path.string() + ": no such image file");
  const cv::Mat m = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (m.empty())
    throw IoError(path.string() + ": not an image OpenCV can read (expected PNG, JPEG, TIFF, BMP, ...)");
  GreyImage g;
  g.width = m.cols;
  g.height = m.rows;
  g.pixels.resize(m.total());
  for (int j = 0; j < m.rows; ++j) std::copy_n(m.ptr<std::uint8_t>(j), m.cols, g.pixels.data() + static_cast<std::size_t>(j) * m.cols);
  return g;
}

PhotoLayer analyse_photo(const GreyImage& image, const PhotoParams& params, const std::string& source) {
  if (!(std::isfinite(params.pixel_size) && params.pixel_size > 0.0))
    throw std::invalid_argument("--pixel-size: expected a finite length > 0 [m], got " + general(params.pixel_size));
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height))
    throw IoError(source + ": an empty image");
  std::array<int, 4> roi{0, 0, image.width, image.height};
  if (params.roi) {
    roi = *params.roi;
    if (roi[0] < 0 || roi[1] < 0 || roi[2] > image.width || roi[3] > image.height || roi[0] >= roi[2] ||
        roi[1] >= roi[3])
      throw std::invalid_argument("--roi: expected X0,Y0,X1,Y1 with 0 <= X0 < X1 <= " + std::to_string(image.width) +
                                  " and 0 <= Y0 < Y1 <= " + std::to_string(image.height) + " (the image's pixels), got " +
                                  std::to_string(roi[0]) + "," + std::to_string(roi[1]) + "," +
                                  std::to_string(roi[2]) + "," + std::to_string(roi[3]));
  }
  if (params.speck_size && !(std::isfinite(*params.speck_size) && *params.speck_size >= 0.0))
    throw std::invalid_argument("--speck-size: expected a finite length >= 0 [m], got " + general(*params.speck_size));
  if (params.blur_sigma && !(std::isfinite(*params.blur_sigma) && *params.blur_sigma >= 0.0 && *params.blur_sigma <= 20.0))
    throw std::invalid_argument("--blur-sigma: expected a width in [0, 20] px (0: no deconvolution), got " +
                                general(*params.blur_sigma));
  if (!(std::isfinite(params.level_shift) && std::abs(params.level_shift) <= 0.5))
    throw std::invalid_argument("level shift: expected a fraction in [-0.5, 0.5], got " + general(params.level_shift));
  if (params.profile_bin && !(std::isfinite(*params.profile_bin) && *params.profile_bin > 0.0))
    throw std::invalid_argument("--profile-bin: expected a finite length > 0 [m], got " + general(*params.profile_bin));

  const cv::Mat whole(image.height, image.width, CV_8U, const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat grey = whole(cv::Rect(roi[0], roi[1], roi[2] - roi[0], roi[3] - roi[1])).clone();
  if (!params.particles_dark) grey = 255 - grey;

  double g_min = 0.0, g_max = 0.0;
  cv::minMaxLoc(grey, &g_min, &g_max);
  if (g_max - g_min < 1.0)
    throw IoError(source + ": no contrast: every pixel of the region has grey level " + general(g_min));

  PhotoLayer out;
  out.source = source;
  out.image_width = image.width;
  out.image_height = image.height;
  out.roi = roi;

  const Otsu raw = otsu(grey);
  cv::Mat mask = particles_at_or_below(grey, raw.level);
  out.separability_grey = raw.separability;
  out.threshold_grey = raw.level;
  out.threshold_used = PhotoThreshold::otsu;
  cv::Mat flat8, measured;  // measured: the image the classes were finally taken from
  if (params.threshold != PhotoThreshold::otsu) {
    // Two starts for the flat field's iteration, the raw classes and the tiles' light; the
    // one whose classes end better separated is kept.
    const FlatField from_raw = flat_field(grey, mask);
    const FlatField from_tiles = flat_field(grey, tile_light_mask(grey));
    const FlatField& ff = from_tiles.otsu.separability > from_raw.otsu.separability ? from_tiles : from_raw;
    out.separability_flat = ff.otsu.separability;
    out.illumination_range = ff.range;
    out.flat_field_iterations = ff.iterations;
    if (params.threshold == PhotoThreshold::flat_field || ff.otsu.separability > raw.separability) {
      mask = ff.mask;
      flat8 = ff.flattened;
      out.threshold_grey = ff.otsu.level;
      out.threshold_used = PhotoThreshold::flat_field;
    }
  }
  {
    const cv::Mat& thresholded = out.threshold_used == PhotoThreshold::flat_field ? flat8 : grey;
    measured = thresholded;
    out.threshold_otsu = out.threshold_grey;
    const cv::Mat band = boundary_band(mask);
    if (const auto edge = edge_level(thresholded, band)) {
      out.threshold_grey = *edge;
      refine_edges(thresholded, band, mask, *edge);
    }
    const BlurFound blur = blur_from_edges(thresholded, band);
    out.blur_sigma_found = blur.sigma;
    out.blur_edges = blur.edges;
    // Found: deconvolved from half a pixel (below it the pixel's own averaging dominates)
    // up to 3 px (the steps are measured within 6 px: a wider blur is beyond what they
    // see). Given: as given, 0 for none.
    const double found = blur.sigma.value_or(0.0);
    const double sigma = params.blur_sigma ? *params.blur_sigma : (found >= 0.5 && found <= 3.0 ? found : 0.0);
    if (sigma > 0.0) {
      out.blur_sigma_used = sigma;
      const auto base = open_base_grey(thresholded, mask, static_cast<int>(std::ceil(3.0 * sigma)) + 2);
      const cv::Mat sharp =
          wiener_deblur(thresholded, sigma, base.value_or(BaseGrey{0.0, 1.0 / std::sqrt(12.0)}).noise);
      measured = sharp;
      const Otsu sharp_otsu = otsu(sharp);
      out.threshold_otsu = out.threshold_grey = sharp_otsu.level;
      mask = particles_at_or_below(sharp, sharp_otsu.level);
      const cv::Mat b2 = boundary_band(mask);
      if (const auto edge = edge_level(sharp, b2)) {
        out.threshold_grey = *edge;
        refine_edges(sharp, b2, mask, *edge);
      }
    }
  }
  out.base_noise_grey = tiled_base_noise(grey, mask, 3);
  if (params.level_shift != 0.0) {
    // The medians of the open base and of the grains' insides (more than 2 px from the base)
    // set the grey scale of the shift, so that a shift found on another photo applies here.
    const auto base = open_base_grey(measured, mask, 2);
    cv::Mat inner;
    cv::erode(mask, inner, cv::Mat::ones(5, 5, CV_8U));
    std::vector<float> g;
    for (int j = 0; j < measured.rows; ++j)
      for (int i = 0; i < measured.cols; ++i)
        if (inner.at<std::uint8_t>(j, i)) g.push_back(measured.at<std::uint8_t>(j, i));
    if (!base || g.size() < 100)
      throw std::invalid_argument(source + ": a level shift needs at least 100 pixels of open base (more than 2 px from "
                                  "any grain) and of grain inside, to set its grey scale; found " +
                                  std::string(base ? "enough base" : "too little base") + " and " +
                                  std::to_string(g.size()) + " grain pixels");
    out.level_shift_grey = params.level_shift * (base->median - static_cast<double>(upper_median(g)));
    out.threshold_grey += out.level_shift_grey;
    refine_edges(measured, boundary_band(mask), mask, out.threshold_grey);
  }
  // Two equal classes D apart under noise sigma put D^2 / (D^2 + 4 sigma^2) of the variance
  // between them: 0.7 is D = 3 sigma, below which a pixel's class is a guess (a single
  // Gaussian cut in two gives 2/pi = 0.64).
  const double separability = std::max(out.separability_grey, out.separability_flat);
  if (separability < 0.7)
    throw IoError(source + ": no contrast: the grey levels do not fall into particles and base (Otsu's between-class "
                  "share of the variance " + general(separability) + ", below 0.7: classes less than 3 noise sigmas apart)");

  const auto [diameter_px, maxima] = particle_diameter_px(mask);
  out.particle_diameter = diameter_px * params.pixel_size;
  out.particle_maxima = maxima;
  out.speck_size = params.speck_size.value_or(0.25 * out.particle_diameter);
  const double speck_px = out.speck_size / params.pixel_size;
  const double speck_pixels = std::numbers::pi * 0.25 * speck_px * speck_px;
  // A small empty component whose brightest pixel stands 5 noise sigmas above the level and
  // is no brighter than the open base (5 sigmas above its median) is a patch between grains
  // and stays: at 90 % cover the grain size found is that of clumps, and its quarter (the
  // speck disc) is larger than many real patches, which were filled (1 point of empty area).
  // Components at the level (noise) or brighter than the base (highlights on a grain) go.
  // A --speck-size that was given removes every component below it.
  std::optional<std::pair<double, double>> looks_like_base;
  if (const auto base = params.speck_size ? std::nullopt : open_base_grey(measured, mask, 2))
    looks_like_base = std::pair{out.threshold_grey + 5.0 * base->noise, base->median + 5.0 * base->noise};
  const Specks empty_specks = remove_specks(mask, false, speck_pixels, measured, looks_like_base);
  out.specks_filled = empty_specks.removed;
  out.small_patches_kept = empty_specks.kept;
  out.specks_cleared = remove_specks(mask, true, speck_pixels, measured, std::nullopt).removed;

  Raster& r = out.raster;
  r.region.x_min = roi[0] * params.pixel_size;
  r.region.x_max = roi[2] * params.pixel_size;
  r.region.y_min = roi[1] * params.pixel_size;
  r.region.width = (roi[3] - roi[1]) * params.pixel_size;
  r.region.periodic_y = false;
  r.nx = mask.cols;
  r.ny = mask.rows;
  r.dx = r.dy = params.pixel_size;
  r.covered.resize(mask.total());
  for (int j = 0; j < mask.rows; ++j) {
    const auto* row = mask.ptr<std::uint8_t>(j);
    for (int i = 0; i < mask.cols; ++i) r.covered[r.index(i, j)] = row[i] ? 1 : 0;
  }
  out.patches = find_empty_patches(r);

  out.profile_bin = params.profile_bin.value_or(out.particle_diameter > 0.0 ? 2.0 * out.particle_diameter
                                                                             : r.region.length() / 20.0);
  const int per_bin = std::max(1, static_cast<int>(std::lround(out.profile_bin / params.pixel_size)));
  for (int i0 = 0; i0 < r.nx; i0 += per_bin) {
    const int i1 = std::min(r.nx, i0 + per_bin);
    std::size_t empty = 0;
    for (int j = 0; j < r.ny; ++j)
      for (int i = i0; i < i1; ++i) empty += r.covered[r.index(i, j)] ? 0 : 1;
    out.profile_x.push_back(r.region.x_min + 0.5 * (i0 + i1) * params.pixel_size);
    out.profile_empty.push_back(static_cast<double>(empty) / (static_cast<double>(i1 - i0) * r.ny));
  }
  return out;
}

BlurCalibration calibrate_blur_level_shift(const GreyImage& reference, const PhotoParams& params, double sigma,
                                           double noise, const std::string& source) {
  if (!(std::isfinite(sigma) && sigma > 0.0 && sigma <= 20.0))
    throw std::invalid_argument("blur calibration: expected a blur in (0, 20] px, got " + general(sigma));
  // The whole reference, whatever the photo's ROI; the photo's other choices.
  PhotoParams sharp_params = params;
  sharp_params.roi.reset();
  sharp_params.blur_sigma.reset();
  sharp_params.level_shift = 0.0;
  const PhotoLayer sharp = analyse_photo(reference, sharp_params, source);
  BlurCalibration out;
  out.reference_empty = sharp.patches.empty_fraction;
  out.reference_blur_px = sharp.blur_sigma_found.value_or(0.0);
  // The reference blurred as the photo is, with noise up to the photo's: a Gaussian blur of
  // sigma takes white noise's variance down by 4 pi sigma^2.
  const cv::Mat whole(reference.height, reference.width, CV_8U, const_cast<std::uint8_t*>(reference.pixels.data()));
  cv::Mat f;
  whole.convertTo(f, CV_32F);
  cv::GaussianBlur(f, f, cv::Size(0, 0), sigma);
  const double left = sharp.base_noise_grey * sharp.base_noise_grey / (4.0 * std::numbers::pi * sigma * sigma);
  out.noise_added = std::sqrt(std::max(0.0, noise * noise - left));
  if (out.noise_added > 0.0) {
    cv::Mat n(f.size(), CV_32F);
    cv::RNG rng(0x6a616d73);  // fixed: the same photos give the same shift
    rng.fill(n, cv::RNG::NORMAL, 0.0, out.noise_added);
    f += n;
  }
  GreyImage blurred;
  blurred.width = reference.width;
  blurred.height = reference.height;
  cv::Mat b8;
  f.convertTo(b8, CV_8U);
  blurred.pixels.assign(b8.datastart, b8.dataend);
  PhotoParams p = sharp_params;
  p.blur_sigma = sigma;
  const auto empty_at = [&](double shift) {
    p.level_shift = shift;
    return analyse_photo(blurred, p, source + " (blurred)").patches.empty_fraction;
  };
  out.blurred_empty_unshifted = empty_at(0.0);
  // A higher level makes more grain: the empty fraction falls with the shift.
  double lo = -0.5, hi = 0.5;
  if (empty_at(lo) < out.reference_empty || empty_at(hi) > out.reference_empty)
    throw std::invalid_argument(source + ": no level shift in [-0.5, 0.5] gives the blurred reference its sharp empty fraction " +
                                schema::fixed(100.0 * out.reference_empty, 2) + " %");
  // Within 0.01 point of the reference's reading, or the shift known to 0.001.
  for (out.rounds = 1; out.rounds <= 30; ++out.rounds) {
    const double mid = 0.5 * (lo + hi);
    const double e = empty_at(mid);
    if (std::abs(e - out.reference_empty) < 1e-4) {
      out.level_shift = mid;
      return out;
    }
    (e > out.reference_empty ? lo : hi) = mid;
    if (hi - lo < 1e-3) break;
  }
  out.level_shift = 0.5 * (lo + hi);
  return out;
}

std::vector<std::uint8_t> photo_overlay_png(const GreyImage& image, const PhotoLayer& layer) {
  const cv::Mat whole(image.height, image.width, CV_8U, const_cast<std::uint8_t*>(image.pixels.data()));
  const auto& roi = layer.roi;
  cv::Mat bgr;
  cv::cvtColor(whole(cv::Rect(roi[0], roi[1], roi[2] - roi[0], roi[3] - roi[1])), bgr, cv::COLOR_GRAY2BGR);
  const Raster& r = layer.raster;
  cv::Mat empty(r.ny, r.nx, CV_8U);
  for (int j = 0; j < r.ny; ++j)
    for (int i = 0; i < r.nx; ++i) empty.at<std::uint8_t>(j, i) = r.covered[r.index(i, j)] ? 0 : 255;
  // Okabe-Ito blue over the empty base, the patch outlines in vermilion.
  const cv::Vec3b blue(178, 114, 0);
  for (int j = 0; j < r.ny; ++j)
    for (int i = 0; i < r.nx; ++i)
      if (empty.at<std::uint8_t>(j, i)) {
        cv::Vec3b& p = bgr.at<cv::Vec3b>(j, i);
        for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint8_t>(0.45 * p[c] + 0.55 * blue[c]);
      }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(empty, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  cv::drawContours(bgr, contours, -1, cv::Scalar(0, 94, 213), 1);
  std::vector<std::uint8_t> png;
  cv::imencode(".png", bgr, png);
  return png;
}

}  // namespace jam::layer
