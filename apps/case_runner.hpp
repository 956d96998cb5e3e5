#pragma once
// One case of the spreading study, end to end, in its own folder:
// simulate (DIR/run.h5, resumed from its checkpoint when a previous attempt
// stopped), analyse (DIR/analysis/), report (DIR/report.html). DIR/case.json
// records the inputs and the stage reached after every stage, so a rerun
// does only what is left and refuses a folder that holds another case.
// `jamscope run` is one case; `jamscope study` runs many, each as a child
// `jamscope run` process.
#include <filesystem>
#include <string>

#include "analysis/formats/case_record.hpp"
#include "sim/scene/spreading_case.hpp"

namespace jam::app {

// The preset with the spec's gap, base, seed and overrides; checked
// (ConfigError before any work). Warnings go to stderr.
SpreadingCase spreading_case_of(const formats::CaseSpec& spec);

// Number-based D90 of the heap the case samples [m].
double heap_d90(const SpreadingCase& c);

struct CaseRunOptions {
  int threads = 0;         // 0: the default
  bool progress = true;    // the simulation's progress bar
  bool overwrite = false;  // start the case afresh, whatever DIR holds
};

struct CaseOutcome {
  formats::CaseRecord record;
  bool interrupted = false;  // Ctrl-C during the simulation: rerun to continue
};

// Throws what the stages throw (bad input, a failed simulation); DIR/case.json
// then says "failed" with the message.
CaseOutcome run_case(const formats::CaseSpec& spec, const std::filesystem::path& dir, const CaseRunOptions& options);

// The `jamscope run` command line that runs (or continues) this case.
std::string run_command_for(const formats::CaseSpec& spec, const std::filesystem::path& dir);

// Prints the case's headline numbers and where its report is.
void print_case_headline(const formats::CaseRecord& r, const std::filesystem::path& dir);

}  // namespace jam::app
