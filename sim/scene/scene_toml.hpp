#pragma once
// Loading a Scene from a TOML scene file (the format is documented in
// docs/scene-format.md). toml++ stays inside scene_toml.cpp so that only one
// translation unit pays for its headers.
//
// Both loaders keep the whole input in Scene::source_text (every dump stores
// it), reject unknown keys, wrong types and missing required values with a
// ConfigError naming the dotted key, and finish with validate_scene().
#include <string>

#include "sim/scene/scene.hpp"

namespace jam {

// Throws IoError if the file cannot be read, ConfigError for a syntax error
// ("line L, column C") or a bad value.
Scene load_scene_file(const std::string& path);

// `name` stands in for the file name in messages and in Scene::source_file.
Scene load_scene_string(const std::string& text, const std::string& name = "<string>");

}  // namespace jam
