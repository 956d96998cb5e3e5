#pragma once
// Survival of durations (how long jams last) for issue 31's jam statistics: the empirical
// survival function, the exponential fit that Nan et al. (2018) report (jam frequency falling
// exponentially with survival time) with its exact interval, and a test of the exponential
// against a heavier tail (a Weibull of shape below 1).
//
// - Exponential: durations above a threshold t0 (the shortest a detector can see), excess
//   e = t - t0. The rate's MLE is n / sum(e); its exact interval comes from
//   2 n rate_hat / rate ~ chi^2(2n), i.e. rate * sum(e) ~ Gamma(n, 1) (Boost.Math's
//   regularized incomplete gamma inverts it).
// - Heavier tail: the Weibull's shape k by maximum likelihood on the excesses; the likelihood
//   ratio against k = 1 gives a signed root z = sign(1 - k) sqrt(LR), about N(0, 1) under the
//   exponential, and the one-sided p = P(Z > z): small when the tail is heavier.
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace jam::stats {

struct SurvivalPoint {
  double t = 0.0;         // a duration [s], ascending
  double surviving = 0.0; // share of durations > t
};

// Empty for no durations; every finite duration counts.
std::vector<SurvivalPoint> survival_function(std::span<const double> durations);

struct ExponentialFit {
  std::size_t n = 0;                       // durations at or above t0
  double t0 = 0.0;                         // [s]
  double rate = 0.0;                       // [s-1] MLE
  double rate_lo = 0.0, rate_hi = 0.0;     // [s-1] exact interval at `level`
  double level = 0.95;
  double weibull_shape = 1.0;              // MLE of k on the excesses
  double heavier_tail_z = 0.0;             // signed root of the likelihood ratio
  double heavier_tail_p = 1.0;             // one-sided: small when k < 1 is likelier
};

// nullopt with fewer than 3 durations at or above t0, or when their excesses are all 0.
// std::invalid_argument for a level outside (0, 1) or a t0 that is negative or not finite.
std::optional<ExponentialFit> fit_exponential(std::span<const double> durations, double t0 = 0.0, double level = 0.95);

}  // namespace jam::stats
