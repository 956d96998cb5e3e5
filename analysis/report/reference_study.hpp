#pragma once
// Another study drawn beside this one in the study report's gap figures and headline
// table: e.g. the quick preset's seeds beside one seed of the paper preset, each (base, gap)
// as its mean +- sd over seeds. Read from the other study's study.json ("groups", which
// `jamscope study` and `jamscope report` write), and kept in this study's study.json
// ("reference"), so a later `jamscope report` draws it again.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace jam::report {

struct ReferenceGroup {
  std::string base;
  double gap_height = 0.0;                // [m]
  std::optional<double> gap_over_d90;     // when the other study knew its heap's D90
  std::size_t cases = 0;                  // analysed seeds
  double empty_mean = 0.0;                // [0..1], the image's empty area
  std::optional<double> empty_sd;         // none for one seed
  std::optional<double> phi_mean;         // [m]
};

struct ReferenceStudy {
  std::string label;   // the other study's title
  std::string source;  // its folder, as given
  std::vector<ReferenceGroup> groups;
};

// DIR/study.json of another study. Throws jam::IoError naming the file and the key for a
// missing file, bad JSON, or a group without base, gap_height, cases or an empty area.
ReferenceStudy read_reference_study(const std::filesystem::path& study_dir);

// To and from this study's study.json "reference" (null: none).
nlohmann::json reference_json(const std::optional<ReferenceStudy>& r);
std::optional<ReferenceStudy> reference_from_json(const nlohmann::json& j, const std::string& where);

// The group of `r` at this base and gap: gap / D90 within 0.02 when both know it, else the
// gap within 0.5 um.
const ReferenceGroup* reference_group_at(const ReferenceStudy& r, const std::string& base, double gap_height,
                                         std::optional<double> gap_over_d90);

}  // namespace jam::report
