// `--set key=value` (one assignment per line) on each preset, then the case check and the
// derived timeline the run and the dump's /parameters use.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "apps/case_options.hpp"
#include "sim/schema/errors.hpp"
#include "sim/scene/spreading_case.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* presets[] = {"smoke", "quick", "paper"};
  std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  try {
    jam::SpreadingCase c = jam::spreading_preset(presets[data[0] % 3]);
    for (std::string line; std::getline(in, line);) jam::app::apply_case_setting(c, line);
    (void)jam::check_spreading_case(c);
    (void)jam::spreading_layout(c);
  } catch (const jam::Error&) {
  }
  return 0;
}
