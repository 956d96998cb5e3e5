#include "analysis/signal/baseline.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <set>
#include <stdexcept>
#include <utility>

namespace jam::signal {
namespace {

// A multiset of window samples split at a rank: `low` holds the smallest
// `low_size` samples, `high` the rest, so the order statistics at the split
// are the ends of the two sets. Keys carry the sample index, so equal values
// stay distinct and a leaving sample is found exactly.
class SplitWindow {
 public:
  using Key = std::pair<double, std::size_t>;

  void insert(Key k) {
    if (!low_.empty() && k < *low_.rbegin()) {
      low_.insert(k);
    } else {
      high_.insert(k);
    }
  }

  void erase(Key k) {
    if (low_.erase(k) == 0) high_.erase(k);
  }

  std::size_t size() const { return low_.size() + high_.size(); }

  // Moves samples across the split until `low` holds exactly `count`; node
  // handles move without reallocating.
  void split_at(std::size_t count) {
    while (low_.size() > count) {
      high_.insert(low_.extract(std::prev(low_.end())));
    }
    while (low_.size() < count) {
      low_.insert(high_.extract(high_.begin()));
    }
  }

  // Valid after split_at(k + 1) with k + 1 <= size().
  double kth() const { return low_.rbegin()->first; }
  // Valid after split_at(k + 1) with k + 2 <= size().
  double kth_plus_one() const { return high_.begin()->first; }

 private:
  std::set<Key> low_, high_;
};

void check_mask(const std::vector<double>& x, const std::vector<bool>& exclude) {
  if (!exclude.empty() && exclude.size() != x.size()) {
    throw std::invalid_argument("baseline: exclude mask must be empty or match the signal size");
  }
}

// Fills NaN entries by linear interpolation between the nearest finite ones
// (constant beyond the first and last).
void fill_gaps(std::vector<double>& y) {
  const std::size_t n = y.size();
  std::size_t prev = n;  // last finite index, n = none yet
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isnan(y[i])) continue;
    if (prev == n) {
      std::fill(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(i), y[i]);
    } else if (i > prev + 1) {
      const double span = static_cast<double>(i - prev);
      for (std::size_t j = prev + 1; j < i; ++j) {
        const double w = static_cast<double>(j - prev) / span;
        y[j] = (1.0 - w) * y[prev] + w * y[i];
      }
    }
    prev = i;
  }
  if (prev != n) std::fill(y.begin() + static_cast<std::ptrdiff_t>(prev) + 1, y.end(), y[prev]);
}

}  // namespace

std::vector<double> rolling_percentile(const std::vector<double>& x, std::size_t window, double q,
                                       const std::vector<bool>& exclude) {
  if (window == 0 || window % 2 == 0) {
    throw std::invalid_argument("baseline: window must be an odd number of samples");
  }
  if (!(q >= 0.0 && q <= 100.0)) throw std::invalid_argument("baseline: q must be in [0, 100]");
  check_mask(x, exclude);
  const std::size_t n = x.size();
  const auto usable = [&](std::size_t i) { return exclude.empty() || !exclude[i]; };
  if (n > 0 && !exclude.empty() &&
      std::none_of(exclude.begin(), exclude.end(), [](bool e) { return !e; })) {
    throw std::invalid_argument("baseline: the exclude mask leaves no sample");
  }

  const std::size_t half = window / 2;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> out(n, nan);
  SplitWindow win;
  std::size_t next_in = 0;   // first sample not yet inserted
  std::size_t next_out = 0;  // first sample not yet removed
  bool gaps = false;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t hi = std::min(n - 1, i + half);
    const std::size_t lo = i > half ? i - half : 0;
    for (; next_in <= hi; ++next_in) {
      if (usable(next_in)) win.insert({x[next_in], next_in});
    }
    for (; next_out < lo; ++next_out) {
      if (usable(next_out)) win.erase({x[next_out], next_out});
    }
    const std::size_t m = win.size();
    if (m == 0) {
      gaps = true;
      continue;
    }
    const double pos = q / 100.0 * static_cast<double>(m - 1);
    const auto k = std::min(static_cast<std::size_t>(pos), m - 1);
    const double frac = pos - static_cast<double>(k);
    win.split_at(k + 1);
    double v = win.kth();
    if (frac > 0.0 && k + 1 < m) v += frac * (win.kth_plus_one() - v);
    out[i] = v;
  }
  if (gaps) fill_gaps(out);
  return out;
}

std::vector<double> rolling_median(const std::vector<double>& x, std::size_t window,
                                   const std::vector<bool>& exclude) {
  return rolling_percentile(x, window, 50.0, exclude);
}

double median(std::vector<double> values) {
  const std::size_t n = values.size();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (n % 2 == 1) return *mid;
  // The lower middle is the largest value left of mid after nth_element.
  const double lower = *std::max_element(values.begin(), mid);
  return 0.5 * (lower + *mid);
}

double mad_sigma(std::vector<double> values) {
  // 1 / Phi^-1(3/4): the MAD of a Gaussian is 0.6745 sigma.
  constexpr double gaussian_scale = 1.4826;
  const double centre = median(values);
  for (double& v : values) v = std::abs(v - centre);
  return gaussian_scale * median(std::move(values));
}

double noise_sigma_residual(const std::vector<double>& x, const std::vector<double>& baseline,
                            const std::vector<bool>& exclude) {
  if (baseline.size() != x.size()) {
    throw std::invalid_argument("baseline: signal and baseline sizes differ");
  }
  check_mask(x, exclude);
  std::vector<double> residual;
  residual.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (exclude.empty() || !exclude[i]) residual.push_back(x[i] - baseline[i]);
  }
  return mad_sigma(std::move(residual));
}

double noise_sigma_differences(const std::vector<double>& x) {
  if (x.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> d(x.size() - 1);
  for (std::size_t i = 0; i + 1 < x.size(); ++i) d[i] = x[i + 1] - x[i];
  // diff of white noise has variance 2 sigma^2.
  return mad_sigma(std::move(d)) / std::sqrt(2.0);
}

}  // namespace jam::signal
