#pragma once
// Particle size distributions as tables of diameter -> number fraction, and
// sampling that hits the target counts exactly for the whole set (largest
// remainder rounding), not only on average.
#include <cstdint>
#include <vector>

namespace jam {

struct SizeClass {
  double diameter = 0.0;  // [m]
  double fraction = 0.0;  // number fraction [-]
};

// The paper's 13 sizes d_i = 10^(1.90 + 0.06 i) um with the number fractions
// of a log-normal (sigma_ln 0.27) evaluated per log-spaced bin (model-notes.md),
// fitted so that D10/D50/D90 land on the classes nearest 100/140/207 um.
std::vector<SizeClass> paper_psd();

// Exact counts per class for n particles (sum = n).
std::vector<std::int64_t> class_counts(const std::vector<SizeClass>& psd, std::int64_t n);

// n diameters in a seeded random order whose class counts are class_counts(psd, n).
std::vector<double> sample_diameters(const std::vector<SizeClass>& psd, std::int64_t n, std::uint64_t seed);

// Number-based percentile (q in [0, 1]) of a list of diameters: the smallest d
// with at least q of the particles at or below it.
double number_percentile(std::vector<double> diameters, double q);

}  // namespace jam
