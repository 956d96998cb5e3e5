// Coverage of the base with known answers: the exact union area of discs
// (CGAL power diagram) against closed forms - one disc, a disc cut by the
// region's edge, two overlapping discs (a lens), a disc across the periodic
// y edge, square lattices with and without overlap, hidden and duplicate
// discs - and the pixel image converging to it as the pixels shrink, on
// random polydisperse discs, within the error the layer analysis states.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "analysis/layer/coverage_raster.hpp"
#include "analysis/layer/exact_coverage.hpp"
#include "tests/support/test_helpers.hpp"

namespace test_layer_coverage {

using jam::layer::Disc;
using jam::layer::Region;
using jam::layer::exact_coverage;
using jam::layer::rasterize;
constexpr double pi = std::numbers::pi;

Region region(double x0, double x1, double width, double y0 = 0.0) { return {x0, x1, y0, width, true}; }

// Area of the lens where two discs of radius r, d apart, overlap.
double lens(double r, double d) {
  if (d >= 2.0 * r) return 0.0;
  return 2.0 * r * r * std::acos(d / (2.0 * r)) - 0.5 * d * std::sqrt(4.0 * r * r - d * d);
}

TEST(ExactCoverage, OneDiscInside) {
  const Region reg = region(0.0, 2e-3, 1e-3);
  const std::vector<Disc> d{{1e-3, 0.5e-3, 0.3e-3}};
  const auto c = exact_coverage(d, reg);
  EXPECT_NEAR(c.covered_area, pi * 0.09e-6, 1e-12 * pi * 0.09e-6);
  EXPECT_NEAR(c.empty_fraction, 1.0 - pi * 0.09e-6 / 2e-6, 1e-12);
  EXPECT_EQ(c.discs, 1u);
  EXPECT_EQ(c.hidden, 0u);
}

TEST(ExactCoverage, DiscCutByTheRegionsXEdgeCountsItsInsideHalf) {
  const Region reg = region(0.0, 2e-3, 1e-3);
  const double r = 0.2e-3;
  for (const double x : {0.0, 2e-3}) {
    const std::vector<Disc> d{{x, 0.5e-3, r}};
    EXPECT_NEAR(exact_coverage(d, reg).covered_area, 0.5 * pi * r * r, 1e-12 * pi * r * r) << x;
  }
  // A quarter of its radius inside: the circular segment.
  const double h = 0.25 * r;
  const double segment = r * r * std::acos((r - h) / r) - (r - h) * std::sqrt(2.0 * r * h - h * h);
  const std::vector<Disc> d{{-(r - h), 0.5e-3, r}};
  EXPECT_NEAR(exact_coverage(d, reg).covered_area, segment, 1e-10 * segment);
}

TEST(ExactCoverage, TwoOverlappingDiscsLoseTheirLens) {
  const Region reg = region(0.0, 2e-3, 1e-3);
  const double r = 0.2e-3;
  for (const double dist : {0.05e-3, 0.2e-3, 0.39e-3, 0.4e-3, 0.5e-3}) {
    const std::vector<Disc> d{{0.8e-3, 0.5e-3, r}, {0.8e-3 + dist, 0.5e-3, r}};
    const double want = 2.0 * pi * r * r - lens(r, dist);
    EXPECT_NEAR(exact_coverage(d, reg).covered_area, want, 1e-10 * want) << dist;
  }
  // Unequal radii: the lens of two circles r1, r2 at distance d.
  const double r1 = 0.2e-3, r2 = 0.12e-3, dd = 0.25e-3;
  const double a1 = r1 * r1 * std::acos((dd * dd + r1 * r1 - r2 * r2) / (2 * dd * r1));
  const double a2 = r2 * r2 * std::acos((dd * dd + r2 * r2 - r1 * r1) / (2 * dd * r2));
  const double tri = 0.5 * std::sqrt((-dd + r1 + r2) * (dd + r1 - r2) * (dd - r1 + r2) * (dd + r1 + r2));
  const std::vector<Disc> d{{0.8e-3, 0.5e-3, r1}, {0.8e-3 + dd, 0.5e-3, r2}};
  const double want = pi * (r1 * r1 + r2 * r2) - (a1 + a2 - tri);
  EXPECT_NEAR(exact_coverage(d, reg).covered_area, want, 1e-10 * want);
}

TEST(ExactCoverage, DiscAcrossThePeriodicEdgeCountsOnBothSides) {
  const double W = 1e-3, r = 0.2e-3;
  const Region reg = region(0.0, 2e-3, W);
  // Centre just inside the lower edge, just inside the upper edge, and one
  // period away (unwrapped positions are wrapped first).
  for (const double y : {0.05e-3, W - 0.05e-3, W + 0.05e-3, -0.05e-3, 0.0}) {
    const std::vector<Disc> d{{1e-3, y, r}};
    const auto c = exact_coverage(d, reg);
    EXPECT_NEAR(c.covered_area, pi * r * r, 1e-10 * pi * r * r) << y;
    EXPECT_EQ(c.discs, 2u) << y;  // the disc and its copy one period away
  }
  // Without periodic y the part beyond the edge is lost.
  Region walls = reg;
  walls.periodic_y = false;
  const std::vector<Disc> d{{1e-3, 0.0, r}};
  EXPECT_NEAR(exact_coverage(d, walls).covered_area, 0.5 * pi * r * r, 1e-10 * pi * r * r);
  // A disc wider than the period covers the whole strip it spans.
  const std::vector<Disc> big{{1e-3, 0.3e-3, 1.5 * W}};
  EXPECT_GT(exact_coverage(big, reg).covered_area, 0.0);
}

// A square lattice of spacing a over n x m cells, with one extra column on
// each x side so the region sees an infinite lattice.
std::vector<Disc> lattice(int n, int m, double a, double r) {
  std::vector<Disc> d;
  for (int i = -1; i <= n; ++i)
    for (int j = 0; j < m; ++j) d.push_back({(i + 0.5) * a, (j + 0.5) * a, r});
  return d;
}

TEST(ExactCoverage, SquareLatticesMatchTheirFormula) {
  const int n = 20, m = 8;
  const double a = 100e-6;
  const Region reg = region(0.0, n * a, m * a);
  // Apart: each cell holds one whole disc.
  {
    const double r = 0.45 * a;
    const auto c = exact_coverage(lattice(n, m, a, r), reg);
    EXPECT_NEAR(c.covered_area, n * m * pi * r * r, 1e-9 * n * m * pi * r * r);
  }
  // Overlapping (a/2 < r < a/sqrt 2): each disc shares a lens with four
  // neighbours, two lenses per cell.
  for (const double f : {0.55, 0.6, 0.7}) {
    const double r = f * a;
    const double cell = pi * r * r - 2.0 * lens(r, a);
    const auto c = exact_coverage(lattice(n, m, a, r), reg);
    EXPECT_NEAR(c.covered_area, n * m * cell, 1e-9 * n * m * cell) << f;
  }
  // r >= a/sqrt 2 closes the gaps: fully covered.
  const auto full = exact_coverage(lattice(n, m, a, 0.75 * a), reg);
  EXPECT_NEAR(full.empty_fraction, 0.0, 1e-12);
}

TEST(ExactCoverage, HiddenAndDuplicateDiscsAddNothing) {
  const Region reg = region(0.0, 2e-3, 1e-3);
  const double r = 0.3e-3;
  const std::vector<Disc> d{{1e-3, 0.5e-3, r}, {1.05e-3, 0.5e-3, 0.1e-3}, {1e-3, 0.5e-3, r}};
  const auto c = exact_coverage(d, reg);
  EXPECT_NEAR(c.covered_area, pi * r * r, 1e-10 * pi * r * r);
  EXPECT_GE(c.hidden, 1u);  // the duplicate at least; the small disc's cell may just miss it
}

TEST(ExactCoverage, EmptyAndBadInput) {
  const Region reg = region(0.0, 2e-3, 1e-3);
  EXPECT_EQ(exact_coverage({}, reg).empty_fraction, 1.0);
  const std::vector<Disc> outside{{5e-3, 0.5e-3, 0.1e-3}};
  EXPECT_EQ(exact_coverage(outside, reg).empty_fraction, 1.0);
  const std::vector<Disc> negative{{1e-3, 0.5e-3, -1e-4}};
  EXPECT_THROW(exact_coverage(negative, reg), std::invalid_argument);
  const std::vector<Disc> nan{{std::nan(""), 0.5e-3, 1e-4}};
  EXPECT_THROW(exact_coverage(nan, reg), std::invalid_argument);
  EXPECT_THROW(exact_coverage({}, region(1e-3, 1e-3, 1e-3)), std::invalid_argument);
}

TEST(ExactCoverage, DiscPolygonIntersection) {
  const Disc d{0.0, 0.0, 1.0};
  const std::vector<double> big_x{-2, 2, 2, -2}, big_y{-2, -2, 2, 2};
  EXPECT_NEAR(jam::layer::disc_polygon_intersection_area(d, big_x, big_y), pi, 1e-12);
  const std::vector<double> small_x{-0.5, 0.5, 0.5, -0.5}, small_y{-0.5, -0.5, 0.5, 0.5};
  EXPECT_NEAR(jam::layer::disc_polygon_intersection_area(d, small_x, small_y), 1.0, 1e-12);
  const std::vector<double> half_x{0, 2, 2, 0}, half_y{-2, -2, 2, 2};
  EXPECT_NEAR(jam::layer::disc_polygon_intersection_area(d, half_x, half_y), pi / 2, 1e-12);
}

// Random polydisperse discs (log-normal sizes like the paper's sand) at about
// the layer's coverage, with some across the periodic edge.
std::vector<Disc> random_discs(int n, const Region& reg, std::uint32_t seed) {
  jam::testing::Rng rng(seed);
  std::vector<Disc> d;
  for (int k = 0; k < n; ++k) {
    const double g = std::sqrt(-2.0 * std::log(rng.uniform())) * std::cos(2.0 * pi * rng.uniform());
    const double r = 0.5 * 138e-6 * std::exp(0.27 * g);
    d.push_back({rng.uniform(reg.x_min - r, reg.x_max + r), rng.uniform(reg.y_min, reg.y_min + reg.width), r});
  }
  return d;
}

TEST(CoverageImage, OneDiscHasItsAreaInPixels) {
  const Region reg = region(0.0, 2e-3, 1e-3);
  const double r = 0.3e-3, p = 2e-6;
  const std::vector<Disc> d{{1e-3, 0.5e-3, r}};
  const auto img = rasterize(d, reg, p);
  EXPECT_EQ(img.nx, 1000);
  EXPECT_EQ(img.ny, 500);
  const double covered = static_cast<double>(img.covered.size() - img.empty_pixels()) * img.dx * img.dy;
  EXPECT_NEAR(covered, pi * r * r, 2e-4 * pi * r * r);
  EXPECT_THROW(rasterize(d, reg, 0.0), std::invalid_argument);
  EXPECT_THROW(rasterize(d, reg, 1e-9), std::invalid_argument);  // 2e12 pixels
}

TEST(CoverageImage, ConvergesToTheExactCoverage) {
  const Region reg = region(0.0, 4e-3, 3e-3);
  const std::vector<Disc> d = random_discs(400, reg, 5);
  const double exact = exact_coverage(d, reg).empty_fraction;
  ASSERT_GT(exact, 0.1);
  ASSERT_LT(exact, 0.9);
  // Errors at pixels of D10/6 ... D10/100 (D10 ~ 100 um).
  std::vector<double> errors;
  for (const double p : {16e-6, 8e-6, 4e-6, 2e-6, 1e-6}) {
    const double e = std::abs(rasterize(d, reg, p).empty_fraction() - exact);
    errors.push_back(e);
    std::printf("[ coverage ] pixel %4.1f um: |image - exact| = %.2e\n", p * 1e6, e);
  }
  EXPECT_LT(errors.back(), errors.front());
  EXPECT_LT(errors[3], 1e-3);
  EXPECT_LT(errors[4], 5e-4);
  // The default pixel of the layer analysis is D10/25 (~4 um here): the
  // stated error bound is 0.2 % of the area, checked on several layers.
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    const std::vector<Disc> ds = random_discs(300 + 100 * static_cast<int>(seed), reg, seed);
    const double ex = exact_coverage(ds, reg).empty_fraction;
    EXPECT_LT(std::abs(rasterize(ds, reg, 100e-6 / 25.0).empty_fraction() - ex), 2e-3) << seed;
  }
}

