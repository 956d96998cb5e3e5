// Photos of layers with known truth: polydisperse discs (overlapping, as grains seen from
// above) drawn on a base, then degraded as a camera does it (blur, uneven light, noise,
// JPEG). The empty fraction `analyse_photo` measures must be within 1 point of the exact
// area fraction of the drawn discs; the render of a layer (layer_render.hpp) must give back
// the analysis' own empty fraction within 0.5 point; bad input names its option.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/layer/coverage_raster.hpp"
#include "analysis/layer/layer_analysis.hpp"
#include "analysis/layer/layer_render.hpp"
#include "analysis/layer/photo_layer.hpp"
#include "sim/schema/errors.hpp"

namespace test_photo_layer {

using namespace jam::layer;

struct Scene {
  std::vector<Disc> discs;  // in pixels
  int w = 0, h = 0;
  double empty_truth = 0.0;
};

// Discs of radius 7-18 px at random places until about `cover` of the image is covered;
// the truth is counted on a 4x finer grid (pixel-centre sampling, no bias).
Scene make_scene(int w, int h, double cover, unsigned seed) {
  Scene s;
  s.w = w;
  s.h = h;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, w), uy(0.0, h), ur(7.0, 18.0);
  double drawn = 0.0;
  // Independent discs cover 1 - exp(-sum of areas / image area).
  const double target = -std::log(1.0 - cover) * w * h;
  while (drawn < target) {
    const Disc d{ux(rng), uy(rng), ur(rng)};
    s.discs.push_back(d);
    drawn += std::numbers::pi * d.r * d.r;
  }
  const int f = 4;
  std::vector<std::uint8_t> covered(static_cast<std::size_t>(w) * h * f * f, 0);
  for (const Disc& d : s.discs) {
    const int i0 = std::max(0, static_cast<int>((d.x - d.r) * f)), i1 = std::min(w * f - 1, static_cast<int>((d.x + d.r) * f) + 1);
    const int j0 = std::max(0, static_cast<int>((d.y - d.r) * f)), j1 = std::min(h * f - 1, static_cast<int>((d.y + d.r) * f) + 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double x = (i + 0.5) / f - d.x, y = (j + 0.5) / f - d.y;
        if (x * x + y * y < d.r * d.r) covered[static_cast<std::size_t>(j) * w * f + i] = 1;
      }
  }
  const auto empty = static_cast<std::size_t>(std::count(covered.begin(), covered.end(), 0));
  s.empty_truth = static_cast<double>(empty) / (static_cast<double>(w) * h * f * f);
  return s;
}

struct Camera {
  double blur_sigma = 0.0;       // [px]
  double light_left = 1.0, light_right = 1.0, light_bow = 0.0;  // illumination across x, and a bow in y
  double noise_sigma = 0.0;      // grey levels
  int jpeg_quality = 0;          // 0: none
  bool light_particles = false;  // light grains on a dark base
};

// Shaded grains (brightest at the top, dark at the rim) on a base, drawn at 4x and shrunk
// with area averaging (anti-aliased edges), then the camera's faults.
GreyImage photograph(const Scene& s, const Camera& c, unsigned seed) {
  const int f = 4;
  cv::Mat big(s.h * f, s.w * f, CV_32F, cv::Scalar(c.light_particles ? 55.0 : 205.0));
  for (const Disc& d : s.discs) {
    const int i0 = std::max(0, static_cast<int>((d.x - d.r) * f)), i1 = std::min(s.w * f - 1, static_cast<int>((d.x + d.r) * f) + 1);
    const int j0 = std::max(0, static_cast<int>((d.y - d.r) * f)), j1 = std::min(s.h * f - 1, static_cast<int>((d.y + d.r) * f) + 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double x = (i + 0.5) / f - d.x, y = (j + 0.5) / f - d.y, q = (x * x + y * y) / (d.r * d.r);
        if (q >= 1.0) continue;
        const double shade = 0.35 + 0.65 * std::sqrt(1.0 - q);
        big.at<float>(j, i) = static_cast<float>(c.light_particles ? 110.0 + 120.0 * shade : 30.0 + 80.0 * shade);
      }
  }
  cv::Mat img;
  cv::resize(big, img, cv::Size(s.w, s.h), 0, 0, cv::INTER_AREA);
  if (c.blur_sigma > 0.0) cv::GaussianBlur(img, img, cv::Size(0, 0), c.blur_sigma);
  for (int j = 0; j < s.h; ++j)
    for (int i = 0; i < s.w; ++i) {
      const double u = static_cast<double>(i) / (s.w - 1), v = 2.0 * j / (s.h - 1) - 1.0;
      img.at<float>(j, i) *= static_cast<float>((c.light_left + (c.light_right - c.light_left) * u) * (1.0 - c.light_bow * v * v));
    }
  if (c.noise_sigma > 0.0) {
    cv::Mat noise(img.size(), CV_32F);
    cv::theRNG().state = seed;
    cv::randn(noise, 0.0, c.noise_sigma);
    img += noise;
  }
  cv::Mat out8;
  img.convertTo(out8, CV_8U);
  if (c.jpeg_quality > 0) {
    std::vector<std::uint8_t> jpg;
    cv::imencode(".jpg", out8, jpg, {cv::IMWRITE_JPEG_QUALITY, c.jpeg_quality});
    out8 = cv::imdecode(jpg, cv::IMREAD_GRAYSCALE);
  }
  GreyImage g;
  g.width = out8.cols;
  g.height = out8.rows;
  g.pixels.assign(out8.datastart, out8.dataend);
  return g;
}

