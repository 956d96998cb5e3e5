#pragma once
// Command-line access to the spreading case: a preset plus overrides, either
// through named options (--gap, --base, ...) or generic --set key=value.
#include <string>
#include <vector>

#include "sim/scene/spreading_case.hpp"

namespace jam::app {

// Applies "key=value" to the case; throws ConfigError naming the key and the
// expected value. Keys are SpreadingCase's field names (SI units).
void apply_case_setting(SpreadingCase& c, const std::string& assignment);
std::vector<std::string> case_setting_keys();

BaseType parse_base_type(const std::string& name);

}  // namespace jam::app
