#pragma once
// One error hierarchy for the whole solver. Errors are thrown at boundaries
// (config parsing, file I/O, the per-step sanity check) and never inside the
// force loop itself.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace jam {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A config value that is missing, of the wrong type, unknown, or unphysical.
// The message always names the file, the key (dotted path) and what was expected.
struct ConfigError : Error {
  ConfigError(const std::string& file, const std::string& key, const std::string& problem)
      : Error(file + ": " + key + ": " + problem), file_(file), key_(key) {}
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_, key_;
};

struct IoError : Error {
  using Error::Error;
};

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
