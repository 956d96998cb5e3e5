#pragma once
// Is the layer emptier where the blade was jammed (paper Fig. 8), over many
// cases at once? One 8 mm layer holds a handful of jams, too few for a
// per-case test to see a modest effect; pooling the cases gives the power.
// This is the width-averaged form (pooled.json correlation_width_averaged);
// the primary test reads the same windows in 2D (jam_windows_2d.hpp) and
// pools them with combine_case_nulls below.
//
// The pooled test is a stratified permutation test. Per case c the statistic
// is the one of `jamscope analyse`: S_c = mean empty fraction of the layer's
// columns inside the union of the jam windows minus that outside. Its null
// distribution comes from placing the same windows at random inside the same
// case's own layer (so every case keeps its own coverage, patchiness and
// number of jams). The cases are combined as T = sum_c (S_c - m_c) / s_c,
// with m_c, s_c the mean and sd of case c's null: each case weighs the same,
// whatever its layer's variance, and a case whose layer is all empty or all
// full (s_c = 0) carries no information and is left out. The null of T draws
// one placement per case per permutation. Fisher's combination of the
// per-case p-values is given beside it, as a second opinion.
//
// The lag scan lays the force over the layer, F(x) with x = x_front(t) - th
// (the excess force over its baseline, averaged in bins of x), and correlates
// it with the empty-fraction profile e(x + lag) for lags -max_lag .. +max_lag,
// both with their linear trend along x removed (a layer that thins out and a
// load that builds up would otherwise correlate at every lag).
// The pooled curve is the pair-weighted mean of the per-case Pearson r. Its
// null: each case's profile shifted circularly by a random offset, which
// keeps both series' own autocorrelation (patches and jams are both a few
// bins long, so independent shuffles would make the band far too narrow).
// The band is the pointwise 2.5-97.5 % of that null; p_max compares the
// observed maximum with the null's maxima over all lags (a test that has
// already paid for looking at every lag).
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "analysis/jam_layer/jam_layer_correlation.hpp"
#include "analysis/pool/jam_stability_power.hpp"
#include "analysis/pool/pool_inputs.hpp"