PhotoParams params(bool dark = true) {
  PhotoParams p;
  p.pixel_size = 5e-6;
  p.particles_dark = dark;
  return p;
}

struct PhotoCase {
  const char* name;
  double cover;
  Camera camera;
};

class SyntheticPhoto : public ::testing::TestWithParam<PhotoCase> {};

TEST_P(SyntheticPhoto, EmptyFractionWithinOnePoint) {
  const PhotoCase& pc = GetParam();
  const Scene s = make_scene(480, 320, pc.cover, 11);
  const GreyImage img = photograph(s, pc.camera, 5);
  const PhotoLayer l = analyse_photo(img, params(!pc.camera.light_particles), pc.name);
  EXPECT_NEAR(l.patches.empty_fraction, s.empty_truth, 0.01)
      << pc.name << ": truth " << s.empty_truth << ", threshold " << photo_threshold_name(l.threshold_used) << " at "
      << l.threshold_grey << " (Otsu " << l.threshold_otsu << "), light range " << l.illumination_range
      << ", grains " << l.particle_diameter * 1e6 << " um";
  // The grains are 14-36 px (70-180 um) across. The size found is the inscribed disc of what
  // looks like one grain, so where grains overlap into clumps (the dense case) it is larger.
  EXPECT_GT(l.particle_diameter, 0.5 * 70e-6);
  EXPECT_LT(l.particle_diameter, 1.5 * 180e-6);
  EXPECT_EQ(l.raster.nx, 480);
  EXPECT_EQ(l.raster.ny, 320);
}

INSTANTIATE_TEST_SUITE_P(
    Photos, SyntheticPhoto,
    ::testing::Values(PhotoCase{"clean", 0.6, {}}, PhotoCase{"sparse", 0.25, {}}, PhotoCase{"dense", 0.9, {}},
                      PhotoCase{"blurred", 0.6, {.blur_sigma = 1.0}},
                      PhotoCase{"uneven_light", 0.6, {.light_left = 0.45, .light_right = 1.15, .light_bow = 0.3}},
                      PhotoCase{"noisy", 0.6, {.noise_sigma = 12.0}}, PhotoCase{"jpeg", 0.6, {.jpeg_quality = 60}},
                      PhotoCase{"everything", 0.6,
                                {.blur_sigma = 1.2, .light_left = 0.5, .light_right = 1.1, .light_bow = 0.25,
                                 .noise_sigma = 8.0, .jpeg_quality = 70}},
                      PhotoCase{"light_grains", 0.5, {.noise_sigma = 6.0, .jpeg_quality = 80, .light_particles = true}},
                      // A sparse layer under light falling by half: the flat field's second start.
                      PhotoCase{"sparse_uneven_light", 0.25, {.light_left = 0.5, .light_right = 1.1, .light_bow = 0.25}},
                      PhotoCase{"very_sparse_uneven_light", 0.1, {.light_left = 0.5, .light_right = 1.1}},
                      PhotoCase{"sparse_uneven_noisy", 0.25,
                                {.light_left = 0.5, .light_right = 1.1, .light_bow = 0.25, .noise_sigma = 8.0, .jpeg_quality = 70}},
                      // Blur up to 2 px: measured on the edges and deconvolved.
                      PhotoCase{"blurred_1_5", 0.6, {.blur_sigma = 1.5}}, PhotoCase{"blurred_2", 0.6, {.blur_sigma = 2.0}},
                      PhotoCase{"sparse_blurred_2", 0.25, {.blur_sigma = 2.0}},
                      // Dense: the small patches between grains are smaller than the speck disc.
                      PhotoCase{"dense_blurred_1_5", 0.9, {.blur_sigma = 1.5}},
                      PhotoCase{"dense_blurred_2", 0.9, {.blur_sigma = 2.0}},
                      PhotoCase{"dense_uneven_noisy", 0.9,
                                {.blur_sigma = 1.5, .light_left = 0.5, .light_right = 1.1, .light_bow = 0.25, .noise_sigma = 8.0,
                                 .jpeg_quality = 70}},
                      PhotoCase{"blurred_uneven_noisy", 0.6,
                                {.blur_sigma = 1.5, .light_left = 0.5, .light_right = 1.1, .light_bow = 0.25, .noise_sigma = 8.0,
                                 .jpeg_quality = 70}}),
    [](const ::testing::TestParamInfo<PhotoCase>& i) { return std::string(i.param.name); });

