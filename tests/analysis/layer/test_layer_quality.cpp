// The layer-quality measures (layer_measures.hpp) on synthetic layers whose values are known:
// a square lattice of equal spheres (solid fraction pi/6, phi = pi r / 3), one sphere on a
// bare base (Sa, Sq, Sz in closed form), stripes of spheres at a set pitch (the depth's
// dominant wavelength), and a layer whose d50 grows along x as planted.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "analysis/layer/layer_measures.hpp"
#include "analysis/layer/patch_statistics.hpp"
#include "analysis/layer/size_distribution.hpp"

namespace test_layer_quality {

using jam::layer::LayerMeasures;
using jam::layer::MeasureSettings;
using jam::layer::Region;
using jam::layer::Sphere;
constexpr double pi = std::numbers::pi;
constexpr double kR = 50e-6;

Region region_of(double length, double width) {
  Region r;
  r.x_min = 0.0;
  r.x_max = length;
  r.y_min = 0.0;
  r.width = width;
  r.periodic_y = true;
  return r;
}

MeasureSettings settings(double pixel, double cell, double height, double bin) {
  MeasureSettings s;
  s.pixel = pixel;
  s.cell = cell;
  s.height = height;
  s.bin = bin;
  return s;
}

TEST(LayerQuality, ASquareLatticeHasTheSolidFractionPiOverSix) {
  // 20 x 10 spheres touching in a square lattice, resting on the base: each 2r x 2r x 2r
  // box holds one sphere, so the solid fraction up to 2r is pi/6 and phi is pi r / 3.
  std::vector<Sphere> s;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 10; ++j) s.push_back({(2 * i + 1) * kR, (2 * j + 1) * kR, kR, kR});
  const Region r = region_of(40 * kR, 20 * kR);
  const LayerMeasures m = jam::layer::layer_measures(s, r, settings(kR / 8, 4 * kR, 2 * kR, 8 * kR));
  EXPECT_NEAR(m.packing.mean, pi / 6, 0.02 * pi / 6);
  EXPECT_EQ(m.packing.nx, 10);
  EXPECT_EQ(m.packing.ny, 5);
  EXPECT_LT(m.packing.cv, 1e-9);  // every cell holds four whole spheres
  double depth = 0.0;
  for (double d : m.depth.depth) depth += d;
  depth /= static_cast<double>(m.depth.depth.size());
  EXPECT_NEAR(depth, pi * kR / 3, 0.01 * pi * kR / 3);  // the effective depth's mean is phi
  // Half the height counts the lower hemispheres only: the same solid fraction.
  const LayerMeasures half = jam::layer::layer_measures(s, r, settings(kR / 8, 4 * kR, kR, 8 * kR));
  EXPECT_NEAR(half.packing.mean, pi / 6, 0.02 * pi / 6);
  // Twice the height: half the fraction.
  const LayerMeasures twice = jam::layer::layer_measures(s, r, settings(kR / 8, 4 * kR, 4 * kR, 8 * kR));
  EXPECT_NEAR(twice.packing.mean, pi / 12, 0.02 * pi / 12);
}

TEST(LayerQuality, OneSphereOnABareBaseHasItsClosedFormRoughness) {
  // h = r + sqrt(r^2 - rho^2) on the disc, 0 elsewhere: mean h = 5/3 pi r^3 / A,
  // mean h^2 = 17/6 pi r^4 / A, Sa = 2 mean (1 - pi r^2 / A) (h exceeds the mean on the
  // whole disc), Sz = 2 r.
  const double length = 20 * kR, width = 20 * kR, area = length * width;
  const std::vector<Sphere> s{{10 * kR, 10 * kR, kR, kR}};
  const LayerMeasures m = jam::layer::layer_measures(s, region_of(length, width), settings(kR / 16, 5 * kR, 2 * kR, 5 * kR));
  const double mean = 5.0 / 3.0 * pi * std::pow(kR, 3) / area;
  const double mean2 = 17.0 / 6.0 * pi * std::pow(kR, 4) / area;
  EXPECT_NEAR(m.surface.mean, mean, 0.01 * mean);
  EXPECT_NEAR(m.surface.sq, std::sqrt(mean2 - mean * mean), 0.01 * std::sqrt(mean2 - mean * mean));
  const double sa = 2.0 * mean * (1.0 - pi * kR * kR / area);
  EXPECT_NEAR(m.surface.sa, sa, 0.01 * sa);
  EXPECT_NEAR(m.surface.sz, 2 * kR, 0.01 * kR);
  // The profile along x peaks over the sphere and is 0 far from it.
  EXPECT_EQ(m.surface.profile_mean.front(), 0.0);
  const auto peak = std::max_element(m.surface.profile_mean.begin(), m.surface.profile_mean.end());
  EXPECT_NEAR(m.surface.profile_x[static_cast<std::size_t>(peak - m.surface.profile_mean.begin())], 10 * kR, kR / 8);
}

