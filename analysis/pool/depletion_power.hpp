#pragma once
// Can the depletion test (large_particles.hpp: Spearman's rho across size
// classes between layer ratio and chain ratio, expected < 0) see a relation
// across the classes a study has? With a dozen classes, many of them with no
// chain particle (tied chain ratios), its "not shown" could mean no more than
// "too few classes to tell".
//
// The study's own chain ratios are reordered across its classes so that their
// ranks follow a Gaussian copula of correlation -rho with the layer ratios'
// normal scores (none of the real order left); the layer ratios, the chain
// ratios' values and their ties stay as measured. Each planting goes through
// the same test: rho against the chain ratios permuted over the classes, one
// sided (rho < 0), p < alpha. Every planting is a rearrangement of the same
// values, so one permutation null serves all of them. The effect reported is
// the realised Spearman rho (mean over plantings), the verdict's own effect.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/pool/jam_stability_power.hpp"
#include "analysis/pool/large_particles.hpp"

namespace jam::pool {

struct DepletionPowerParams {
  std::vector<double> rhos{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};  // planted |copula correlation|
  std::size_t resamples = 200;
  std::size_t permutations = 9999;  // the shared null
  double alpha = 0.05;
  double target = 0.8;
  std::uint64_t seed = 11;
};

// A curve of test "depletion": effects are the planted |rho|, realised the
// mean Spearman rho they give (negative); events = the classes tested, cases = 1.
// No curve (nullopt) with fewer than 3 classes that have both ratios.
std::optional<StabilityPowerCurve> depletion_power(const LargeParticles& l, const DepletionPowerParams& p);

// The method in words, for pooled.json.
std::string depletion_power_method(const DepletionPowerParams& p);

}  // namespace jam::pool