TEST(PhotoLayer, TheBlurIsMeasuredFromTheEdges) {
  // A sharp photo reads below the pixel's own averaging (0.29 px); a Gaussian blur of 1 to
  // 2.5 px is found within 10 % + 0.05 px (it reads a little low: the grains' shading
  // steepens their edges), in a sparse, a half-covered and a dense layer, and through noise.
  for (double cover : {0.25, 0.6, 0.9}) {
    const Scene s = make_scene(480, 320, cover, 11);
    const PhotoLayer sharp = analyse_photo(photograph(s, {}, 5), params(), "sharp");
    ASSERT_TRUE(sharp.blur_sigma_found.has_value());
    EXPECT_LT(*sharp.blur_sigma_found, 0.29) << "cover " << cover;
    EXPECT_GT(sharp.blur_edges, 1000u);
    for (double sigma : {1.0, 1.5, 2.0, 2.5}) {
      const PhotoLayer l = analyse_photo(photograph(s, {.blur_sigma = sigma}, 5), params(), "blurred");
      ASSERT_TRUE(l.blur_sigma_found.has_value());
      EXPECT_NEAR(*l.blur_sigma_found, sigma, 0.1 * sigma + 0.05) << "cover " << cover;
    }
  }
  const Scene s = make_scene(480, 320, 0.6, 12);
  const PhotoLayer noisy = analyse_photo(photograph(s, {.blur_sigma = 1.5, .noise_sigma = 8.0, .jpeg_quality = 70}, 3),
                                         params(), "noisy");
  ASSERT_TRUE(noisy.blur_sigma_found.has_value());
  EXPECT_NEAR(*noisy.blur_sigma_found, 1.5, 0.2);
}

TEST(PhotoLayer, ErrorAgainstBlurCoverAndCamera) {
  // The table of docs/layer-image.md: the error of the empty fraction in points for dark
  // grains (blur alone; with light 50-110 % and a bow, noise 8 and JPEG 70) and light grains
  // (noise 6, JPEG 80), at 25, 60 and 90 % cover, blur 0 to 2 px, two scenes each. Within
  // 1 point where docs/layer-image.md says so; the cells it lists as not yet within 1 point
  // within 2, so that a change that makes them worse is seen.
  struct Row {
    const char* name;
    Camera camera;
  };
  const Row rows[] = {
      {"blur", {}},
      {"uneven", {.light_left = 0.5, .light_right = 1.1, .light_bow = 0.25, .noise_sigma = 8.0, .jpeg_quality = 70}},
      {"light", {.noise_sigma = 6.0, .jpeg_quality = 80, .light_particles = true}}};
  const auto open = [](const std::string& row, double cover, double sigma) {
    return (row == "light" && sigma >= 1.5 && cover > 0.5) || (row == "light" && sigma >= 2.0) ||
           (row == "uneven" && sigma >= 2.0 && cover > 0.5 && cover < 0.8);
  };
  for (const Row& row : rows)
    for (double cover : {0.25, 0.6, 0.9}) {
      std::string line = std::string(row.name) + " " + std::to_string(cover).substr(0, 4) + ":";
      for (double sigma : {0.0, 1.0, 1.5, 2.0})
        for (unsigned seed : {11u, 12u}) {
          const Scene s = make_scene(480, 320, cover, seed);
          Camera c = row.camera;
          c.blur_sigma = sigma;
          const PhotoLayer l = analyse_photo(photograph(s, c, 5), params(!c.light_particles), row.name);
          const double error = 100.0 * (l.patches.empty_fraction - s.empty_truth);
          char cell[32];
          std::snprintf(cell, sizeof cell, " %+.2f", error);
          line += cell;
          EXPECT_LE(std::abs(error), open(row.name, cover, sigma) ? 2.0 : 1.0)
              << row.name << ", cover " << cover << ", sigma " << sigma << " px, scene " << seed;
        }
      std::printf("%s\n", line.c_str());
    }
}

