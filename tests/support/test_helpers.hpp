#pragma once
// Small helpers shared by the analysis tests.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <system_error>

#include "analysis/network/contact_frame.hpp"
#include "sim/schema/errors.hpp"

namespace jam::testing {

// mt19937's output is fixed by the standard, the distributions are not: these
// draws give the same numbers on every standard library.
class Rng {
 public:
  explicit Rng(std::uint32_t seed) : gen_(seed) {}
  double uniform() { return (static_cast<double>(gen_()) + 0.5) / 4294967296.0; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  // Exponential with the given mean: the tail of contact-force distributions
  // in granular packings (Radjai et al. 1996).
  double exponential(double mean) { return -mean * std::log(uniform()); }

 private:
  std::mt19937 gen_;
};

inline network::Vec3 scale(const network::Vec3& v, double s) { return {v[0] * s, v[1] * s, v[2] * s}; }
inline network::Vec3 unit(const network::Vec3& v) { return scale(v, 1.0 / network::norm(v)); }

// The IoError text of f(), or a test failure when it does not throw one.
template <class Fn>
std::string io_error_of(Fn&& f) {
  try {
    f();
  } catch (const jam::IoError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected jam::IoError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected jam::IoError, nothing was thrown";
  return {};
}

// A fresh folder under the system's temp folder, removed with what it holds when the object
// goes, so a test run leaves nothing behind (the pid keeps parallel ctest processes apart).
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("jamscope_" + std::to_string(::getpid()) + "_" + name)) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;  // a destructor must not throw; a leftover folder is harmless
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace jam::testing
