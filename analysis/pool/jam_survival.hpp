#pragma once
// How long jams last, over the pooled cases (Nan et al. 2018 report a jam frequency that
// falls exponentially with survival time).
//
// The durations are those of every case's events at constant speed (events that began
// during the blade's lift or acceleration are left out, as in the jam rates). An event that
// ends at the signal's last sample was cut by the end of the run (right-censored): it is
// left out and counted. Each group (one case, one base, all cases) gets its empirical
// survival function and, above the floor t0, the exponential fit of stats/survival.hpp:
// the rate with its exact interval and the Weibull test of a heavier tail. The floor is the
// confirmatory t0 of docs/pipeline.md ("Jam survival"), fixed before the paper-scale data.
//
// Do the cases share one rate? The likelihood ratio of one rate per case (those with a fit)
// against one for all, LR = 2 sum_i n_i ln(rate_i / rate), is chi^2 with (cases - 1) degrees
// of freedom under a common rate.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "analysis/pool/pool_inputs.hpp"
#include "analysis/stats/survival.hpp"

namespace jam::pool {

struct SurvivalParams {
  double floor = 1e-3;  // [s] t0: durations below it are not fitted
  double level = 0.95;  // of the rate's interval
};

struct SurvivalGroup {
  std::string name, base;  // name: the case's, the base's, or "all"
  std::size_t cases = 0;
  std::size_t censored = 0;           // events cut by the end of the signal, left out
  std::vector<double> durations;      // [s] ascending, every uncensored event at constant speed
  std::vector<stats::SurvivalPoint> survival;
  std::optional<stats::ExponentialFit> fit;  // nullopt with fewer than 3 durations at or above the floor
};

struct SurvivalPool {
  SurvivalParams params;
  std::vector<SurvivalGroup> per_case, by_base;
  SurvivalGroup all;
  std::size_t heterogeneity_cases = 0;  // cases with a fit, in the likelihood ratio
  std::optional<double> heterogeneity_lr, heterogeneity_p;
};

// std::invalid_argument for a floor that is negative or not finite, or a level outside (0, 1).
SurvivalPool jam_survival(const std::vector<const PoolCase*>& cases, const SurvivalParams& params);

}  // namespace jam::pool