TEST(PhotoLayer, ASmallCalibration) {
  // One small photo (light grains, 60 % cover, blur 2 px) and a small reference: the shift
  // moves the reading towards the truth. ASharpReferenceCalibratesTheBlur holds the larger
  // cells to 1 point; this one is short enough for the sanitizer stage.
  const Camera light{.blur_sigma = 2.0, .noise_sigma = 6.0, .jpeg_quality = 80, .light_particles = true};
  const Scene s = make_scene(240, 160, 0.6, 11);
  const GreyImage img = photograph(s, light, 5);
  PhotoParams p = params(false);
  const PhotoLayer plain = analyse_photo(img, p, "blurred");
  ASSERT_GT(plain.blur_sigma_used, 0.0);
  Camera sharp = light;
  sharp.blur_sigma = 0.0;
  const BlurCalibration cal =
      calibrate_blur_level_shift(photograph(make_scene(240, 160, 0.6, 21), sharp, 7), p, plain.blur_sigma_used,
                                 plain.base_noise_grey, "ref");
  p.level_shift = cal.level_shift;
  const PhotoLayer calibrated = analyse_photo(img, p, "blurred");
  EXPECT_GT(cal.level_shift, 0.0);  // light grains read high: the level goes up
  EXPECT_GE(cal.rounds, 1);
  EXPECT_LT(std::abs(calibrated.patches.empty_fraction - s.empty_truth), std::abs(plain.patches.empty_fraction - s.empty_truth));
}

