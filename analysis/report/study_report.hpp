#pragma once
// The study report: the paper's matrix of cases (gaps x bases x seeds)
// summarised as in its Figs. 3-8. Built from each case's case.json and
// analysis/summary.json, so it can be redone from the files alone.
//
//   DIR/report.html    headline table (beside the paper's values), the study
//                      figures (empty area vs gap, layer PSD per gap vs the
//                      heap, phi vs gap; seeds of one case give mean +- sd)
//                      and per case the force signal, the jammed clusters and
//                      the force over the layer; the events table; failures
//   DIR/study.json     the same numbers, per case and per (gap, base) group, and the
//                      measured layers given
//   DIR/study.csv      one row per case
//   DIR/study_events.csv  one row per event of every case
//   DIR/pooled.json    the paper's claims tested over the analysed cases
//                      (analysis/pool, as `jamscope pool DIR`); the report
//                      shows its verdicts and figures
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/report/measured_layers.hpp"
#include "analysis/report/reference_study.hpp"

namespace jam::report {

struct StudyFiles {
  std::filesystem::path html, json, csv, events_csv;
  std::filesystem::path pooled_json;  // empty when fewer than 2 cases could be pooled
};

// case_dirs: every case folder of the study (finished or not: unfinished
// and failed ones are listed as such, with their error). measured: empty areas of real
// layers, drawn beside the cases; reference: another study drawn beside them (both kept in
// study.json for a later `jamscope report`).
StudyFiles write_study_report(const std::filesystem::path& study_dir,
                              const std::vector<std::filesystem::path>& case_dirs, const std::string& title,
                              const std::vector<MeasuredLayer>& measured = {},
                              const std::optional<ReferenceStudy>& reference = std::nullopt);

}  // namespace jam::report
