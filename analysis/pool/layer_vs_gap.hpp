#pragma once
// The layer's quality and the jam frequency against gap/D90, per base (Nan et al. 2018 plot
// patch probability, mean patch length and jam frequency against the gap): one row per
// base and gap, the seeds of a case together.
//
// Jam frequency: the jams at constant speed on the layer (the regime's count) over the
// summed layer length of the cases whose jams can be counted, per mm, with the exact
// Poisson (Garwood) interval: [G^-1(a/2; n), G^-1(1 - a/2; n + 1)] / L, G the Gamma(., 1)
// quantile. The layer measures are the mean and sample SD over the row's cases that have
// them (layer.measures and layer.patch_statistics of each summary).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "analysis/pool/case_regime.hpp"
#include "analysis/pool/pool_inputs.hpp"

namespace jam::pool {

struct OverCases {
  std::size_t n = 0;
  std::optional<double> mean, sd;  // sd: sample (n - 1), none below 2 cases
};

struct GapRow {
  std::string base;
  double gap_over_d90 = 0.0;
  std::size_t cases = 0;
  std::size_t counted_cases = 0;  // whose jams could be counted
  std::size_t jams = 0;
  double length = 0.0;  // [m] layer of the counted cases
  std::optional<double> per_mm, per_mm_lo, per_mm_hi;  // [mm-1]
  OverCases empty, packing_mean, packing_cv, sa, laguerre_mean, patch_mean_length, patch_probability_d50;
};

// Rows by base, then gap; cases without gap/D90 are left out. regimes[i] belongs to
// cases[i]. std::invalid_argument for a level outside (0, 1) or lists of different length.
std::vector<GapRow> layer_vs_gap(const std::vector<const PoolCase*>& cases, const std::vector<CaseRegime>& regimes,
                                 double level = 0.95);

}  // namespace jam::pool
