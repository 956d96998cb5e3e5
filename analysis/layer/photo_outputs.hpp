#pragma once
// What `jamscope layer-image` writes for a photo of a layer (docs/layer-image.md), beside
// the simulated layer's outputs (layer_outputs.hpp): summary.json with the measures and every
// choice that made them, the patches, the empty fraction along x and the overlay.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>

#include "analysis/layer/photo_layer.hpp"

namespace jam::layer {

// What the user chose, echoed under "choices".
struct PhotoChoices {
  std::string photo;            // the input file
  std::string particles;        // "dark" or "light"
  std::string threshold_asked;  // "auto", "otsu" or "flat-field"
  bool speck_given = false;     // --speck-size was given
  bool bin_given = false;       // --profile-bin was given
  std::string blur_reference;   // --blur-reference, the sharp photo; empty: none
  std::optional<BlurCalibration> calibration;  // what it gave
  std::string calibration_skipped;             // why it was not used, when given
};

// "input", "layer" (the keys of a simulated layer's summary where they mean the same),
// "choices" and "outputs". pixel_size [m].
nlohmann::json photo_summary_json(const PhotoLayer& l, const PhotoChoices& c, double pixel_size);
// x [m], empty_fraction: one row per profile bin.
std::string photo_profile_csv(const PhotoLayer& l);

// DIR/summary.json, patches.csv, layer_profile.csv and overlay.png, all or none (the folder
// is created when missing). Throws jam::IoError naming what could not be written.
void write_photo_outputs(const std::filesystem::path& dir, const GreyImage& image, const PhotoLayer& l,
                         const PhotoChoices& c, double pixel_size);

}  // namespace jam::layer