TEST(CoverageImage, TwentyThousandParticlesTakeLessThanSeconds) {
  // A paper-sized layer: 20,000 discs on 60 mm x 3 mm.
  const Region reg = region(0.0, 60e-3, 3e-3);
  const std::vector<Disc> d = random_discs(20000, reg, 9);
  const auto t0 = std::chrono::steady_clock::now();
  const auto img = rasterize(d, reg, 100e-6 / 25.0);
  const auto t1 = std::chrono::steady_clock::now();
  const auto ex = exact_coverage(d, reg);
  const auto t2 = std::chrono::steady_clock::now();
  const double image_s = std::chrono::duration<double>(t1 - t0).count();
  const double exact_s = std::chrono::duration<double>(t2 - t1).count();
  std::printf("[ timing   ] 20000 discs: image %d x %d in %.3f s, exact in %.3f s; empty %.4f (image) %.4f (exact)\n",
              img.nx, img.ny, image_s, exact_s, img.empty_fraction(), ex.empty_fraction);
  EXPECT_LT(image_s + exact_s, 5.0);
  EXPECT_NEAR(img.empty_fraction(), ex.empty_fraction, 2e-3);
}

TEST(CoverageImage, TopViewShowsTheHighestSphere) {
  const Region reg = region(0.0, 1e-3, 1e-3);
  const std::vector<Disc> d{{0.5e-3, 0.5e-3, 0.3e-3}, {0.5e-3, 0.5e-3, 0.1e-3}};
  const std::vector<double> low_first{1.0, 2.0}, high_first{2.0, 1.0};
  const int n = 100;
  const auto a = jam::layer::top_view(d, low_first, reg, n, n);
  const auto b = jam::layer::top_view(d, high_first, reg, n, n);
  const std::size_t centre = static_cast<std::size_t>(n / 2) * n + n / 2;
  EXPECT_EQ(a[centre], 1);
  EXPECT_EQ(b[centre], 0);
  EXPECT_EQ(a[0], -1);
}

}  // namespace test_layer_coverage
