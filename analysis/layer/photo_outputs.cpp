#include "analysis/layer/photo_outputs.hpp"

#include <numbers>

#include "analysis/formats/staged_files.hpp"
#include "analysis/layer/layer_outputs.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::layer {

std::string photo_profile_csv(const PhotoLayer& l) {
  std::string out = "x,empty_fraction\n";
  for (std::size_t b = 0; b < l.profile_x.size(); ++b)
    out += schema::general(l.profile_x[b], 9) + "," + schema::general(l.profile_empty[b], 9) + "\n";
  return out;
}

nlohmann::json photo_summary_json(const PhotoLayer& l, const PhotoChoices& o, double pixel) {
  const auto& p = l.patches.patches;
  std::size_t larger = 0;
  const double disc = 0.25 * std::numbers::pi * l.particle_diameter * l.particle_diameter;
  for (const auto& patch : p) larger += patch.area > disc ? 1 : 0;
  nlohmann::json j;
  j["input"] = {{"photo", o.photo},
                {"image_width", l.image_width},
                {"image_height", l.image_height},
                {"roi", {l.roi[0], l.roi[1], l.roi[2], l.roi[3]}},
                {"pixel_size", pixel}};
  j["layer"] = {{"empty_area_fraction", l.patches.empty_fraction},
                {"patch_count", p.size()},
                {"largest_patch_area", p.empty() ? 0.0 : p.front().area},
                {"patches_larger_than_particle_disc", larger},
                {"x_min", l.raster.region.x_min},
                {"x_max", l.raster.region.x_max},
                {"y_min", l.raster.region.y_min},
                {"width", l.raster.region.width},
                {"periodic_y", false},
                {"pixel_size", pixel},
                {"profile_bin", l.profile_bin},
                {"particle_diameter", l.particle_diameter}};
  j["choices"] = {
      {"particles", o.particles},
      {"threshold_asked", o.threshold_asked},
      {"threshold", photo_threshold_name(l.threshold_used)},
      {"threshold_grey", l.threshold_grey},
      {"threshold_grey_from", "the median midpoint between the two sides of the boundary of Otsu's classes"},
      {"otsu_grey", l.threshold_otsu},
      {"separability_grey", l.separability_grey},
      {"separability_flat_field", o.threshold_asked == "otsu" ? nlohmann::json() : nlohmann::json(l.separability_flat)},
      {"illumination_range", o.threshold_asked == "otsu" ? nlohmann::json() : nlohmann::json(l.illumination_range)},
      {"flat_field_iterations", l.flat_field_iterations},
      {"particle_diameter", l.particle_diameter},
      {"particle_diameter_from", "twice the area-weighted median inscribed radius of " + std::to_string(l.particle_maxima) +
                                     " grains (distance-transform maxima)"},
      {"blur_sigma", l.blur_sigma_found ? nlohmann::json(*l.blur_sigma_found * pixel) : nlohmann::json()},
      {"blur_sigma_px", l.blur_sigma_found ? nlohmann::json(*l.blur_sigma_found) : nlohmann::json()},
      {"blur_sigma_from", "the steepest slope over the step at " + std::to_string(l.blur_edges) +
                              " boundary pixels (median), as a Gaussian blur of a pixel-averaged step"},
      {"deblur_sigma_px", l.blur_sigma_used},
      {"deblur", l.blur_sigma_used > 0.0 ? "Wiener deconvolution by this Gaussian before the classes"
                                         : "none (blur below 0.5 px, or --blur-sigma 0)"},
      {"speck_size", l.speck_size},
      {"speck_size_from", o.speck_given ? "--speck-size" : "a quarter of particle_diameter"},
      {"specks_filled", l.specks_filled},
      {"small_patches_kept", l.small_patches_kept},
      {"specks_cleared", l.specks_cleared},
      {"patch_connectivity", 4},
      {"profile_bin_from", o.bin_given ? "--profile-bin" : "twice particle_diameter"}};
  if (!o.blur_reference.empty()) {
    nlohmann::json r = {{"photo", o.blur_reference}};
    if (o.calibration) {
      const BlurCalibration& c = *o.calibration;
      r.update({{"empty_area_fraction", c.reference_empty},
                {"blur_sigma_px", c.reference_blur_px},
                {"blurred_by_px", l.blur_sigma_used},
                {"noise_added", c.noise_added},
                {"blurred_empty_area_fraction_unshifted", c.blurred_empty_unshifted},
                {"level_shift", c.level_shift},
                {"level_shift_grey", l.level_shift_grey},
                {"rounds", c.rounds},
                {"from", "the level shift that gives the reference, blurred as this photo is, its sharp empty fraction"}});
    } else {
      r["skipped"] = o.calibration_skipped;
    }
    j["choices"]["blur_reference"] = r;
  }
  j["outputs"] = {{"patches", "patches.csv"}, {"profile", "layer_profile.csv"}, {"overlay", "overlay.png"}};
  return j;
}

void write_photo_outputs(const std::filesystem::path& dir, const GreyImage& image, const PhotoLayer& l,
                         const PhotoChoices& c, double pixel_size) {
  // Everything is measured and encoded before anything is written: a bad photo leaves no output.
  const std::string json = photo_summary_json(l, c, pixel_size).dump(2) + "\n";
  const std::string patches = patches_csv(l.patches);
  const std::string profile = photo_profile_csv(l);
  const std::vector<std::uint8_t> png = photo_overlay_png(image, l);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir.string() + ": cannot create the output folder: " + ec.message());
  formats::StagedFiles staged(dir);
  staged.add("patches.csv", patches);
  staged.add("layer_profile.csv", profile);
  staged.add("overlay.png", png.data(), png.size());
  staged.add("summary.json", json);
  staged.commit();
}

}  // namespace jam::layer
