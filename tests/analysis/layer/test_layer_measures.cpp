// The layer's measures on inputs with known answers: empty patches on
// hand-made masks (area, centroid, bounding box, aspect, the merge across the
// periodic edge, 4-connectivity), the volume of a sphere cut by the region's
// boundary and phi = V_p / (L W), number-based percentiles and size classes
// of known lists, and the jam-layer permutation test on planted profiles.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analysis/layer/coverage_raster.hpp"
#include "analysis/layer/empty_patches.hpp"
#include "analysis/jam_layer/jam_layer_correlation.hpp"
#include "analysis/layer/packing.hpp"
#include "analysis/layer/size_distribution.hpp"
#include "sim/schema/layer_criterion.hpp"

namespace test_layer_measures {

using namespace jam::layer;
using namespace jam::jam_layer;
constexpr double pi = std::numbers::pi;

// A covered mask of nx x ny pixels of 1 um over [0, nx um] x [0, ny um].
Raster covered_mask(int nx, int ny) {
  Raster r;
  r.region = {0.0, nx * 1e-6, 0.0, ny * 1e-6, true};
  r.nx = nx;
  r.ny = ny;
  r.dx = r.dy = 1e-6;
  r.covered.assign(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), 1);
  return r;
}

void clear_block(Raster& r, int i0, int i1, int j0, int j1) {  // half-open pixel ranges
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) r.covered[r.index(i, j)] = 0;
}

TEST(EmptyPatches, TwoBlocksWithTheirGeometry) {
  Raster r = covered_mask(100, 50);
  clear_block(r, 10, 30, 20, 25);  // 20 x 5 px: long along x
  clear_block(r, 60, 64, 5, 17);   // 4 x 12 px
  const PatchMap m = find_empty_patches(r);
  ASSERT_EQ(m.patches.size(), 2u);
  const Patch& a = m.patches[0];  // largest first: 100 px vs 48 px
  EXPECT_EQ(a.pixels, 100u);
  EXPECT_NEAR(a.area, 100e-12, 1e-24);
  EXPECT_NEAR(a.centroid_x, 20e-6, 1e-12);
  EXPECT_NEAR(a.centroid_y, 22.5e-6, 1e-12);
  EXPECT_NEAR(a.x_min, 10e-6, 1e-12);
  EXPECT_NEAR(a.x_max, 30e-6, 1e-12);
  EXPECT_NEAR(a.y_min, 20e-6, 1e-12);
  EXPECT_NEAR(a.y_max, 25e-6, 1e-12);
  EXPECT_NEAR(a.aspect, 4.0, 1e-12);
  EXPECT_FALSE(a.wraps_y);
  EXPECT_FALSE(a.touches_x_edge);
  EXPECT_NEAR(m.patches[1].aspect, 4.0 / 12.0, 1e-12);
  EXPECT_NEAR(m.empty_fraction, 148.0 / 5000.0, 1e-15);
  EXPECT_EQ(m.label[r.index(15, 22)], 0);
  EXPECT_EQ(m.label[r.index(61, 6)], 1);
  EXPECT_EQ(m.label[r.index(0, 0)], -1);
}

TEST(EmptyPatches, APatchCutByThePeriodicEdgeIsOnePatch) {
  Raster r = covered_mask(100, 50);
  clear_block(r, 40, 50, 0, 3);    // rows 0..2
  clear_block(r, 42, 48, 46, 50);  // rows 46..49, touching it across y = 0
  const PatchMap m = find_empty_patches(r);
  ASSERT_EQ(m.patches.size(), 1u);
  const Patch& p = m.patches[0];
  EXPECT_EQ(p.pixels, 30u + 24u);
  EXPECT_FALSE(p.wraps_y);
  // Unwrapped, the upper piece sits just below y = 0.
  EXPECT_NEAR(p.y_min, -4e-6, 1e-12);
  EXPECT_NEAR(p.y_max, 3e-6, 1e-12);
  const double cy = (30.0 * 1.5e-6 + 24.0 * (-2.0e-6)) / 54.0;  // unwrapped mean
  EXPECT_NEAR(p.centroid_y, cy < 0 ? cy + 50e-6 : cy, 1e-12);
  EXPECT_NEAR(p.aspect, 10.0 / 7.0, 1e-12);

  // Without periodic y they are two.
  r.region.periodic_y = false;
  EXPECT_EQ(find_empty_patches(r).patches.size(), 2u);
}