TEST(LayerQuality, StripesOfSpheresGiveTheirPitchAsTheDominantWavelength) {
  // Rows of spheres across the width every 8 r along x: the depth repeats every 8 r.
  std::vector<Sphere> s;
  const double pitch = 8 * kR;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 6; ++j) s.push_back({(i + 0.5) * pitch, (2 * j + 1) * kR, kR, kR});
  const LayerMeasures m = jam::layer::layer_measures(s, region_of(12 * pitch, 12 * kR), settings(kR / 8, 4 * kR, 2 * kR, pitch));
  ASSERT_TRUE(m.depth.dominant_wavelength.has_value());
  EXPECT_NEAR(*m.depth.dominant_wavelength, pitch, 1e-3 * pitch);
  // Parseval: the power over the length is the depth's variance.
  double mean = 0.0, var = 0.0, total = 0.0;
  for (double d : m.depth.depth) mean += d;
  mean /= static_cast<double>(m.depth.depth.size());
  for (double d : m.depth.depth) var += (d - mean) * (d - mean);
  var /= static_cast<double>(m.depth.depth.size());
  for (double p : m.depth.power) total += p;
  EXPECT_NEAR(total / (12 * pitch), var, 1e-9 * var);
}

TEST(LayerQuality, APlantedD50GradientAlongXIsRecovered) {
  // Diameters grow linearly along x, d = d0 (1 + x / L), with random positions and a 10 %
  // spread about the trend: the binned d50 follows the trend, and the coarse share (above
  // the whole layer's median) rises from the start to the end.
  std::mt19937_64 rng(7);
  const double length = 10e-3, width = 1e-3, d0 = 100e-6;
  std::uniform_real_distribution<double> ux(0.0, length), uy(0.0, width), spread(0.9, 1.1);
  std::vector<Sphere> s;
  for (int k = 0; k < 4000; ++k) {
    const double x = ux(rng), d = d0 * (1.0 + x / length) * spread(rng);
    s.push_back({x, uy(rng), 0.5 * d, 0.5 * d});
  }
  MeasureSettings st = settings(25e-6, 0.5e-3, 0.3e-3, 1e-3);
  st.heap_d50 = 1.5 * d0;
  const LayerMeasures m = jam::layer::layer_measures(s, region_of(length, width), st);
  ASSERT_EQ(m.segregation.size(), 10u);
  // Least-squares slope of d50 against x: the planted d0 / L within 10 %.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& row : m.segregation) {
    ASSERT_TRUE(row.d50.has_value());
    sx += row.x;
    sy += *row.d50;
    sxx += row.x * row.x;
    sxy += row.x * *row.d50;
  }
  const double n = static_cast<double>(m.segregation.size());
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  EXPECT_NEAR(slope, d0 / length, 0.1 * d0 / length);
  ASSERT_TRUE(m.segregation.front().coarse_fraction && m.segregation.back().coarse_fraction);
  EXPECT_LT(*m.segregation.front().coarse_fraction, 0.05);
  EXPECT_GT(*m.segregation.back().coarse_fraction, 0.95);
}

TEST(LayerQuality, EachClassLayerToHeapRatioFollowsAPlantedTrendAlongX) {
  // Two size classes, equal in the heap (shares 1/2 each). Along the layer the coarse class's
  // share rises linearly from 0.2 at x = 0 to 0.8 at x = L, so its layer/heap ratio runs from
  // 0.4 to 1.6: slope 1.2 / L, and 1 over the whole layer. The fine class mirrors it.
  std::mt19937_64 rng(11);
  const double length = 10e-3, width = 1e-3, fine = 80e-6, coarse = 160e-6;
  std::uniform_real_distribution<double> ux(0.0, length), uy(0.0, width), u(0.0, 1.0);
  std::vector<Sphere> s;
  std::vector<double> heap{fine, coarse};
  for (int k = 0; k < 6000; ++k) {
    const double x = ux(rng);
    const double d = u(rng) < 0.2 + 0.6 * x / length ? coarse : fine;
    s.push_back({x, uy(rng), 0.5 * d, 0.5 * d});
  }
  MeasureSettings st = settings(25e-6, 0.5e-3, 0.3e-3, 1e-3);
  st.classes = jam::layer::size_classes(heap);
  st.heap_share = {0.5, 0.5};
  const LayerMeasures m = jam::layer::layer_measures(s, region_of(length, width), st);
  ASSERT_EQ(m.class_trend.size(), 2u);
  const auto& f = m.class_trend[0];
  const auto& c = m.class_trend[1];
  EXPECT_DOUBLE_EQ(f.diameter, fine);
  EXPECT_DOUBLE_EQ(c.diameter, coarse);
  EXPECT_EQ(f.layer_count + c.layer_count, 6000u);
  ASSERT_TRUE(c.ratio && c.ratio_slope && f.ratio_slope);
  EXPECT_NEAR(*c.ratio, 1.0, 0.05);
  // The binomial noise of 600 particles a bin gives the slope an SD of about 2 % of 1.2 / L.
  EXPECT_NEAR(*c.ratio_slope, 1.2 / length, 0.1 * 1.2 / length);
  EXPECT_NEAR(*f.ratio_slope, -1.2 / length, 0.1 * 1.2 / length);
  // Per bin: the shares of the two classes add to 1, so their ratios add to 2.
  for (const auto& row : m.segregation) {
    ASSERT_EQ(row.class_ratio.size(), 2u);
    ASSERT_TRUE(row.class_ratio[0] && row.class_ratio[1]);
    EXPECT_NEAR(*row.class_ratio[0] + *row.class_ratio[1], 2.0, 1e-12);
    EXPECT_EQ(row.class_count[0] + row.class_count[1], row.count);
  }
  // The first and last bins sit at x = L/20 and 19 L/20: ratios 0.46 and 1.54 expected.
  EXPECT_NEAR(*m.segregation.front().class_ratio[1], 0.46, 0.12);
  EXPECT_NEAR(*m.segregation.back().class_ratio[1], 1.54, 0.12);
  // A share list that does not match the classes is refused.
  st.heap_share = {1.0};
  EXPECT_THROW(jam::layer::layer_measures(s, region_of(length, width), st), std::invalid_argument);
}

