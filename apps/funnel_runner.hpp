#pragma once
// The funnel test end to end in its own folder: simulate (DIR/run.h5, resumed from
// its checkpoint when a previous attempt stopped) until the heap is at rest, then
// measure its angle of repose (DIR/repose.json and the figures). DIR/funnel_run.json
// records the inputs, the stage reached, the cost and the outcome after every stage,
// so a rerun does only what is left and refuses a folder that holds another test.
// `jamscope repose --preset funnel` is one test; `jamscope calibrate` runs many.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/scene/funnel_case.hpp"

namespace jam::app {

// The preset with the --set values applied, in order; checked (ConfigError before any work).
FunnelCase funnel_case_from(const std::string& preset, const std::vector<std::string>& sets);
std::vector<std::string> funnel_setting_keys();

struct FunnelRunOptions {
  int threads = 0;
  bool progress = true;
  bool overwrite = false;
  std::string command;  // the command line that runs (or continues) this test
};

struct FunnelOutcome {
  nlohmann::json record;     // DIR/funnel_run.json as written last
  bool interrupted = false;  // Ctrl-C during the simulation: rerun to continue
};

// `measure(dump, dir)` measures the heap and returns repose.json's object.
FunnelOutcome run_funnel(const std::string& preset, const std::vector<std::string>& sets,
                         const std::filesystem::path& dir, const FunnelRunOptions& options,
                         const std::function<nlohmann::json(const std::string& dump, const std::string& dir)>& measure);

}  // namespace jam::app
