#pragma once
#include <string>

#include "sim/scene.hpp"

namespace jam::app {

// Builds the world, runs it to scene.run.duration with progress, prints the
// summary and writes the outputs into out_dir.
void run_scene(const Scene& scene, const std::string& out_dir, bool progress);

}  // namespace jam::app
