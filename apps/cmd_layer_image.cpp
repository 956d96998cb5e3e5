// jamscope layer-image: a photo of a spread layer (or a render) measured like a simulated
// layer: empty area, patches, profile along x, an overlay (analysis/layer/photo_layer.hpp).
#include <array>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "analysis/layer/photo_layer.hpp"
#include "analysis/layer/photo_outputs.hpp"
#include "apps/commands.hpp"
#include "sim/schema/number_text.hpp"
#include "apps/number_option.hpp"
#include "sim/schema/errors.hpp"

namespace jam::app {

namespace {

struct LayerImageOptions {
  std::string photo, out, roi_text, particles = "dark", threshold = "auto", blur_reference;
  double pixel_size = 0.0, speck_size = -1.0, profile_bin = -1.0, blur_sigma = -1.0;
  bool speck_given = false, bin_given = false, blur_given = false;
};

std::array<int, 4> parse_roi(const std::string& text) {
  std::array<int, 4> v{};
  std::istringstream in(text);
  std::string part;
  for (std::size_t k = 0; k < 4; ++k) {
    if (!std::getline(in, part, ',')) throw Error("--roi: expected X0,Y0,X1,Y1 (four pixel indices), got '" + text + "'");
    std::size_t used = 0;
    try {
      v[k] = std::stoi(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size())
      throw Error("--roi: expected X0,Y0,X1,Y1 (four whole pixel indices), got '" + text + "'");
  }
  if (std::getline(in, part)) throw Error("--roi: expected four numbers X0,Y0,X1,Y1, got '" + text + "'");
  return v;
}

void run_layer_image(const LayerImageOptions& o) {
  layer::PhotoParams params;
  params.pixel_size = o.pixel_size;
  if (!o.roi_text.empty()) params.roi = parse_roi(o.roi_text);
  params.particles_dark = o.particles == "dark";
  params.threshold = o.threshold == "otsu"         ? layer::PhotoThreshold::otsu
                     : o.threshold == "flat-field" ? layer::PhotoThreshold::flat_field
                                                   : layer::PhotoThreshold::automatic;
  if (o.speck_given) params.speck_size = o.speck_size;
  if (o.bin_given) params.profile_bin = o.profile_bin;
  if (o.blur_given) params.blur_sigma = o.blur_sigma;

  const layer::GreyImage image = layer::read_grey_image(o.photo);
  layer::PhotoLayer l;
  try {
    l = layer::analyse_photo(image, params, o.photo);
  } catch (const std::invalid_argument& e) {
    throw Error(e.what());
  }
  layer::PhotoChoices choices{o.photo, o.particles, o.threshold, o.speck_given, o.bin_given, o.blur_reference, {}, {}};
  if (!o.blur_reference.empty()) {
    // Read also when the photo turns out sharp: a bad reference is an error either way.
    const layer::GreyImage reference = layer::read_grey_image(o.blur_reference);
    if (l.blur_sigma_used > 0.0) {
      try {
        choices.calibration =
            layer::calibrate_blur_level_shift(reference, params, l.blur_sigma_used, l.base_noise_grey, o.blur_reference);
        params.level_shift = choices.calibration->level_shift;
        l = layer::analyse_photo(image, params, o.photo);
      } catch (const std::invalid_argument& e) {
        throw Error(std::string("--blur-reference: ") + e.what());
      }
    } else {
      choices.calibration_skipped = "the photo was not deconvolved (blur below 0.5 px, or --blur-sigma 0): nothing to calibrate";
    }
  }
  layer::write_photo_outputs(o.out, image, l, choices, o.pixel_size);

  const int w = l.roi[2] - l.roi[0], h = l.roi[3] - l.roi[1];
  std::printf("%s: %d x %d px of %.3g um (%.3f x %.3f mm)\n", o.photo.c_str(), w, h, o.pixel_size * 1e6,
              w * o.pixel_size * 1e3, h * o.pixel_size * 1e3);
  std::printf("  threshold      %s at grey %.0f (separability %.3f raw", layer::photo_threshold_name(l.threshold_used),
              l.threshold_grey, l.separability_grey);
  if (o.threshold != "otsu")
    std::printf(", %.3f flat-field; fitted light varies %.2fx", l.separability_flat, l.illumination_range);
  std::printf(")\n  particles      %s, about %.0f um across; specks below %.0f um removed: %zu filled, %zu cleared"
              " (%zu small patches that look like the base kept)\n",
              o.particles.c_str(), l.particle_diameter * 1e6, l.speck_size * 1e6, l.specks_filled, l.specks_cleared,
              l.small_patches_kept);
  if (l.blur_sigma_found) {
    const std::string what = l.blur_sigma_used > 0.0
                                 ? "deconvolved (Wiener) with sigma " + schema::fixed(l.blur_sigma_used, 2) + " px"
                                 : std::string("below 0.5 px or switched off: not deconvolved");
    std::printf("  edge blur      sigma %.2f px (%.3g um) from %zu edge pixels; %s\n", *l.blur_sigma_found,
                *l.blur_sigma_found * o.pixel_size * 1e6, l.blur_edges, what.c_str());
  }
  if (choices.calibration) {
    const layer::BlurCalibration& c = *choices.calibration;
    std::printf("  blur reference %s: %.2f %% empty sharp, %.2f %% blurred as this photo; level shifted by %+.1f grey\n",
                o.blur_reference.c_str(), 100.0 * c.reference_empty, 100.0 * c.blurred_empty_unshifted, l.level_shift_grey);
  } else if (!o.blur_reference.empty()) {
    std::printf("  blur reference not used: %s\n", choices.calibration_skipped.c_str());
  }
  std::printf("  empty area     %.2f %% in %zu patches (largest %.4g mm2)\n", 100.0 * l.patches.empty_fraction,
              l.patches.patches.size(), l.patches.patches.empty() ? 0.0 : l.patches.patches.front().area * 1e6);
  std::printf("  wrote          %s/{summary.json, patches.csv, layer_profile.csv, overlay.png}\n", o.out.c_str());
}

}  // namespace

void add_layer_image_command(CLI::App& app) {
  auto o = std::make_shared<LayerImageOptions>();
  CLI::App* cmd = app.add_subcommand(
      "layer-image", "Measure a photo of a spread layer (or a render) like a simulated one: empty area, empty patches "
                     "(area, size, elongation, orientation), the empty fraction along x, an overlay");
  cmd->footer(
      "Thresholding is automatic: Otsu, or Otsu after a fitted flat-field correction when that separates the two "
      "phases better (uneven light); specks smaller than a quarter of the particle size found are removed, except small "
      "empty components that look like the open base (patches between dense grains). Every "
      "choice and its value is in summary.json (docs/layer-image.md).\n"
      "Examples:\n"
      "  jamscope layer-image layer.jpg --pixel-size 5e-6 --out photo1\n"
      "  jamscope layer-image layer.tif --pixel-size 5e-6 --roi 100,50,1900,650 --particles light --out photo2\n"
      "  jamscope layer-image run1/analysis/layer_render.png --pixel-size 4.2e-6 --out render-check\n"
      "  jamscope layer-image blurred.png --pixel-size 5e-6 --particles light --blur-reference sharp.png --out photo3");
  cmd->add_option("photo", o->photo, "the image (PNG, JPEG, TIFF, BMP; read as grey levels)")->required();
  add_exact_number(cmd, "--pixel-size", o->pixel_size, "edge of one pixel on the layer [m]")->required();
  cmd->add_option("--roi", o->roi_text, "the part to measure, pixels X0,Y0,X1,Y1 (X1, Y1 excluded); default the whole image");
  cmd->add_option("--particles", o->particles, "whether the particles are darker or lighter than the base")
      ->check(CLI::IsMember({"dark", "light"}))
      ->default_str("dark");
  cmd->add_option("--threshold", o->threshold, "auto (the better separated of the two), otsu, or flat-field")
      ->check(CLI::IsMember({"auto", "otsu", "flat-field"}))
      ->default_str("auto");
  add_exact_number(cmd, "--speck-size", o->speck_size,
                   "components of either phase smaller than a disc this wide are removed [m]; default a quarter "
                   "of the particle size found, keeping small empty components that look like the open base")
      ->each([o](const std::string&) { o->speck_given = true; });
  add_exact_number(cmd, "--blur-sigma", o->blur_sigma,
                   "Gaussian blur of the photo to deconvolve [px]; default the one measured on its edges (0: none)")
      ->each([o](const std::string&) { o->blur_given = true; });
  cmd->add_option("--blur-reference", o->blur_reference,
                  "a sharp photo of the same powder under the same light and pixel size: blurred as this photo is, it "
                  "tells how far the blur moves the reading, and the edges' level is shifted to undo it")
      ->check(CLI::ExistingFile);
  add_exact_number(cmd, "--profile-bin", o->profile_bin, "x bin of layer_profile.csv [m]; default twice the particle size found")
      ->each([o](const std::string&) { o->bin_given = true; });
  cmd->add_option("--out", o->out, "output folder (created when missing)")->required();
  cmd->callback([o] { run_layer_image(*o); });
}

}  // namespace jam::app