namespace jam::pool {

struct CaseContrast {
  std::string name, base;
  std::size_t windows = 0;
  double empty_inside = 0.0, empty_outside = 0.0;
  double statistic = 0.0;  // empty_inside - empty_outside
  double p_value = 1.0;    // one-sided, this case alone
  double null_mean = 0.0, null_sd = 0.0;
};

struct PooledContrast {
  std::string method;
  std::size_t cases = 0, windows = 0;
  double statistic = 0.0;   // T, sum of standardised contrasts
  double p_value = 1.0;     // one-sided: emptier inside the windows
  double p_opposite = 1.0;  // one-sided: fuller inside the windows
  double fisher_p = 1.0;    // Fisher's combination of the per-case p
  double mean_effect = 0.0; // mean S_c over the cases (empty fraction difference)
  std::optional<std::pair<double, double>> interval;  // 95 % bootstrap over cases
  std::vector<CaseContrast> per_case;
};

// One case's observed contrast and its permutation null (S* per placement),
// what `combine_case_nulls` pools; shared by the width-averaged and the 2D
// tests and the power curve.
struct CaseNull {
  CaseContrast contrast;
  std::vector<double> null;
};

// The case's null mean and sd filled in from its null; false (and a note
// naming the case) when the sd is 0: a layer whose emptiness does not vary
// where the windows can go carries no information.
bool finish_case_null(CaseNull& c, std::vector<std::string>& notes);

// The random stream of one case: from the seed and the case's name, so a
// case's null does not depend on which others are pooled or in which order.
std::mt19937_64 case_stream(std::uint64_t seed, const std::string& name);

// T = sum_c (S_c - m_c) / s_c against the sum of one placement per case per
// permutation (every null of the same length); nullopt for no case. `method`
// names the statistic and its null.
std::optional<PooledContrast> combine_case_nulls(const std::vector<const CaseNull*>& cases, std::uint64_t seed,
                                                 const std::string& method);

struct JamLayerPool {
  jam_layer::WindowMode mode = jam_layer::WindowMode::footprint;
  std::optional<PooledContrast> overall;
  std::map<std::string, PooledContrast> by_base;
};

struct CorrelationParams {
  jam_layer::WindowMode mode = jam_layer::CorrelationParams{}.mode;
  std::optional<double> after_peak_window;  // [m] default 2 heap D90, as analyse
  std::size_t permutations = 9999;
  std::uint64_t seed = 1;
};

// The jam windows of one case in its layer, as `jamscope analyse` places them
// (events before constant speed and windows not whole on the layer left out).
struct PlacedEvent {
  std::size_t event = 0;  // index into PoolCase::events
  jam_layer::JamWindow window;
};
std::vector<PlacedEvent> case_placed_events(const PoolCase& c, jam_layer::WindowMode mode,
                                            std::optional<double> after_peak_window);
std::vector<jam_layer::JamWindow> case_windows(const PoolCase& c, jam_layer::WindowMode mode,
                                           std::optional<double> after_peak_window);

JamLayerPool pool_jam_layer(const std::vector<const PoolCase*>& cases, const CorrelationParams& p,
                            std::vector<std::string>& notes);

struct LagCurve {
  std::size_t cases = 0;
  std::vector<double> lag;              // [m]
  std::vector<double> r;                // pooled r, NaN where no case has pairs
  std::vector<double> band_lo, band_hi; // 2.5 / 97.5 % of the null
  double lag_of_max = 0.0, r_max = 0.0; // [m]
  double p_max = 1.0;
};

struct LagScan {
  double bin = 0.0;      // [m]
  double max_lag = 0.0;  // [m]
  double blade_thickness = 0.0;  // [m] median over the cases scanned: lags 0 .. th lie under the blade
  std::size_t permutations = 0;
  std::optional<LagCurve> overall;
  std::map<std::string, LagCurve> by_base;
};

struct LagParams {
  double max_lag = 3e-3;         // [m]
  std::optional<double> bin;     // [m] default heap D50 / 4 (median over the cases)
  std::size_t permutations = 999;
  std::uint64_t seed = 2;
};

LagScan lag_scan(const std::vector<const PoolCase*>& cases, const LagParams& p, std::vector<std::string>& notes);

// The lags that lie under the blade's bottom face, 0 .. th, give or take one
// D90 (medians over the cases): where a lag maximum says x = U t - th.
std::pair<double, double> under_blade_lags(const std::vector<const PoolCase*>& cases);

// Can the lag scan see a mark where x = U t - th places it? Each case's
// emptiness profile is first shifted circularly (the real relation gone),
// then mixed with its force profile at a lag of th / 2 with weight r (both
// standardised); a planting passes when its maximum over lags has p < alpha
// and lies under the blade. A full null per planting would cost the scan's
// null a hundred times over: the plantings at one r are exchangeable, so the
// null maxima of a few shifts of each are pooled into one null for all of
// them (its critical value is the marginal one, not each planting's own).
// Effects are the planted r; realised is the pooled r at the planted lag
// (mean over plantings).
struct LagPowerParams {
  std::vector<double> rs{0.05, 0.1, 0.15, 0.2, 0.3};
  std::size_t plantings = 50;
  std::size_t shifts = 9;  // null draws per planting (50 x 9 = 450 per r)
  double alpha = 0.05;
  double target = 0.8;
  std::uint64_t seed = 13;
};
std::optional<StabilityPowerCurve> lag_scan_power(const std::vector<const PoolCase*>& cases, const LagParams& lp,
                                                  const LagPowerParams& p);
std::string lag_power_method(const LagPowerParams& p);

}  // namespace jam::pool
