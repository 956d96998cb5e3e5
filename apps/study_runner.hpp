#pragma once
// `jamscope study`: a matrix of cases (gaps x bases x seeds), each one a
// child `jamscope run` process in DIR/cases/NAME (log in NAME/log.txt), up to
// `jobs` at a time. Child processes keep a crash (or an out-of-memory kill)
// of one case from taking the others down.
//   - resumable: cases whose case.json says "done" are not rerun; an
//     interrupted one continues from its checkpoint;
//   - a case that fails is retried once, then reported as failed;
//   - a case whose inputs are impossible (a gap <= 0, a spread beyond the
//     base) is reported as failed before any work, and the others go on;
//   - Ctrl-C (SIGINT/SIGTERM) is passed to the running cases, which stop at
//     a checkpoint; no new case starts; the same command continues.
// At the end (or on interruption, for what is done) DIR/report.html,
// study.json, study.csv and study_events.csv (analysis/report/study_report.hpp).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/formats/case_record.hpp"

namespace jam::app {

struct StudyPlan {
  std::string preset = "smoke";
  std::vector<double> gaps;      // [m]
  std::vector<double> gaps_d90;  // gap heights in D90 of the heap (instead of gaps)
  std::vector<std::string> bases{"rough", "smooth"};
  std::vector<std::int64_t> seeds{1};
  std::vector<std::string> sets;
  int jobs = 1;     // cases at a time
  int threads = 1;  // OpenMP threads per case
  int retries = 1;  // extra attempts for a failing case
  std::string title;
  std::string measured;  // CSV of empty areas measured on photos (analysis/report/measured_layers.hpp)
};

// Reads a study file (TOML: preset, gaps or gaps_d90, bases, seeds, jobs,
// threads, retries, title, and a [set] table of case overrides). Throws
// jam::ConfigError naming the file and key.
StudyPlan load_study_file(const std::string& path);
// The same from the file's text; `path` names it in messages.
StudyPlan parse_study_text(const std::string& text, const std::string& path);

struct StudyOutcome {
  std::size_t cases = 0, done = 0, failed = 0;
  bool interrupted = false;
  std::filesystem::path report;
};

// `self`: the jamscope executable the cases run with.
StudyOutcome run_study(const StudyPlan& plan, const std::filesystem::path& dir, const std::string& self);

}  // namespace jam::app
