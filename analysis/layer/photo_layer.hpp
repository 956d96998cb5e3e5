#pragma once
// A photo of a spread layer (or any render of one) measured like a simulated layer: the
// image is thresholded into particles and base, specks smaller than a fraction of a
// particle are removed, and the result becomes the same coverage raster the dump analysis
// builds (coverage_raster.hpp), so the same patch code (empty_patches.hpp) measures both.
//
// Every choice is automatic and reported with its value:
// - particles dark or light (given): light particles are inverted, so one path follows;
// - the classes: Otsu on the grey levels, or Otsu after a flat-field correction. The
//   flat field is fitted, not guessed: log I = quadratic surface in x, y (the light) + an
//   offset on the particle pixels (their reflectance), by least squares over both phases,
//   with the phases re-classified until they stop changing. The iteration starts twice: from
//   Otsu's classes of the raw image, and from those of the image divided by a quadratic fitted
//   to the brightest grey of each of 8 x 8 tiles (a sparse layer under light falling by half
//   never leaves the first start); the better separated result is kept. "auto" keeps the
//   raw image or the flat field, whichever has its classes better separated (Otsu's
//   between-class share of the variance);
// - the level: the grey of the boundary between those classes, the median midpoint between
//   the two sides of the edge along it (a pixel half covered is half-way between them), not
//   Otsu's level itself;
// - the particle size: twice the area-weighted median inscribed radius of the grains (distance-transform
//   maxima of the particle phase that lie outside the grains already counted);
// - blur: the Gaussian blur of the edges, estimated from the edges themselves: at each
//   boundary pixel, the steepest grey slope nearby over the step between the two sides,
//   whose median is inverted through the slope a step blurred by sigma and averaged over a
//   pixel would show (box_blur_slope in the .cpp). A blur closes the gaps between grains
//   narrower than about two sigmas, so the empty fraction reads low (1-1.5 points at
//   sigma = 1.5-2 px on the tests' photos). A blur found between 0.5 and 3 px is therefore
//   deconvolved (Wiener, with the noise measured on the open base) before the classes and
//   the edges' level are found again (below 0.5 px the pixel's own averaging dominates; past
//   3 px the 6 px over which steps are measured cannot see it);
// - specks: components of either phase smaller than a disc of speck_size (default a
//   quarter of that diameter: highlights on a grain, dust on the base, pixels noise put on
//   the wrong side) join the other phase.
//
// Lengths in metres; the image's x runs along its columns (the spreading direction, as the
// renders of `jamscope analyse` have it), y along its rows. OpenCV stays in the .cpp.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/layer/coverage_raster.hpp"
#include "analysis/layer/empty_patches.hpp"

namespace jam::layer {

enum class PhotoThreshold { automatic, otsu, flat_field };

struct PhotoParams {
  double pixel_size = 0.0;                  // [m] edge of one image pixel; required, > 0
  std::optional<std::array<int, 4>> roi;    // pixels x0, y0, x1, y1 (x1, y1 excluded); whole image when unset
  bool particles_dark = true;               // false: light particles on a dark base
  PhotoThreshold threshold = PhotoThreshold::automatic;
  std::optional<double> speck_size;         // [m] diameter; default a quarter of the particle size found
  std::optional<double> profile_bin;        // [m] x bins of the profile; default twice the particle size found
  std::optional<double> blur_sigma;         // [px] Gaussian blur to undo, in [0, 20]; default the one found (0.5-3 px); 0: none
  // Added to the edges' level, as a fraction of (open base's median - grains' median grey)
  // of the image classified; in [-0.5, 0.5]. Found by calibrate_blur_level_shift.
  double level_shift = 0.0;
};

struct GreyImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // row-major, height rows of width
};

struct PhotoLayer {
  std::string source;                     // the file, for messages and the summary
  int image_width = 0, image_height = 0;  // [px] whole image
  std::array<int, 4> roi{};               // [px] analysed part
  Raster raster;                          // covered = particle
  PatchMap patches;

  PhotoThreshold threshold_used = PhotoThreshold::otsu;
  double threshold_otsu = 0.0;            // Otsu's level, 0-255, on the image it thresholded
  double threshold_grey = 0.0;            // the level used: the edges' own (see the .cpp), or Otsu's, shifted
  double level_shift_grey = 0.0;          // of it, the shift (level_shift x the classes' medians' distance)
  double base_noise_grey = 0.0;           // the open base's raw noise, median over 32 px tiles of 1.4826 x MAD (0: none)
  double separability_grey = 0.0;         // Otsu's between-class share of the variance, raw grey
  double separability_flat = 0.0;         // the same after the flat-field correction
  double illumination_range = 1.0;        // max / min of the fitted light over the roi
  int flat_field_iterations = 0;
  std::optional<double> blur_sigma_found; // [px] from the edges; none without edges to measure
  std::size_t blur_edges = 0;             // boundary pixels the estimate came from
  double blur_sigma_used = 0.0;           // [px] deconvolved; 0: not
  double particle_diameter = 0.0;         // [m] found (twice the area-weighted median inscribed radius)
  std::size_t particle_maxima = 0;        // distance maxima it came from
  double speck_size = 0.0;                // [m] used
  std::size_t specks_filled = 0;          // empty specks that became particle
  std::size_t small_patches_kept = 0;     // empty components below the speck size kept: they look like the base
  std::size_t specks_cleared = 0;         // particle specks that became empty
  double profile_bin = 0.0;               // [m]
  std::vector<double> profile_x, profile_empty;  // bin centres [m], empty fraction per bin
};

// A sharp photo of the same powder under the same light (a reference) tells how blur moves
// this pipeline's reading, which a blurred photo alone cannot (docs/layer-image.md): the
// reference is measured as it is, then blurred by `sigma` px with noise added up to
// `noise` grey levels (the blurred photo's base_noise_grey), and the level_shift that gives
// the blurred reference the sharp one's empty fraction is found by bisection. The blur found
// on the reference is reported (a reference that is not sharp calibrates less well). Throws
// std::invalid_argument when no shift in [-0.5, 0.5] reaches it.
struct BlurCalibration {
  double level_shift = 0.0;
  double reference_empty = 0.0;        // the sharp reference's empty fraction
  double blurred_empty_unshifted = 0.0;  // the blurred reference's, without the shift
  double reference_blur_px = 0.0;      // the blur found on the reference
  double noise_added = 0.0;            // [grey levels]
  int rounds = 0;
};
BlurCalibration calibrate_blur_level_shift(const GreyImage& reference, const PhotoParams& params, double sigma,
                                           double noise, const std::string& source);

// Throws jam::IoError naming the file for an image that cannot be read.
GreyImage read_grey_image(const std::filesystem::path& path);

// Throws std::invalid_argument naming the option ("--pixel-size", "--roi", ...) for a pixel
// size that is not finite and > 0, an ROI outside the image or empty, a speck size or bin
// that is not > 0, a blur sigma outside [0, 20] px, and jam::IoError naming `source` for an image with no contrast (one
// grey level, or grey levels that do not fall into two classes).
PhotoLayer analyse_photo(const GreyImage& image, const PhotoParams& params, const std::string& source);

// The photo (its roi) with the empty patches tinted and outlined, as PNG bytes.
std::vector<std::uint8_t> photo_overlay_png(const GreyImage& image, const PhotoLayer& layer);

const char* photo_threshold_name(PhotoThreshold t);

}  // namespace jam::layer
