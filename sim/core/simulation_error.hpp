#pragma once
// The per-step sanity check's error: the run's state became invalid. Solver only; the
// shared errors are in sim/schema/errors.hpp.
#include <cstdint>
#include <string>

#include "sim/schema/errors.hpp"

namespace jam {

// The state of a run became invalid (non-finite value, runaway overlap).
struct SimulationError : Error {
  SimulationError(std::int64_t step, std::int64_t particle_id, const std::string& what)
      : Error("simulation stopped at step " + std::to_string(step) + ", particle id " +
              std::to_string(particle_id) + ": " + what),
        step_(step),
        particle_id_(particle_id) {}
  std::int64_t step() const { return step_; }
  std::int64_t particle_id() const { return particle_id_; }

 private:
  std::int64_t step_, particle_id_;
};

}  // namespace jam
