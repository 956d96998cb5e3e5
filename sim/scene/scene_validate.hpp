#pragma once
// Checks on a Scene that do not depend on where it came from (a TOML file, a
// case builder, a test): physical ranges, references between sections, and
// the initial particle placement. The first problem found is thrown as a
// ConfigError(scene.source_file, key, expected), with keys in the scene
// file's dotted form (`particles[3].radius`, `walls[1].normal`, ...).
//
// The time step against the Rayleigh time is not checked here: that bound
// depends on derived quantities and is the solver's job.
#include "sim/scene/scene.hpp"

namespace jam {

void validate_scene(const Scene& scene);

}  // namespace jam
