#pragma once
// "Jammed particles with a larger size ratio tend to be more stable" (paper
// section 3.2, Fig. 7: size ratio about 1.3 in a short jam, about 2 in a long
// one), tested over every event of many cases.
//
// Each event contributes its primary chain (clusters[0]: the blade-base path
// whose weakest link carried the most) and its duration. Two tests:
//  - Spearman's rho between the size ratio and the duration, pooled;
//  - the size ratios of long against short jams: the medians and the
//    Mann-Whitney U (long > short).
// Both p-values come from permutations stratified by case - durations (or
// the short/long labels) are shuffled among the events of one case only - so
// a difference between cases (a gap that makes both longer jams and larger
// ratios) cannot pass for the effect within them. One-sided in the paper's
// direction; the opposite direction is given too.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/pool/pool_inputs.hpp"

namespace jam::pool {

struct StabilityPoint {
  std::string case_name, base, jam_class;
  double size_ratio = 1.0, duration = 0.0;  // [s]
  double largest_to_gap = 0.0;
  std::size_t chain_size = 0;
  bool persistent = false;  // the same particles in >= 2 of the event's frames
};

// Which events' primary chains enter: all, or only chains of 2 particles
// (the paper's Fig. 7 kind, whose size ratio is not set by the chain's length).
// Events before constant speed never enter (a start-of-motion peak is no jam at the gap).
struct StabilityFilter {
  bool two_particle_only = false;
};

struct Stability {
  StabilityFilter filter;
  std::vector<StabilityPoint> points;
  std::size_t cases = 0;
  double rho = 0.0;            // Spearman, size ratio vs duration
  double p_rho = 1.0;          // one-sided, rho > 0
  double p_rho_negative = 1.0; // one-sided, rho < 0
  std::size_t n_short = 0, n_long = 0;
  double median_short = 0.0, median_long = 0.0;  // size ratios (NaN without events of the class)
  double u = 0.0;               // Mann-Whitney U of long against short
  double p_long_larger = 1.0;   // one-sided
  double p_long_smaller = 1.0;  // one-sided
  // Estimates that match the within-case tests: the event-weighted mean of
  // the per-case Spearman rho (cases with >= 3 events and a spread), and the
  // median over cases of (median long - median short) size ratio in cases
  // that have both.
  double rho_within = 0.0;
  std::size_t rho_within_cases = 0;
  double long_minus_short_per_case = 0.0;
  std::size_t long_short_cases = 0;
  // Persistent chains (the same particles in >= 2 of the event's frames: the
  // paper's stable jam) against chains that were not: Mann-Whitney U of their
  // size ratios, labels permuted within cases.
  std::size_t n_persistent = 0, n_fleeting = 0;
  double median_persistent = 0.0, median_fleeting = 0.0;
  double u_persistent = 0.0;
  double p_persistent_larger = 1.0, p_persistent_smaller = 1.0;
  std::size_t permutations = 0;
};

Stability jam_stability(const std::vector<const PoolCase*>& cases, std::size_t permutations, std::uint64_t seed,
                        const StabilityFilter& filter = {});

}  // namespace jam::pool
