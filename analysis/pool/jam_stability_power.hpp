#pragma once
// Can the stability tests (jam_stability.hpp) see the paper's effect in the
// events a study has? Without this, their "not shown" cannot be told from
// "not visible with these events", and their "contradicted" has no scale.
//
// Each test is run on the study's own events with a relation planted in
// them and none left of the real one:
//  - size ratio against duration: within each case the durations are first
//    shuffled among its events (the real relation gone), then reordered so
//    that their ranks follow a Gaussian copula of correlation `rho` with the
//    size ratios' normal scores. The planted relation is reported as the
//    Spearman rho it gives within cases (event-weighted mean), the quantity
//    the verdict's effect is;
//  - long against short, and persistent against not: within each case the
//    labels are shuffled (its number of long, or persistent, events kept),
//    then the size ratios of the events labelled long are multiplied by
//    `factor`. The paper's Fig. 7 (about 2 against 1.3) is a factor of 1.5.
// The planted events then go through the same test as the real ones: the
// pooled statistic against permutations within cases, one-sided in the
// planted direction, p < alpha. The power at an effect is the share of
// `resamples` plantings that pass; the smallest detectable effect is where
// the power first reaches `target`, linear between grid points.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/pool/jam_stability.hpp"

namespace jam::pool {

struct StabilityPowerParams {
  std::vector<double> rhos{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};       // planted copula correlations
  std::vector<double> factors{1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.8, 2.0};  // planted long / short size-ratio factors
  std::size_t resamples = 200;
  std::size_t permutations = 499;  // per planting
  double alpha = 0.05;
  double target = 0.8;
  std::uint64_t seed = 5;
};

struct StabilityPowerCurve {
  std::string test;         // "size_ratio_duration", "long_short" or "persistent"
  std::string effect_unit;  // what `effects` are
  std::vector<double> effects;
  std::vector<double> detection;        // [effect] share of plantings with p < alpha
  std::vector<double> realised;         // [effect] mean realised effect (within-case rho; median ratio long / short)
  std::optional<double> min_detectable; // nullopt: the target not reached on the grid
  std::optional<double> min_detectable_realised;  // the realised effect there
  std::size_t events = 0, cases = 0;    // the events and cases the test could use
};

struct StabilityPower {
  std::string method;
  double alpha = 0.05, target = 0.8;
  std::size_t resamples = 0, permutations = 0;
  std::vector<StabilityPowerCurve> curves;  // empty with fewer than 3 events
};

StabilityPower jam_stability_power(const Stability& s, const StabilityPowerParams& p);

// Power of one curve at an effect, linearly interpolated (0 below the grid).
double power_at(const StabilityPowerCurve& c, double effect);

// Sets c.min_detectable (where c.detection first reaches `target`, linear
// between grid points) and the realised effect there; both unset when the
// target is not reached on the grid.
void set_min_detectable(StabilityPowerCurve& c, double target);

}  // namespace jam::pool