TEST(EmptyPatches, ABandRoundThePeriodWraps) {
  Raster r = covered_mask(100, 50);
  clear_block(r, 0, 5, 0, 50);  // a full-height band at the x edge
  const PatchMap m = find_empty_patches(r);
  ASSERT_EQ(m.patches.size(), 1u);
  EXPECT_TRUE(m.patches[0].wraps_y);
  EXPECT_TRUE(m.patches[0].touches_x_edge);
  EXPECT_NEAR(m.patches[0].y_max - m.patches[0].y_min, 50e-6, 1e-12);
}

TEST(EmptyPatches, CornerContactKeepsTwoPatchesAndAnEmptyLayerIsOne) {
  Raster r = covered_mask(20, 20);
  clear_block(r, 5, 8, 5, 8);
  clear_block(r, 8, 11, 8, 11);  // meets the first only at a corner
  EXPECT_EQ(find_empty_patches(r).patches.size(), 2u);
  Raster e = covered_mask(20, 20);
  std::fill(e.covered.begin(), e.covered.end(), std::uint8_t{0});
  const PatchMap m = find_empty_patches(e);
  ASSERT_EQ(m.patches.size(), 1u);
  EXPECT_EQ(m.empty_fraction, 1.0);
  EXPECT_NEAR(m.patches[0].area, 400e-12, 1e-24);
  Raster full = covered_mask(20, 20);
  EXPECT_TRUE(find_empty_patches(full).patches.empty());
  EXPECT_EQ(find_empty_patches(full).empty_fraction, 0.0);
}

TEST(Packing, SphereCutByTheRegionCountsItsInsidePart) {
  const double r = 50e-6, V = 4.0 / 3.0 * pi * r * r * r;
  EXPECT_NEAR(jam::schema::sphere_volume_between(0.0, r, -1.0, 1.0), V, 1e-12 * V);
  EXPECT_NEAR(jam::schema::sphere_volume_between(0.0, r, 0.0, 1.0), V / 2, 1e-12 * V);
  EXPECT_EQ(jam::schema::sphere_volume_between(0.0, r, 2 * r, 1.0), 0.0);
  // A cap of height h = r/4: pi h^2 (3r - h) / 3.
  const double h = r / 4;
  EXPECT_NEAR(jam::schema::sphere_volume_between(0.0, r, r - h, 1.0), pi * h * h * (3 * r - h) / 3, 1e-12 * V);

  // phi: a whole sphere, one cut in half by x_max and one outside.
  const std::vector<double> x{0.5e-3, 1e-3, 2e-3}, rs{r, r, r};
  const double L = 1e-3, W = 0.5e-3;
  EXPECT_NEAR(volume_per_area(x, rs, 0.0, L, W), 1.5 * V / (L * W), 1e-12 * V / (L * W));
  // The profile adds up to phi.
  const std::vector<double> edges{0.0, 0.25e-3, 0.5e-3, 0.75e-3, 1e-3};
  const auto prof = volume_per_area_profile(x, rs, edges, W);
  double sum = 0.0;
  for (double v : prof) sum += v * 0.25e-3;
  EXPECT_NEAR(sum / L, 1.5 * V / (L * W), 1e-12 * V / (L * W));
  // The sphere at 0.5 mm straddles bins 1 and 2 evenly; the one at 1 mm puts half in bin 3.
  const double half = 0.5 * V / (0.25e-3 * W);
  EXPECT_NEAR(prof[0], 0.0, 1e-30);
  EXPECT_NEAR(prof[1], half, 1e-9 * half);
  EXPECT_NEAR(prof[2], half, 1e-9 * half);
  EXPECT_NEAR(prof[3], half, 1e-9 * half);
}

