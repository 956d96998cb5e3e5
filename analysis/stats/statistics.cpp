#include "analysis/stats/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <boost/math/distributions/normal.hpp>

#include "sim/schema/number_text.hpp"

namespace jam::stats {

namespace {
using schema::kNaN;

// ln C(n, k)
double log_choose(std::size_t n, std::size_t k) {
  return std::lgamma(static_cast<double>(n) + 1.0) - std::lgamma(static_cast<double>(k) + 1.0) -
         std::lgamma(static_cast<double>(n - k) + 1.0);
}
}  // namespace

std::size_t index_below(std::mt19937_64& rng, std::size_t n) {
  if (n == 0) throw std::invalid_argument("index_below: n must be > 0");
  const std::uint64_t un = n;
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % un;
  std::uint64_t r;
  do {
    r = rng();
  } while (r >= limit);
  return static_cast<std::size_t>(r % un);
}

double normal_draw(std::mt19937_64& rng) {
  static const boost::math::normal unit;
  const double u = (static_cast<double>(rng() >> 11) + 0.5) * 0x1p-53;
  return boost::math::quantile(unit, u);
}

std::vector<double> ranks(std::span<const double> v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double avg = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = avg;
    i = j + 1;
  }
  return r;
}

double mean(std::span<const double> v) {
  if (v.empty()) return kNaN;
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double sample_sd(std::span<const double> v) {
  if (v.size() < 2) return kNaN;
  const double m = mean(v);
  double ss = 0.0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

double student_t_975(std::size_t df) {
  static constexpr double table[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                     2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                     2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (df == 0) return kNaN;
  if (df <= 30) return table[df - 1];
  const double z = 1.959964, n = static_cast<double>(df);
  return z + (z * z * z + z) / (4.0 * n) + (5.0 * std::pow(z, 5) + 16.0 * z * z * z + 3.0 * z) / (96.0 * n * n);
}

std::vector<double> normal_scores(std::span<const double> v) {
  static const boost::math::normal unit;
  std::vector<double> s = ranks(v);
  for (double& x : s) x = boost::math::quantile(unit, (x - 0.5) / static_cast<double>(v.size()));
  return s;
}

double pearson(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) throw std::invalid_argument("pearson: sizes differ");
  if (x.size() < 3) return kNaN;
  const double mx = mean(x), my = mean(y);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 0.0) || !(syy > 0.0)) return kNaN;
  return sxy / std::sqrt(sxx * syy);
}

double spearman(std::span<const double> x, std::span<const double> y) {
  const std::vector<double> rx = ranks(x), ry = ranks(y);
  return pearson(rx, ry);
}

double mann_whitney_u(std::span<const double> a, std::span<const double> b) {
  std::vector<double> all(a.begin(), a.end());
  all.insert(all.end(), b.begin(), b.end());
  const std::vector<double> r = ranks(all);
  double ra = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) ra += r[i];
  const double na = static_cast<double>(a.size());
  return ra - na * (na + 1.0) / 2.0;
}

double mann_whitney_p_greater(std::span<const double> a, std::span<const double> b) {
  if (a.empty() || b.empty()) return kNaN;
  std::vector<double> all(a.begin(), a.end());
  all.insert(all.end(), b.begin(), b.end());
  std::sort(all.begin(), all.end());
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size()), n = na + nb;
  double ties = 0.0;  // sum of t^3 - t over tied groups
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i;
    while (j + 1 < all.size() && all[j + 1] == all[i]) ++j;
    const double t = static_cast<double>(j - i + 1);
    ties += t * t * t - t;
    i = j + 1;
  }
  const double var = na * nb / 12.0 * ((n + 1.0) - ties / (n * (n - 1.0)));
  if (!(var > 0.0)) return kNaN;
  const double u = mann_whitney_u(a, b);
  const double z = (u - na * nb / 2.0 - 0.5) / std::sqrt(var);
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1.0) * std::clamp(q, 0.0, 1.0);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

double fisher_combined_p(std::span<const double> p) {
  if (p.empty()) return kNaN;
  double x = 0.0;
  for (double v : p) {
    if (!std::isfinite(v)) return kNaN;
    x += -2.0 * std::log(std::clamp(v, 1e-300, 1.0));
  }
  // The terms in logs, summed from the largest: no overflow for many small p.
  const double half = x / 2.0;
  std::vector<double> logs(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    logs[i] = (i == 0 ? 0.0 : static_cast<double>(i) * std::log(half)) - std::lgamma(static_cast<double>(i) + 1.0);
  const double top = *std::max_element(logs.begin(), logs.end());
  double sum = 0.0;
  for (double l : logs) sum += std::exp(l - top);
  return std::min(1.0, std::exp(top + std::log(sum) - half));
}

std::optional<std::pair<double, double>> bootstrap_mean_interval(std::span<const double> v, double level,
                                                                 std::size_t resamples, std::uint64_t seed) {
  if (v.size() < 2 || resamples == 0) return std::nullopt;
  std::mt19937_64 rng(seed);
  std::vector<double> means(resamples);
  for (std::size_t k = 0; k < resamples; ++k) {
    double s = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) s += v[index_below(rng, v.size())];
    means[k] = s / static_cast<double>(v.size());
  }
  const double tail = (1.0 - level) / 2.0;
  return std::make_pair(quantile(means, tail), quantile(means, 1.0 - tail));
}

double fisher_exact_greater(std::size_t a, std::size_t b, std::size_t c, std::size_t d) {
  const std::size_t row1 = a + b, successes = a + c, n = a + b + c + d;
  if (n == 0) return kNaN;
  const std::size_t hi = std::min(row1, successes);
  const double denom = log_choose(n, row1);
  double p = 0.0;
  for (std::size_t k = a; k <= hi; ++k) {
    if (row1 - k > n - successes) continue;
    p += std::exp(log_choose(successes, k) + log_choose(n - successes, row1 - k) - denom);
  }
  return std::min(1.0, p);
}

double permutation_p(std::span<const double> null, double observed) {
  std::size_t at_least = 0;
  for (double v : null)
    if (v >= observed - 1e-12 * std::max(1.0, std::abs(observed))) ++at_least;
  return static_cast<double>(1 + at_least) / static_cast<double>(1 + null.size());
}

}  // namespace jam::stats
