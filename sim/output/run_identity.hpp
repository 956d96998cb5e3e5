#pragma once
// What makes a run the run it is, and what it ended in: the fingerprint of its inputs (a
// checkpoint carries it, and a resume with other inputs is refused) and the digest of its
// final state (two runs that print the same digest ended in the same bits).
#include <optional>
#include <string>

#include "sim/core/world.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/spreading_case.hpp"

namespace jam {

// 16 hex digits of FNV-1a over everything the run is made of: the scene (domain, run,
// contact model, materials, interactions, walls and their motion, particles), the spreading
// case's output schedule when there is one, and the rule that may end the run early. Not
// the thread count: results do not depend on it.
std::string run_fingerprint(const Scene& s, const std::optional<SpreadingCase>& c, const std::string& finished_rule);

// 16 hex digits over the positions, velocities and angular velocities by id, every bit.
std::string state_digest(const World& world);

}  // namespace jam