TEST(SizeDistribution, PercentilesOfAKnownList) {
  std::vector<double> d;
  for (int k = 1; k <= 10; ++k) d.push_back(k * 1e-5);
  EXPECT_DOUBLE_EQ(*number_percentile(d, 0.1), 1e-5);
  EXPECT_DOUBLE_EQ(*number_percentile(d, 0.5), 5e-5);
  EXPECT_DOUBLE_EQ(*number_percentile(d, 0.9), 9e-5);
  EXPECT_DOUBLE_EQ(*number_percentile(d, 0.91), 10e-5);
  EXPECT_DOUBLE_EQ(*number_percentile(d, 1.0), 10e-5);
  EXPECT_FALSE(number_percentile({}, 0.5).has_value());
  EXPECT_THROW(number_percentile(d, 0.0), std::invalid_argument);
  // 70 small, 20 medium, 10 large: D50 small, D90 medium, D91 large.
  std::vector<double> mix(70, 80e-6);
  mix.insert(mix.end(), 20, 140e-6);
  mix.insert(mix.end(), 10, 210e-6);
  EXPECT_DOUBLE_EQ(*number_percentile(mix, 0.5), 80e-6);
  EXPECT_DOUBLE_EQ(*number_percentile(mix, 0.9), 140e-6);
  EXPECT_DOUBLE_EQ(*number_percentile(mix, 0.91), 210e-6);

  const SizeClasses c = size_classes(mix);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_TRUE(c.distinct);
  EXPECT_EQ(c.counts(mix), (std::vector<std::size_t>{70, 20, 10}));
  const std::vector<double> layer{80e-6, 140e-6, 140e-6};
  EXPECT_EQ(c.counts(layer), (std::vector<std::size_t>{1, 2, 0}));
  EXPECT_FALSE(c.class_of(300e-6).has_value());

  // Continuous sizes: log-spaced bins that hold every particle.
  std::vector<double> cont;
  for (int k = 0; k < 500; ++k) cont.push_back(80e-6 * std::pow(2.6, k / 499.0));
  const SizeClasses b = size_classes(cont);
  EXPECT_FALSE(b.distinct);
  EXPECT_EQ(b.size(), 20u);
  std::size_t total = 0;
  for (auto n : b.counts(cont)) total += n;
  EXPECT_EQ(total, 500u);
}

TEST(JamLayerCorrelation, FindsAPlantedEffectAndNoneWhereThereIsNone) {
  // 1000 columns of 10 um; a baseline empty fraction of 0.2 and 0.8 in the
  // 40 columns after each of five jams.
  const std::size_t n = 1000;
  const double dx = 10e-6, x0 = 1e-3;
  std::vector<double> col(n, 0.2);
  std::vector<JamWindow> w;
  for (const std::size_t at : {100u, 300u, 420u, 700u, 880u}) {
    for (std::size_t i = at; i < at + 40; ++i) col[i] = 0.8;
    w.push_back({x0 + static_cast<double>(at) * dx, 40 * dx});
  }
  const auto c = correlate_jams_with_layer(col, x0, dx, w, 999, 3);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->empty_inside, 0.8, 1e-12);
  EXPECT_NEAR(c->empty_outside, 0.2, 1e-12);
  EXPECT_NEAR(c->statistic, 0.6, 1e-12);
  EXPECT_LT(c->p_value, 0.01);
  EXPECT_EQ(c->windows, 5u);
  // The same again: deterministic.
  EXPECT_EQ(correlate_jams_with_layer(col, x0, dx, w, 999, 3)->p_value, c->p_value);

  // A layer with no structure: statistic 0 and p = 1 (every placement ties).
  const std::vector<double> flat(n, 0.3);
  const auto f = correlate_jams_with_layer(flat, x0, dx, w, 199, 3);
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(f->statistic, 0.0, 1e-12);
  EXPECT_EQ(f->p_value, 1.0);

  // Windows at the wrong places on the planted layer: not significant.
  std::vector<JamWindow> wrong;
  for (const std::size_t at : {200u, 500u, 600u}) wrong.push_back({x0 + static_cast<double>(at) * dx, 40 * dx});
  const auto g = correlate_jams_with_layer(col, x0, dx, wrong, 999, 3);
  ASSERT_TRUE(g.has_value());
  EXPECT_LT(g->statistic, 0.0);
  EXPECT_GT(g->p_value, 0.5);

  // Outside the region: nothing to test.
  const std::vector<JamWindow> out{{x0 - 1e-3, 40 * dx}};
  EXPECT_FALSE(correlate_jams_with_layer(col, x0, dx, out).has_value());
}

}  // namespace test_layer_measures