TEST(PhotoLayer, ASharpReferenceCalibratesTheBlur) {
  // The cells of ErrorAgainstBlurCoverAndCamera that read more than 1 point off without a
  // reference, and a dense one: with a sharp photo of another scene at 60 % cover under the
  // same camera as the reference (--blur-reference), each within 1 point (docs/layer-image.md
  // has the whole table: all 54 cells within 0.73). Without it four of the six are not.
  struct Cell {
    const char* name;
    double cover, sigma;
    Camera camera;
  };
  const Camera uneven{.light_left = 0.5, .light_right = 1.1, .light_bow = 0.25, .noise_sigma = 8.0, .jpeg_quality = 70};
  const Camera light{.noise_sigma = 6.0, .jpeg_quality = 80, .light_particles = true};
  const Cell cells[] = {{"light 25 %", 0.25, 2.0, light},  {"light 60 %", 0.6, 1.5, light},
                        {"light 60 %", 0.6, 2.0, light},   {"light 90 %", 0.9, 2.0, light},
                        {"uneven 60 %", 0.6, 2.0, uneven}, {"dark 90 %", 0.9, 2.0, {}}};
  int off_without = 0;
  for (const Cell& cell : cells) {
    const Scene s = make_scene(480, 320, cell.cover, 11);
    Camera c = cell.camera;
    c.blur_sigma = cell.sigma;
    const GreyImage img = photograph(s, c, 5);
    PhotoParams p = params(!c.light_particles);
    const PhotoLayer plain = analyse_photo(img, p, "blurred");
    ASSERT_GT(plain.blur_sigma_used, 0.0) << cell.name;
    const GreyImage reference = photograph(make_scene(480, 320, 0.6, 21), cell.camera, 7);
    const BlurCalibration cal = calibrate_blur_level_shift(reference, p, plain.blur_sigma_used, plain.base_noise_grey, "ref");
    p.level_shift = cal.level_shift;
    const PhotoLayer calibrated = analyse_photo(img, p, "blurred");
    const double before = 100.0 * (plain.patches.empty_fraction - s.empty_truth);
    const double after = 100.0 * (calibrated.patches.empty_fraction - s.empty_truth);
    EXPECT_LE(std::abs(after), 1.0) << cell.name << ", sigma " << cell.sigma << ": " << before << " -> " << after
                                    << " points (shift " << cal.level_shift << ")";
    EXPECT_LT(std::abs(after), std::abs(before)) << cell.name << ", sigma " << cell.sigma;
    off_without += std::abs(before) > 1.0 ? 1 : 0;
    EXPECT_NE(calibrated.level_shift_grey, 0.0);
  }
  EXPECT_GE(off_without, 4);
  // A blur that is no blur is refused; so is a shift on a layer with too little open base
  // to set its grey scale.
  const GreyImage reference = photograph(make_scene(480, 320, 0.6, 21), light, 7);
  const PhotoParams p = params(false);
  EXPECT_THROW(calibrate_blur_level_shift(reference, p, 0.0, 6.0, "ref"), std::invalid_argument);
  PhotoParams shifted = params();
  shifted.level_shift = 0.05;
  GreyImage covered;  // one grain over all but an 8 x 8 px patch of base
  covered.width = 200;
  covered.height = 100;
  covered.pixels.assign(200 * 100, 40);
  for (int j = 40; j < 48; ++j)
    for (int i = 90; i < 98; ++i) covered.pixels[static_cast<std::size_t>(j) * 200 + i] = 220;
  try {
    analyse_photo(covered, shifted, "full.png");
    ADD_FAILURE() << "a shift on a layer without open base was applied";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("full.png: a level shift needs at least 100 pixels of open base"), std::string::npos)
        << e.what();
  }
  PhotoParams bad = params();
  bad.level_shift = 0.7;
  EXPECT_THROW(analyse_photo(reference, bad, "bad"), std::invalid_argument);
}

TEST(PhotoLayer, DeconvolutionCutsTheBlursBias) {
  // At sigma = 2 px on half-covered layers the empty fraction reads 1.1-1.4 points low
  // without the deconvolution; with it, within 0.8 and at most 0.7 of that. Switched off
  // (--blur-sigma 0) the old reading comes back; a sharp photo is left alone.
  for (unsigned seed : {11u, 12u}) {
    const Scene s = make_scene(480, 320, 0.6, seed);
    const GreyImage img = photograph(s, {.blur_sigma = 2.0}, 5);
    PhotoParams off = params();
    off.blur_sigma = 0.0;
    const PhotoLayer raw = analyse_photo(img, off, "off");
    const PhotoLayer corrected = analyse_photo(img, params(), "on");
    EXPECT_EQ(raw.blur_sigma_used, 0.0);
    EXPECT_NEAR(corrected.blur_sigma_used, 2.0, 0.25);
    const double before = std::abs(raw.patches.empty_fraction - s.empty_truth);
    const double after = std::abs(corrected.patches.empty_fraction - s.empty_truth);
    EXPECT_GT(before, 0.010) << "seed " << seed;
    EXPECT_LT(after, 0.008) << "seed " << seed;
    EXPECT_LT(after, 0.7 * before) << "seed " << seed;
    EXPECT_EQ(analyse_photo(photograph(s, {}, 5), params(), "sharp").blur_sigma_used, 0.0);
  }
  PhotoParams bad = params();
  bad.blur_sigma = -1.0;
  EXPECT_THROW(analyse_photo(photograph(make_scene(120, 80, 0.5, 1), {}, 1), bad, "bad"), std::invalid_argument);
}

