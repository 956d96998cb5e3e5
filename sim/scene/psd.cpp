#include "sim/scene/psd.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace jam {

std::vector<SizeClass> paper_psd() {
  std::vector<SizeClass> psd;
  // sigma_ln 0.27 with the log-normal's median at 144.5 um puts the number-based
  // D10, D50, D90 of the 13 classes on 104.7, 138.0 and 208.9 um: the classes
  // nearest the paper's 100, 140 and 207 um, each with the widest margin (3%
  // of the particles) from the neighbouring class.
  const double median = 144.5e-6, sigma = 0.27;
  double sum = 0.0;
  for (int i = 0; i < 13; ++i) {
    const double d = std::pow(10.0, 1.90 + 0.06 * i) * 1e-6;
    // Bins are equal in ln d, so the log-normal density in ln d is the weight.
    const double z = (std::log(d) - std::log(median)) / sigma;
    psd.push_back({d, std::exp(-0.5 * z * z)});
    sum += psd.back().fraction;
  }
  for (auto& c : psd) c.fraction /= sum;
  return psd;
}

std::vector<std::int64_t> class_counts(const std::vector<SizeClass>& psd, std::int64_t n) {
  double total = 0.0;
  for (const auto& c : psd) total += c.fraction;
  std::vector<std::int64_t> counts(psd.size());
  std::vector<std::pair<double, std::size_t>> remainder;
  std::int64_t assigned = 0;
  for (std::size_t k = 0; k < psd.size(); ++k) {
    const double exact = static_cast<double>(n) * psd[k].fraction / total;
    counts[k] = static_cast<std::int64_t>(std::floor(exact));
    assigned += counts[k];
    remainder.emplace_back(exact - std::floor(exact), k);
  }
  // Largest remainders first; ties to the smaller class index, for determinism.
  std::stable_sort(remainder.begin(), remainder.end(), [](auto a, auto b) { return a.first > b.first; });
  for (std::size_t k = 0; assigned < n; ++k, ++assigned) ++counts[remainder[k % remainder.size()].second];
  return counts;
}

std::vector<double> sample_diameters(const std::vector<SizeClass>& psd, std::int64_t n, std::uint64_t seed) {
  const auto counts = class_counts(psd, n);
  std::vector<double> d;
  d.reserve(static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < psd.size(); ++k) d.insert(d.end(), static_cast<std::size_t>(counts[k]), psd[k].diameter);
  std::mt19937_64 rng(seed);
  std::shuffle(d.begin(), d.end(), rng);
  return d;
}

double number_percentile(std::vector<double> diameters, double q) {
  if (diameters.empty()) return 0.0;
  std::sort(diameters.begin(), diameters.end());
  const auto n = static_cast<double>(diameters.size());
  const auto k = static_cast<std::size_t>(std::max(0.0, std::ceil(q * n) - 1.0));
  return diameters[std::min(k, diameters.size() - 1)];
}

}  // namespace jam
