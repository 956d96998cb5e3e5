// The scene file (docs/scene-format.md): parsed, checked, validated.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sim/schema/errors.hpp"
#include "sim/scene/scene_toml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)jam::load_scene_string(text, "fuzz.toml");
  } catch (const jam::Error&) {
  }
  return 0;
}