TEST(PhotoLayer, UnevenLightNeedsTheFlatField) {
  // Light falling to 45 % across the image: one global level misreads the dark side, and
  // auto picks the flat field because it separates the classes better.
  const Scene s = make_scene(480, 320, 0.5, 3);
  const GreyImage img = photograph(s, {.light_left = 0.4, .light_right = 1.2, .light_bow = 0.3}, 2);
  PhotoParams p = params();
  p.threshold = PhotoThreshold::otsu;
  const PhotoLayer global = analyse_photo(img, p, "uneven");
  p.threshold = PhotoThreshold::automatic;
  const PhotoLayer chosen = analyse_photo(img, p, "uneven");
  EXPECT_EQ(chosen.threshold_used, PhotoThreshold::flat_field);
  EXPECT_GT(chosen.separability_flat, chosen.separability_grey);
  EXPECT_GT(chosen.illumination_range, 2.0);
  EXPECT_NEAR(chosen.patches.empty_fraction, s.empty_truth, 0.01);
  EXPECT_GT(std::abs(global.patches.empty_fraction - s.empty_truth), 0.02);
}

TEST(PhotoLayer, SpecksAreRemovedAndCounted) {
  // Bright dust on the grains and dark dust on the base, each 4x4 px (the median filter alone
  // would take 2x2): gone, and counted.
  const Scene s = make_scene(480, 320, 0.5, 4);
  GreyImage img = photograph(s, {}, 1);
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> ui(0, 476), uj(0, 316);
  int dark_on_base = 0, light_on_grain = 0;
  for (int k = 0; k < 400; ++k) {
    const int i = ui(rng), j = uj(rng);
    const bool on_grain = img.pixels[static_cast<std::size_t>(j) * 480 + i] < 128;
    for (int dj = 0; dj < 4; ++dj)
      for (int di = 0; di < 4; ++di) img.pixels[static_cast<std::size_t>(j + dj) * 480 + i + di] = on_grain ? 250 : 10;
    (on_grain ? light_on_grain : dark_on_base) += 1;
  }
  const PhotoLayer l = analyse_photo(img, params(), "specks");
  SCOPED_TRACE("grains " + std::to_string(l.particle_diameter * 1e6) + " um, specks below " +
               std::to_string(l.speck_size * 1e6) + " um");
  EXPECT_NEAR(l.patches.empty_fraction, s.empty_truth, 0.01);
  EXPECT_GT(l.specks_filled, static_cast<std::size_t>(light_on_grain / 2));
  EXPECT_GT(l.specks_cleared, static_cast<std::size_t>(dark_on_base / 2));
  // Without the speck filter each one would be a patch of its own.
  PhotoParams none = params();
  none.speck_size = 0.0;
  EXPECT_GT(analyse_photo(img, none, "specks").patches.patches.size(), l.patches.patches.size() + 100);
}

TEST(PhotoLayer, SmallPatchesBetweenDenseGrainsStay) {
  // At 90 % cover the grains merge into clumps, the grain size found is theirs (212 um for
  // 70-180 um grains) and its speck disc (a quarter of it) is larger than many of the real
  // patches between the grains. They look like the open base, so they stay: before
  // 2026-12-24 they were filled and the sharp photo read 1.0 point low.
  for (unsigned seed : {11u, 12u}) {
    const Scene s = make_scene(480, 320, 0.9, seed);
    const PhotoLayer l = analyse_photo(photograph(s, {}, 5), params(), "dense");
    EXPECT_NEAR(l.patches.empty_fraction, s.empty_truth, 0.004) << "seed " << seed;
    EXPECT_GT(l.small_patches_kept, 20u) << "seed " << seed;
    const double speck_px = l.speck_size / 5e-6;
    const auto below = std::count_if(l.patches.patches.begin(), l.patches.patches.end(), [&](const Patch& p) {
      return p.area / 25e-12 < 0.25 * std::numbers::pi * speck_px * speck_px;
    });
    EXPECT_EQ(static_cast<std::size_t>(below), l.small_patches_kept) << "seed " << seed;
  }
}

