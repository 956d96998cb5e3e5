#pragma once
// "Large particles are more difficult to be spread onto the base due to
// jamming" (paper section 3.1, Fig. 4): are the size classes that are missing
// from the layer the ones that jam?
//
// Per size class, summed over the cases: the particles in the heap, on the
// layer and in the primary chains of the jams (each particle of each event's
// clusters[0] once). Shares are fractions of each column's total; a class's
// layer ratio is its layer share over its heap share (< 1: depleted), its
// chain ratio the same for the chains (> 1: over-represented in jams).
// Only classes with d < the case's gap count, in every column: a particle
// larger than the gap cannot pass it whether or not it jams, and counting it
// would make size exclusion pass for jamming. Events before constant speed
// are left out.
// Two tests:
//  - the chain particles are larger than the heap's, as a test over cases:
//    per case S_c = mean chain diameter - mean heap diameter; its null draws
//    as many diameters from the case's own heap (with replacement); the
//    cases are combined as the standardised sum (as the jam -> defect test),
//    so a case is a unit and 370 chain particles are not 370 independent
//    draws across cases. The effect: the mean over cases of S_c over the
//    heap's mean diameter, with a bootstrap interval over cases. The
//    particle-level Mann-Whitney U is given beside it;
//  - the classes depleted in the layer are those over-represented in jams:
//    Spearman's rho across the classes between layer ratio and chain ratio
//    (expected < 0), its p from permuting the chain ratios over the classes.
// A chain diameter is put in the class of the nearest class diameter within
// 1 %; others are counted as unclassed (a dump whose sizes are continuous).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "analysis/pool/pool_inputs.hpp"

namespace jam::pool {

struct ClassRow {
  double diameter = 0.0;  // [m]
  std::size_t heap = 0, layer = 0, chains = 0;
  double heap_share = 0.0, layer_share = 0.0, chain_share = 0.0;
  double layer_ratio = 0.0, chain_ratio = 0.0;  // NaN where the heap has none
};

struct LargeParticles {
  std::vector<ClassRow> rows;  // increasing diameter
  std::size_t cases = 0, chain_particles = 0, unclassed = 0;
  std::size_t chain_particles_not_below_gap = 0;  // left out: d >= the case's gap
  std::size_t chain_cases = 0;   // cases in the chain-heap test
  double p_chains_larger = 1.0;  // one-sided stratified test over cases, chains vs heap
  double p_chains_smaller = 1.0; // the opposite direction
  double chain_excess = 0.0;     // mean over cases of (mean chain d - mean heap d) / mean heap d
  std::optional<std::pair<double, double>> chain_excess_interval;  // 95 % bootstrap over cases
  double particles_mann_whitney_p = 1.0;  // particle-level, one-sided; a second opinion
  double rho = 0.0;              // Spearman across classes, layer ratio vs chain ratio
  double p_rho_negative = 1.0;   // one-sided permutation p of rho < 0
  double p_rho_positive = 1.0;   // the opposite direction
  std::size_t classes_tested = 0;
};

LargeParticles large_particles(const std::vector<const PoolCase*>& cases, std::size_t permutations,
                               std::uint64_t seed);

}  // namespace jam::pool
