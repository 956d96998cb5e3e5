#pragma once
// Command-line access to the spreading case: a preset plus overrides, either
// through named options (--gap, --base, ...) or generic --set key=value.
#include <string>
#include <vector>

#include "apps/case_settings.hpp"
#include "sim/scene/spreading_case.hpp"

namespace jam::app {

// Applies "key=value" to the case; throws ConfigError naming the key and the
// expected value. Keys are SpreadingCase's field names (SI units).
void apply_case_setting(SpreadingCase& c, const std::string& assignment);
std::vector<std::string> case_setting_keys();

// The case that --preset, --gap (0: the preset's), --base (empty: the preset's) and each
// --set give, in that order; not yet checked (check_spreading_case).
SpreadingCase spreading_case_from(const std::string& preset, double gap, const std::string& base,
                                  const std::vector<std::string>& sets);
// The same options as shell words ("--preset quick --gap 0.0004 --set seed=2"), for the
// command lines printed or stored (resume hints, exported decks).
std::string case_option_words(const std::string& preset, double gap, const std::string& base,
                              const std::vector<std::string>& sets);

}  // namespace jam::app
