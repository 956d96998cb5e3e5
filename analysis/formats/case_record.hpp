#pragma once
// DIR/case.json: what one case of `jamscope run` or `jamscope study` is (its
// inputs) and how far it got, so a rerun knows what is done and the reports
// know what they show. The inputs are compared on resume: a folder holding
// another case is never silently reused.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace jam::formats {

struct CaseSpec {
  std::string preset = "quick";
  double gap_height = 0.0;  // [m]
  std::string base = "rough";
  std::int64_t seed = 1;
  std::vector<std::string> sets;  // further key=value overrides of the case (SI)

  bool operator==(const CaseSpec&) const = default;
};

// The case's folder name: "gap300um-rough-seed1" (µm rounded to 0.1).
std::string case_name(const CaseSpec& s);

struct CaseRecord {
  CaseSpec spec;
  // The last stage completed: "created" -> "simulated" -> "analysed" -> "done".
  std::string state = "created";
  bool failed = false;               // the last attempt stopped with an error ...
  std::optional<std::string> error;  // ... this one
  int attempts = 0;                  // runs that started (a study retries a failure once)
  double simulate_seconds = 0.0, analyse_seconds = 0.0;  // wall time of the last attempt
  double d90 = 0.0;  // [m] of the sampled heap, for gap/D90
};

nlohmann::json to_json(const CaseRecord& r);
// Throws jam::IoError naming `source` and the key for a malformed record.
CaseRecord case_record_from_json(const nlohmann::json& j, const std::string& source);
// DIR/case.json, or nullopt when the folder has none.
std::optional<CaseRecord> read_case_record(const std::filesystem::path& dir);
void write_case_record(const std::filesystem::path& dir, const CaseRecord& r);

}  // namespace jam::formats
