#pragma once
// `jamscope pool`: the paper's conclusions measured over many cases, each
// with its number, its uncertainty and the cases behind it.
//
//   correlation     the layer is emptier where the blade was jammed
//                   (pooled_correlation.hpp), overall and per base, for the
//                   chosen jam window; the other window beside it
//   lag_scan        where in the layer a jam leaves its mark (x = U t - th)
//   stability       size ratio of the primary chain against the duration
//                   (jam_stability.hpp)
//   large_particles the size classes in heap, layer and jams
//                   (large_particles.hpp)
//   regime          full slip / jamming-limited / free flow per case
//                   (case_regime.hpp)
//   jam_rate        rough against smooth base, same gaps
//   survival        how long jams last, per case, base and all (jam_survival.hpp)
//   by_gap          jam frequency and layer quality against gap/D90 per base
//                   (layer_vs_gap.hpp)
//   verdicts        one line per claim: verdict, p-value, cases
//
// Verdicts (a family, adjusted for its size): each claim's two one-sided p
// give a two-sided p = min(1, 2 min(p_claim, p_opposite)); Holm's step-down
// adjusts them over every claim that has one; "supported" when the adjusted
// p is below alpha (0.05) and the effect lies in the paper's direction,
// "contradicted" when it lies the other way, "not shown" otherwise (with the
// power sections saying whether the jam -> defect test and the stability
// tests could have seen the effect),
// "not testable" when the data cannot answer, "not applicable" where the
// claim's regime is absent (jam -> defect on a base without jamming-limited
// cases; full-slip cases never enter it). Each line names its test, n, the
// effect and its interval where it has one.
#include <cstddef>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/pool/case_regime.hpp"
#include "analysis/pool/jam_layer_power.hpp"
#include "analysis/pool/jam_windows_2d.hpp"
#include "analysis/pool/jam_stability.hpp"
#include "analysis/pool/jam_stability_power.hpp"
#include "analysis/pool/jam_survival.hpp"
#include "analysis/pool/large_particles.hpp"
#include "analysis/pool/layer_vs_gap.hpp"
#include "analysis/pool/pool_inputs.hpp"
#include "analysis/pool/pooled_correlation.hpp"

namespace jam::pool {

struct PoolParams {
  CorrelationParams correlation;
  std::optional<double> half_width;  // [m] of the 2D jam windows along y; default 1 D90 per case
  PowerParams power;
  bool power_curve = true;
  LagParams lag;
  RegimeParams regime;
  SurvivalParams survival;
  std::size_t permutations = 9999;  // stability, large particles, jam rate
  std::uint64_t seed = 1;
  double alpha = 0.05;
  double small_gap_d90 = 2.0;  // the paper's full slip: smooth base at gaps up to 2.0 D90
};

struct JamRateByBase {
  std::size_t rough_cases = 0, smooth_cases = 0, strata = 0;
  double rough_median = 0.0, smooth_median = 0.0;  // [m-1]
  double u = 0.0;             // Mann-Whitney U, rough vs smooth
  double p_rough_more = 1.0;  // permutation of the base labels within each gap
  double p_smooth_more = 1.0;
  // Distinct base-label arrangements within the gaps: 1 / arrangements is the
  // smallest one-sided p the permutation test can give, whatever the data.
  double arrangements = 0.0;
};

struct Verdict {
  std::string claim, verdict, detail;
  std::string test;                     // the test's name
  std::optional<double> p_value;        // one-sided, the paper's direction
  std::optional<double> p_opposite;     // one-sided, the other direction
  std::optional<double> p_two_sided;    // min(1, 2 min(p_value, p_opposite))
  std::optional<double> p_adjusted;     // Holm over the family
  std::size_t cases = 0;
  std::size_t n = 0;                    // the test's units (cases, events, classes)
  std::string n_unit;
  std::optional<double> effect;         // in the units of effect_unit
  std::string effect_unit;
  std::optional<std::pair<double, double>> interval;  // 95 % of the effect, where there is one
};

struct CaseEntry {
  std::string name, base, folder;
  std::optional<double> gap, d90;
  std::optional<std::int64_t> seed;
  std::size_t events = 0;
  std::size_t events_before_constant_speed = 0;
  std::optional<double> constant_speed_time;
  double empty_fraction = 0.0;
  std::optional<double> noise;  // [N] the sigma its jams were judged on
  std::string threshold_scale;
};

struct PooledResult {
  PoolParams params;
  std::vector<std::string> notes;
  std::vector<CaseEntry> cases;
  JamLayerPool correlation;                 // the primary test: 2D windows on the coverage mask
  std::size_t correlation_whole_width = 0;  // its windows without a chain: the whole width
  std::size_t correlation_windows = 0;
  JamLayerPool correlation_width_averaged;  // the same windows on the width-averaged columns
  JamLayerPool correlation_other_window;    // 2D, the window mode not chosen, for comparison
  std::vector<std::string> correlation_left_out;  // full-slip cases: no jam -> defect test on them
  PowerSection power;
  LagScan lag;
  std::optional<StabilityPowerCurve> lag_power;  // of the lag scan's claim, on the cases' own profiles
  Stability stability;
  Stability stability_two;  // 2-particle chains alone
  StabilityPower stability_power;  // of the stability tests, on the events of `stability`
  LargeParticles large;
  std::optional<StabilityPowerCurve> depletion_power;  // of the depletion test, across large.rows' classes
  std::vector<CaseRegime> regimes;
  JamRateByBase jam_rate;
  SurvivalPool survival;
  std::vector<GapRow> by_gap;
  std::vector<Verdict> verdicts;
};

// What is wrong with the parameters, as "<option>: <problem>" with the
// options of `jamscope pool`; empty when they are usable.
std::vector<std::string> check_pool_params(const PoolParams& params);

// Throws jam::IoError when fewer than 2 cases are usable (the message lists
// the notes of the ones left out), jam::ConfigError for parameters that
// check_pool_params rejects.
PooledResult pool_cases(const PoolInputs& inputs, const PoolParams& params);

nlohmann::json pooled_json(const PooledResult& r);

// Holm's step-down adjustment of p (in place order kept); NaN entries are
// left out of the family and stay NaN.
std::vector<double> holm_adjust(const std::vector<double>& p);

}  // namespace jam::pool
