#include "apps/study_reanalyse.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "analysis/pipeline/analysis_outputs.hpp"
#include "analysis/report/pool_report.hpp"
#include "analysis/pool/pooled.hpp"
#include "analysis/stats/statistics.hpp"
#include "analysis/formats/case_record.hpp"
#include "analysis/report/case_report.hpp"
#include "analysis/formats/html.hpp"
#include "analysis/report/measured_layers.hpp"
#include "analysis/report/study_report.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/atomic_file.hpp"

namespace jam::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* stamp_schema = "jamscope.reanalyse/1";

std::string fingerprint(const std::string& self) {
  std::error_code ec;
  const auto size = fs::file_size(self, ec);
  const auto time = fs::last_write_time(self, ec).time_since_epoch().count();
  return self + "|" + std::to_string(size) + "|" + std::to_string(time);
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return nullptr;
  return json::parse(in, nullptr, false);
}

std::vector<std::string> string_list(const json& j, const char* key) {
  std::vector<std::string> out;
  if (j.is_object() && j.contains(key) && j[key].is_array())
    for (const json& v : j[key])
      if (v.is_string()) out.push_back(v.get<std::string>());
  return out;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

void analyse_case(const fs::path& c, const fs::path& out, const pipeline::AnalysisParams& params, const char* how) {
  pipeline::OutputOptions opt;
  opt.invocation = {{"command", std::string("jamscope study --reanalyse") + how}};
  pipeline::analyse_to_directory((c / "run.h5").string(), out, params, opt);
}

}  // namespace

ReanalyseOutcome reanalyse_study(const fs::path& dir, const std::string& self, const ReanalyseOptions& options) {
  if (!fs::is_directory(dir / "cases"))
    throw IoError(dir.string() + ": not a study folder (expected cases/ inside, as jamscope study writes it)");
  std::vector<fs::path> all;
  for (const auto& e : fs::directory_iterator(dir / "cases"))
    if (e.is_directory()) all.push_back(e.path());
  std::sort(all.begin(), all.end());

  const fs::path stamp_file = dir / "reanalyse.json";
  json stamp = read_json(stamp_file);
  const std::string print = fingerprint(self);
  if (!stamp.is_object() || stamp.value("schema", "") != stamp_schema || stamp.value("analysis", "") != print)
    stamp = {{"schema", stamp_schema}, {"analysis", print}, {"done", json::array()}, {"done_study_scale", json::array()},
             {"study_noise", nullptr}};
  const auto save = [&] { schema::write_file_atomically(stamp_file, stamp.dump(2) + "\n"); };

  ReanalyseOutcome out;
  out.cases = all.size();
  std::vector<fs::path> ready;
  for (const fs::path& c : all) {
    const auto rec = formats::read_case_record(c);
    const std::string name = c.filename().string();
    if (!rec || (rec->state != "done" && rec->state != "analysed") || !fs::is_regular_file(c / "run.h5")) {
      std::printf("  left out  %-34s (not finished: nothing to analyse)\n", name.c_str());
      ++out.left_out;
      continue;
    }
    ready.push_back(c);
    if (contains(string_list(stamp, "done"), name)) {
      ++out.skipped;
      continue;
    }
    analyse_case(c, c / "analysis", pipeline::AnalysisParams{}, "");
    report::write_case_report(c);
    stamp["done"].push_back(name);
    save();
    ++out.analysed;
    std::printf("  analysed  %-34s\n", name.c_str());
    std::fflush(stdout);
  }

  const json study = read_json(dir / "study.json");
  const std::string title = study.is_object() && study.contains("title") && study["title"].is_string()
                                ? study["title"].get<std::string>()
                                : "jamscope study, reanalysed";
  std::vector<report::MeasuredLayer> measured;
  std::optional<report::ReferenceStudy> reference;
  if (study.is_object() && study.contains("measured"))
    measured = report::measured_from_json(study["measured"], (dir / "study.json").string());
  if (study.is_object() && study.contains("reference"))
    reference = report::reference_from_json(study["reference"], (dir / "study.json").string());

  if (options.study_scale) {
    std::vector<double> sigmas;
    for (const fs::path& c : ready) {
      const json s = read_json(c / "analysis" / "summary.json");
      const json* r = s.is_object() && s.contains("parameters") ? &s["parameters"]["resolved"] : nullptr;
      if (r && r->is_object() && r->contains("noise") && (*r)["noise"].is_number()) sigmas.push_back((*r)["noise"].get<double>());
    }
    if (sigmas.empty()) throw IoError(dir.string() + ": no case has a noise sigma (parameters.resolved.noise): no study scale");
    const double sigma = stats::median(sigmas);
    out.study_noise = sigma;
    if (!stamp["study_noise"].is_number() || stamp["study_noise"].get<double>() != sigma) {
      stamp["study_noise"] = sigma;
      stamp["done_study_scale"] = json::array();
      save();
    }
    pipeline::AnalysisParams p;
    p.events.noise = sigma;
    std::vector<fs::path> scaled;
    for (const fs::path& c : ready) {
      const std::string name = c.filename().string();
      scaled.push_back(c / "analysis_study_scale");
      if (contains(string_list(stamp, "done_study_scale"), name)) continue;
      analyse_case(c, c / "analysis_study_scale", p, " --study-scale");
      stamp["done_study_scale"].push_back(name);
      save();
      std::printf("  analysed  %-34s (study scale)\n", name.c_str());
      std::fflush(stdout);
    }
    const pool::PoolInputs in = pool::read_pool_inputs(scaled);
    if (in.cases.size() >= 2) {
      pool::PooledResult r = pool::pool_cases(in, pool::PoolParams{});
      char text[32];
      std::snprintf(text, sizeof text, "%.4g", sigma);
      r.notes.insert(r.notes.begin(), std::string("study scale: every case analysed with noise sigma ") + text +
                                          " N, the median of the cases' own sigma (" + std::to_string(sigmas.size()) +
                                          " cases); jams are peaks of 5 sigma on that one scale");
      report::write_pool_outputs(dir / "pooled_study_scale", r, title + " (one jam scale for the study)", measured);
    }
  }
  out.report = report::write_study_report(dir, all, title, measured, reference).html;
  return out;
}

}  // namespace jam::app
