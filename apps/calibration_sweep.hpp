#pragma once
// `jamscope calibrate`: funnel tests (`jamscope repose --preset funnel`) at the points of a
// grid of one or two varied inputs, or of a list of model choices, each over several
// seeds, as child processes in DIR/points/NAME/seed-S (log in log.txt there), up to `jobs`
// at a time. Resumable: tests whose funnel_run.json says "done" are not rerun, an
// interrupted one continues from its checkpoint. At the end (or on interruption, for what
// is done) DIR/calibration.json, calibration_runs.csv and calibration.png
// (analysis/repose/calibration_map.hpp).
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace jam::app {

struct CalibrationPlan {
  std::string preset = "funnel";
  double target_angle = 42.0;  // [deg]
  // A grid: every combination of the varied inputs' values, the first varying slowest.
  std::vector<std::pair<std::string, std::vector<std::string>>> vary;
  // Or a list of points, each a list of key=value ("default": the preset as it is).
  std::vector<std::vector<std::string>> points;
  std::vector<std::int64_t> seeds{1, 2, 3};
  std::vector<std::string> sets;  // for every test
  int jobs = 1, threads = 1, retries = 1;
};

// "key=lo:hi" (3 values), "key=lo:hi:n" (n evenly spaced values) or "key=a,b,c" (as
// listed, numbers or words); throws ConfigError naming the option.
std::pair<std::string, std::vector<std::string>> parse_vary(const std::string& text);
// "key=value,key=value" or "default".
std::vector<std::string> parse_point(const std::string& text);

struct CalibrationOutcome {
  std::size_t tests = 0, done = 0, failed = 0;
  bool interrupted = false;
  std::filesystem::path json;
};

// `self`: the jamscope executable the tests run with.
CalibrationOutcome run_calibration(const CalibrationPlan& plan, const std::filesystem::path& dir, const std::string& self);

}  // namespace jam::app
