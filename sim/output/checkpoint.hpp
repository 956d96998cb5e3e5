#pragma once
// Checkpoints: the dynamic state of a World in one HDF5 file, enough to continue the run
// bit for bit. What a World is built from (pair table, walls' geometry and paths, rough
// base, cell grid, time step, skin) is not stored: it comes from the Scene, so the World
// to load into must first be built by make_world from the same Scene. load_checkpoint then
// overwrites everything that changes while running: the particle arrays in their internal
// order, the pair / cap / wall contact lists with their histories, the positions at the
// last neighbour build, time and step, the removed particles, the rebuild flag and
// counters, and the walls' motion state and forces.
//
// A checkpoint also carries tags from its caller: named integer counters (the dump writer
// keeps its row counts there, so a resumed run knows where the dump stood) and a
// fingerprint text that a resume compares to its own inputs.
//
// Files are written to path.tmp and renamed into place, so a crash while writing leaves the
// previous checkpoint intact. The layout is private to jamscope (format attr
// "jamscope-checkpoint", version 1); docs/dump-format.md describes it.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sim/core/world.hpp"

namespace jam {

struct CheckpointTags {
  std::map<std::string, std::int64_t> counters;
  std::string fingerprint;
  // State of what writes the run's outputs (contact_capture.hpp: the trigger's window and
  // the frames held back), so a resumed run continues it; empty for runs without one.
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<std::int64_t>> ints;
};

// What a checkpoint says about itself, read without loading the state.
struct CheckpointInfo {
  std::int64_t step = 0;
  double time = 0.0;         // [s]
  double time_step = 0.0;    // [s]
  std::size_t particles = 0;  // in the box at the checkpoint
  std::int64_t removed = 0;
  CheckpointTags tags;
};

void save_checkpoint(const std::string& path, const World& world, const CheckpointTags& tags = {});

// Overwrites world's dynamic state. Throws IoError when the file is not a jamscope checkpoint
// or does not fit world (another time step, wall count, particle count at the start, rough
// base or cell grid), naming the file and what differs.
CheckpointTags load_checkpoint(const std::string& path, World& world);

CheckpointInfo read_checkpoint_info(const std::string& path);

}  // namespace jam
