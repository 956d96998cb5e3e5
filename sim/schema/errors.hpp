#pragma once
// The errors the solver and the analysis share (they meet only in the schema target):
// thrown at boundaries (config parsing, file I/O) and never inside the force loop.
// The solver's own SimulationError derives from Error (sim/core/simulation_error.hpp).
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

}  // namespace jam
