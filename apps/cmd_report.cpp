// jamscope report: rewrites report.html of a case folder (from case.json and analysis/) or
// of a study folder (from study.json's cases), without simulating or analysing again; for
// a report made by an older jamscope, or one whose figures should be redrawn.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/report/case_report.hpp"
#include "analysis/report/study_report.hpp"
#include "apps/commands.hpp"
#include "sim/schema/errors.hpp"

namespace jam::app {

namespace fs = std::filesystem;

namespace {

fs::path rewrite_study_report(const fs::path& dir, const std::string& measured_csv, const std::string& beside) {
  const fs::path p = dir / "study.json";
  std::ifstream in(p);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw IoError(p.string() + ": not JSON (" + e.what() + ")");
  }
  if (!j.contains("cases") || !j["cases"].is_array())
    throw IoError(p.string() + ": no 'cases' array (expected the study.json that 'jamscope study' writes)");
  std::vector<fs::path> cases;
  for (const nlohmann::json& c : j["cases"]) {
    if (!c.is_object() || !c.contains("folder") || !c["folder"].is_string())
      throw IoError(p.string() + ": a case without a 'folder' string in 'cases'");
    cases.push_back(dir / c["folder"].get<std::string>());
  }
  const std::string title = j.contains("title") && j["title"].is_string() ? j["title"].get<std::string>() : dir.string();
  // Measured layers given now replace those of the last report; else those are kept.
  const std::vector<report::MeasuredLayer> measured =
      measured_csv.empty() ? report::measured_from_json(j.contains("measured") ? j["measured"] : nlohmann::json(), p.string())
                           : report::read_measured_layers(measured_csv);
  // The same for the study drawn beside.
  const std::optional<report::ReferenceStudy> reference =
      beside.empty() ? report::reference_from_json(j.contains("reference") ? j["reference"] : nlohmann::json(), p.string())
                     : std::optional<report::ReferenceStudy>(report::read_reference_study(beside));
  return report::write_study_report(dir, cases, title, measured, reference).html;
}

}  // namespace

void add_report_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("report", "Rewrite report.html of a case or a study folder from its files "
                                           "(no simulation, no analysis)");
  cmd->footer(
      "Examples:\n"
      "  jamscope report jamscope-run        (a case folder: case.json + analysis/)\n"
      "  jamscope report paper-matrix        (a study folder: study.json and its cases)\n"
      "  jamscope report paper-matrix --measured photos.csv   (with empty areas measured on photos)\n"
      "  jamscope report paper8 --beside quick24   (another study's means +- sd drawn beside, dashed)\n"
      "The interactive figures draw with Vega from Debian's libjs-vega, inlined into the page\n"
      "(JAMSCOPE_VEGA_DIR points elsewhere); the page loads nothing from outside.");
  auto dir = std::make_shared<std::string>();
  auto measured = std::make_shared<std::string>();
  auto beside = std::make_shared<std::string>();
  cmd->add_option("DIR", *dir, "case folder (with case.json) or study folder (with study.json)")->required();
  cmd->add_option("--measured", *measured,
                  "study folders: CSV of empty areas measured on photos, drawn beside the cases (replaces those "
                  "of the last report; format in docs/pipeline.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--beside", *beside,
                  "study folders: another study folder whose (base, gap) means +- sd are drawn beside the cases in "
                  "the gap figures and the headline table (replaces the one of the last report)")
      ->check(CLI::ExistingDirectory);
  cmd->callback([=] {
    const fs::path d(*dir);
    fs::path written;
    if (fs::exists(d / "case.json")) {
      if (!measured->empty()) throw Error("--measured: for a study folder; " + d.string() + " is a case folder");
      if (!beside->empty()) throw Error("--beside: for a study folder; " + d.string() + " is a case folder");
      written = report::write_case_report(d);
    } else if (fs::exists(d / "study.json")) {
      written = rewrite_study_report(d, *measured, *beside);
    } else {
      throw IoError(d.string() + ": neither case.json nor study.json in it (expected a folder of 'jamscope run' or "
                                 "'jamscope study')");
    }
    std::cout << "jamscope: wrote " << written.string() << "\n";
  });
}

}  // namespace jam::app