TEST(PhotoLayer, RoiAndProfile) {
  // Left half covered, right half empty: the profile steps from 0 to 1; the ROI's region
  // starts at its first pixel.
  GreyImage img;
  img.width = 200;
  img.height = 100;
  img.pixels.assign(200 * 100, 220);
  for (int j = 0; j < 100; ++j)
    for (int i = 0; i < 100; ++i) img.pixels[static_cast<std::size_t>(j) * 200 + i] = 40;
  PhotoParams p = params();
  p.roi = std::array<int, 4>{50, 10, 150, 90};
  p.profile_bin = 10 * 5e-6;
  const PhotoLayer l = analyse_photo(img, p, "halves");
  EXPECT_DOUBLE_EQ(l.patches.empty_fraction, 0.5);
  EXPECT_DOUBLE_EQ(l.raster.region.x_min, 50 * 5e-6);
  EXPECT_DOUBLE_EQ(l.raster.region.width, 80 * 5e-6);
  ASSERT_EQ(l.profile_x.size(), 10u);
  EXPECT_DOUBLE_EQ(l.profile_empty.front(), 0.0);
  EXPECT_DOUBLE_EQ(l.profile_empty.back(), 1.0);
  ASSERT_EQ(l.patches.patches.size(), 1u);
  const Patch& patch = l.patches.patches[0];
  EXPECT_NEAR(patch.equivalent_diameter, std::sqrt(4.0 * 50 * 80 * 25e-12 / std::numbers::pi), 1e-12);
  EXPECT_NEAR(patch.elongation, 80.0 / 50.0, 1e-3);                    // a 50 x 80 px block: long along y
  EXPECT_NEAR(std::abs(patch.orientation), std::numbers::pi / 2, 1e-9);
}

TEST(PhotoLayer, BadInputNamesTheOption) {
  const Scene s = make_scene(120, 80, 0.5, 1);
  const GreyImage img = photograph(s, {}, 1);
  auto message = [&](PhotoParams p, const GreyImage& g) {
    try {
      analyse_photo(g, p, "photo.png");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  PhotoParams p = params();
  p.pixel_size = 0.0;
  EXPECT_NE(message(p, img).find("--pixel-size"), std::string::npos);
  p = params();
  p.pixel_size = std::nan("");
  EXPECT_NE(message(p, img).find("--pixel-size"), std::string::npos);
  p = params();
  p.roi = std::array<int, 4>{0, 0, 121, 80};
  EXPECT_NE(message(p, img).find("--roi"), std::string::npos);
  p.roi = std::array<int, 4>{10, 10, 10, 20};
  EXPECT_NE(message(p, img).find("--roi"), std::string::npos);
  GreyImage flat = img;
  std::fill(flat.pixels.begin(), flat.pixels.end(), 128);
  EXPECT_NE(message(params(), flat).find("photo.png: no contrast"), std::string::npos);
  // Pure noise has grey levels but no two classes.
  GreyImage noise = img;
  std::mt19937 rng(2);
  std::normal_distribution<double> n(128.0, 20.0);
  for (auto& v : noise.pixels) v = static_cast<std::uint8_t>(std::clamp(n(rng), 0.0, 255.0));
  EXPECT_NE(message(params(), noise).find("no contrast"), std::string::npos);
  EXPECT_THROW(read_grey_image("/nonexistent/photo.png"), jam::IoError);
}

TEST(LayerRender, LayerImageOfTheRenderAgreesWithTheAnalysis) {
  // A layer of spheres of 40-90 um on a 2 x 1 mm periodic region, rasterised as `analyse`
  // does, rendered, and measured back as a photo.
  LayerAnalysis a;
  a.region = {0.0, 2e-3, 0.0, 1e-3, true};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0.0, 2e-3), uy(0.0, 1e-3), ur(20e-6, 45e-6);
  std::vector<Disc> discs;
  for (int k = 0; k < 260; ++k) {
    const LayerParticle p{k, ux(rng), uy(rng), 0.0, ur(rng)};
    a.particles.push_back({p.id, p.x, p.y, p.r, p.r});
    discs.push_back({p.x, p.y, p.r});
  }
  a.raster = rasterize(discs, a.region, 2e-6);
  const double empty = a.raster.empty_fraction();
  const RenderSize size = render_size(a);
  EXPECT_EQ(size.nx, a.raster.nx);
  const GreyImage img = render_layer(a, size);
  PhotoParams p;
  p.pixel_size = size.pixel_size;
  const PhotoLayer l = analyse_photo(img, p, "render");
  EXPECT_NEAR(l.patches.empty_fraction, empty, 0.005);
  // A render shrunk to fit fewer pixels still agrees.
  const RenderSize small = render_size(a, 100'000);
  EXPECT_LE(static_cast<std::size_t>(small.nx) * small.ny, 100'000u);
  p.pixel_size = small.pixel_size;
  EXPECT_NEAR(analyse_photo(render_layer(a, small), p, "small render").patches.empty_fraction, empty, 0.005);
}

}  // namespace test_photo_layer
