#pragma once
// The few statistics the pooled tests need, on plain vectors. Rank tests and
// permutation tests are used throughout because the quantities pooled here
// (durations, size ratios, empty fractions) are skewed and bounded, and the
// numbers of cases are small: nothing below assumes normal data.
//
// Random draws come from std::mt19937_64, whose output the standard fixes, and
// are turned into indices by index_below (not by a <random> distribution, whose
// algorithm each library chooses): the same seed gives the same p-value on
// every platform.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <utility>
#include <vector>

namespace jam::stats {

// Uniform in [0, n) (n > 0), by rejection so there is no modulo bias.
std::size_t index_below(std::mt19937_64& rng, std::size_t n);

// A standard normal draw that is the same on every platform: the inverse CDF
// of a 53-bit uniform in (0, 1) (a <random> distribution's algorithm is the library's).
double normal_draw(std::mt19937_64& rng);

// Shuffles v in place (Fisher-Yates with index_below).
template <class T>
void shuffle(std::vector<T>& v, std::mt19937_64& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[index_below(rng, i)]);
}

// Ranks 1..n, ties given their average rank.
std::vector<double> ranks(std::span<const double> v);

// Van der Waerden's normal scores: the standard normal quantile of
// (rank - 0.5) / n, ties given the score of their average rank.
std::vector<double> normal_scores(std::span<const double> v);

// Pearson's r; NaN with fewer than 3 pairs or a constant series.
double pearson(std::span<const double> x, std::span<const double> y);
// Spearman's rho: Pearson's r of the ranks.
double spearman(std::span<const double> x, std::span<const double> y);

// Mann-Whitney U of sample a against b: #{a_i > b_j} + #{a_i = b_j} / 2.
double mann_whitney_u(std::span<const double> a, std::span<const double> b);
// One-sided p-value of "a tends to be larger than b" from the normal
// approximation with tie correction and continuity correction; NaN when a
// sample is empty or every value ties. Good for n_a, n_b >= 8 or so.
double mann_whitney_p_greater(std::span<const double> a, std::span<const double> b);

// Quantile with linear interpolation between order statistics (Hyndman & Fan
// type 7, the default of R and numpy); NaN for an empty sample.
double quantile(std::vector<double> v, double q);
double median(std::vector<double> v);
double mean(std::span<const double> v);
// Sample standard deviation (n - 1); NaN below 2 values.
double sample_sd(std::span<const double> v);
// The two-sided 95 % quantile of Student's t with df degrees of freedom (t_{0.975, df}):
// the exact table for df <= 30, the Cornish-Fisher expansion beyond (error < 1e-4).
double student_t_975(std::size_t df);

// Fisher's combination of independent one-sided p-values: X = -2 sum ln p
// is chi-square with 2k degrees of freedom under the null; its upper tail
// has the closed form exp(-X/2) sum_{i<k} (X/2)^i / i!.
double fisher_combined_p(std::span<const double> p);

// Percentile bootstrap interval of the mean (resampling the values), at
// `level` (e.g. 0.95); nullopt with fewer than 2 values.
std::optional<std::pair<double, double>> bootstrap_mean_interval(std::span<const double> v, double level,
                                                                 std::size_t resamples, std::uint64_t seed);

// One-sided p of Fisher's exact test on the 2x2 table [[a, b], [c, d]]:
// P(first row holds >= a of the a + c "successes"), hypergeometric.
double fisher_exact_greater(std::size_t a, std::size_t b, std::size_t c, std::size_t d);

// (1 + #{null >= observed}) / (1 + N), the permutation p-value that never
// reads 0 (Phipson & Smyth 2010). The tolerance keeps a tie a tie.
double permutation_p(std::span<const double> null, double observed);

}  // namespace jam::stats
