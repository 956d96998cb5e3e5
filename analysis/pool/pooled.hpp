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
//   verdicts        one line per claim: verdict, p-value, cases
//
// Verdicts: "supported" when the one-sided p in the paper's direction is
// below alpha (0.05), "contradicted" when the one in the opposite direction
// is, "not shown" otherwise, "not testable" when the data cannot answer.
#include <cstddef>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/pool/case_regime.hpp"
#include "analysis/pool/jam_stability.hpp"
#include "analysis/pool/large_particles.hpp"
#include "analysis/pool/pool_inputs.hpp"
#include "analysis/pool/pooled_correlation.hpp"

namespace jam::pool {

struct PoolParams {
  CorrelationParams correlation;
  LagParams lag;
  RegimeParams regime;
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
};

struct Verdict {
  std::string claim, verdict, detail;
  std::optional<double> p_value;
  std::size_t cases = 0;
};

struct CaseEntry {
  std::string name, base, folder;
  std::optional<double> gap, d90;
  std::optional<std::int64_t> seed;
  std::size_t events = 0;
  double empty_fraction = 0.0;
};

struct PooledResult {
  PoolParams params;
  std::vector<std::string> notes;
  std::vector<CaseEntry> cases;
  JamLayerPool correlation;
  JamLayerPool correlation_other_window;  // the window mode not chosen, for comparison
  LagScan lag;
  Stability stability;
  LargeParticles large;
  std::vector<CaseRegime> regimes;
  JamRateByBase jam_rate;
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

}  // namespace jam::pool
