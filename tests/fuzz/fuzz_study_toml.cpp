// The study file of `jamscope study --study FILE`.
#include <cstddef>
#include <cstdint>
#include <string>

#include "apps/study_runner.hpp"
#include "sim/schema/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)jam::app::parse_study_text(text, "fuzz-study.toml");
  } catch (const jam::Error&) {
  }
  return 0;
}