TEST(LayerQuality, SettingsThatAreNotPositiveAreRefused) {
  const std::vector<Sphere> s{{kR, kR, kR, kR}};
  const Region r = region_of(10 * kR, 10 * kR);
  EXPECT_THROW(jam::layer::layer_measures(s, r, settings(0.0, kR, kR, kR)), std::invalid_argument);
  EXPECT_THROW(jam::layer::layer_measures(s, r, settings(kR, -1.0, kR, kR)), std::invalid_argument);
  EXPECT_THROW(jam::layer::layer_measures(s, r, settings(kR, kR, std::nan(""), kR)), std::invalid_argument);
  EXPECT_THROW(jam::layer::layer_measures(s, region_of(0.0, kR), settings(kR, kR, kR, kR)), std::invalid_argument);
}

}  // namespace test_layer_quality

namespace test_layer_quality_patches {

using jam::layer::Patch;
using jam::layer::PatchMap;

Patch patch(double x0, double x1, double y0, double y1) {
  Patch p;
  p.x_min = x0;
  p.x_max = x1;
  p.y_min = y0;
  p.y_max = y1;
  p.area = (x1 - x0) * (y1 - y0);
  return p;
}

TEST(PatchStatistics, CountsMeansAndRatesOfPlantedPatches) {
  // Three rectangles on a 10 mm layer: 1 x 1, 2 x 0.5 and 0.1 x 0.1 mm.
  PatchMap m;
  m.patches = {patch(0, 1e-3, 0, 1e-3), patch(2e-3, 4e-3, 0, 0.5e-3), patch(5e-3, 5.1e-3, 0, 0.1e-3)};
  const auto s = jam::layer::patch_statistics(m, 10e-3, {{"small", 0.5e-6}, {"large", 1e-6}, {"none", 2e-6}});
  EXPECT_EQ(s.count, 3u);
  EXPECT_NEAR(s.mean_area, (1e-6 + 1e-6 + 0.01e-6) / 3, 1e-18);
  EXPECT_NEAR(s.mean_length, (1e-3 + 2e-3 + 0.1e-3) / 3, 1e-15);
  EXPECT_NEAR(s.mean_width, (1e-3 + 0.5e-3 + 0.1e-3) / 3, 1e-15);
  EXPECT_NEAR(s.longest, 2e-3, 1e-15);
  ASSERT_EQ(s.exceedance.size(), 3u);
  EXPECT_EQ(s.exceedance[0].count, 2u);
  EXPECT_EQ(s.exceedance[1].count, 2u);  // "at least": the 1 mm2 patches count
  EXPECT_EQ(s.exceedance[2].count, 0u);
  EXPECT_NEAR(s.exceedance[0].per_metre, 200.0, 1e-9);  // 2 per 10 mm
  EXPECT_NEAR(s.exceedance[0].probability_per_mm, 1.0 - std::exp(-0.2), 1e-12);
  EXPECT_EQ(s.exceedance[2].probability_per_mm, 0.0);
  EXPECT_THROW(jam::layer::patch_statistics(m, 0.0, {}), std::invalid_argument);
  EXPECT_THROW(jam::layer::patch_statistics(m, 1.0, {{"bad", -1.0}}), std::invalid_argument);
  EXPECT_EQ(jam::layer::patch_statistics(PatchMap{}, 1.0, {}).mean_length, 0.0);
}

}  // namespace test_layer_quality_patches
