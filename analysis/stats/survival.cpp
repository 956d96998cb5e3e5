#include "analysis/stats/survival.hpp"

#include <boost/math/special_functions/gamma.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace jam::stats {

std::vector<SurvivalPoint> survival_function(std::span<const double> durations) {
  std::vector<double> t;
  for (double d : durations)
    if (std::isfinite(d)) t.push_back(d);
  std::sort(t.begin(), t.end());
  std::vector<SurvivalPoint> out;
  const double n = static_cast<double>(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (i + 1 < t.size() && t[i + 1] == t[i]) continue;  // one point per distinct duration
    out.push_back({t[i], static_cast<double>(t.size() - i - 1) / n});
  }
  return out;
}

namespace {

// d/dk of the Weibull profile log-likelihood, divided by n: zero at the MLE of the shape.
double weibull_score(const std::vector<double>& e, double mean_log, double k) {
  double s = 0.0, sl = 0.0;
  for (double v : e) {
    const double p = std::pow(v, k);
    s += p;
    sl += p * std::log(v);
  }
  return sl / s - 1.0 / k - mean_log;
}

double weibull_log_likelihood(const std::vector<double>& e, double k) {
  const double n = static_cast<double>(e.size());
  double s = 0.0, logs = 0.0;
  for (double v : e) {
    s += std::pow(v, k);
    logs += std::log(v);
  }
  const double scale_k = s / n;  // lambda^k at the MLE of the scale
  return n * std::log(k) - n * std::log(scale_k) + (k - 1.0) * logs - n;
}

}  // namespace

std::optional<ExponentialFit> fit_exponential(std::span<const double> durations, double t0, double level) {
  if (!(level > 0.0 && level < 1.0)) throw std::invalid_argument("fit_exponential: expected 0 < level < 1");
  if (!(t0 >= 0.0) || !std::isfinite(t0)) throw std::invalid_argument("fit_exponential: expected a finite t0 >= 0");
  std::vector<double> e;
  for (double d : durations)
    if (std::isfinite(d) && d >= t0) e.push_back(d - t0);
  double sum = 0.0;
  for (double v : e) sum += v;
  if (e.size() < 3 || !(sum > 0.0)) return std::nullopt;
  ExponentialFit f;
  f.n = e.size();
  f.t0 = t0;
  f.level = level;
  f.rate = static_cast<double>(f.n) / sum;
  const auto n = static_cast<double>(f.n);
  f.rate_lo = boost::math::gamma_p_inv(n, 0.5 * (1.0 - level)) / sum;
  f.rate_hi = boost::math::gamma_p_inv(n, 0.5 * (1.0 + level)) / sum;

  // The Weibull needs positive excesses: a duration exactly at t0 has no logarithm.
  std::vector<double> pos;
  for (double v : e)
    if (v > 0.0) pos.push_back(v);
  if (pos.size() < 3) return f;
  // Scale-free: the shape does not depend on the unit, so work in units of the mean.
  double m = 0.0;
  for (double v : pos) m += v;
  m /= static_cast<double>(pos.size());
  double mean_log = 0.0;
  for (double& v : pos) {
    v /= m;
    mean_log += std::log(v);
  }
  mean_log /= static_cast<double>(pos.size());
  // The score is increasing in k: bisection on a bracket that widens until it holds the root.
  double lo = 0.02, hi = 50.0;
  if (weibull_score(pos, mean_log, lo) > 0.0 || weibull_score(pos, mean_log, hi) < 0.0) {
    f.weibull_shape = weibull_score(pos, mean_log, lo) > 0.0 ? lo : hi;
  } else {
    for (int i = 0; i < 200 && hi - lo > 1e-10; ++i) {
      const double mid = 0.5 * (lo + hi);
      (weibull_score(pos, mean_log, mid) < 0.0 ? lo : hi) = mid;
    }
    f.weibull_shape = 0.5 * (lo + hi);
  }
  const double lr = std::max(0.0, 2.0 * (weibull_log_likelihood(pos, f.weibull_shape) - weibull_log_likelihood(pos, 1.0)));
  f.heavier_tail_z = (f.weibull_shape < 1.0 ? 1.0 : -1.0) * std::sqrt(lr);
  f.heavier_tail_p = 0.5 * std::erfc(f.heavier_tail_z / std::sqrt(2.0));
  return f;
}

}  // namespace jam::stats
