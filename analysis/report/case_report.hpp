#pragma once
// DIR/report.html of one case: the headline numbers, the figures of the
// analysis (layer, patches, signal with classified jams, jammed clusters,
// force over the layer) embedded, the event and size tables, the notes.
// Built from DIR/case.json and DIR/analysis/ only, so it can be redone
// without the dump.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/formats/case_record.hpp"

namespace jam::report {

// DIR/analysis/summary.json; throws jam::IoError naming the file.
nlohmann::json read_summary(const std::filesystem::path& case_dir);

// The headline of a case as label/value pairs (SI in the JSON, µm/% here).
std::vector<std::pair<std::string, std::string>> headline(const formats::CaseRecord& r, const nlohmann::json& summary);

std::string case_report_html(const std::filesystem::path& case_dir);
// Writes DIR/report.html; returns its path.
std::filesystem::path write_case_report(const std::filesystem::path& case_dir);

// Small shared formatting: "%.*f", "-" for null.
std::string number_or_dash(const nlohmann::json& v, double scale, int decimals);

}  // namespace jam::report
