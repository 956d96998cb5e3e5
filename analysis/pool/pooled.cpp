#include "analysis/pool/pooled.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "analysis/pool/depletion_power.hpp"
#include "analysis/stats/statistics.hpp"
#include "sim/schema/number_text.hpp"
#include "sim/schema/errors.hpp"

namespace jam::pool {

using schema::fixed_or_dash;
using schema::p_number;

using namespace stats;

using nlohmann::json;

namespace {

using schema::kNaN;

// The paper's Fig. 7: size ratio about 2 in a long jam against 1.3 in a short one.
constexpr double kPaperFig7Factor = 2.0 / 1.3;

std::string p_clause(double p) { return "p = " + p_number(p); }

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json opt(const std::optional<double>& v) { return v ? num(*v) : json(nullptr); }

JamRateByBase jam_rate_by_base(const std::vector<const PoolCase*>& cases, const std::vector<CaseRegime>& regimes,
                               std::size_t permutations, std::uint64_t seed) {
  JamRateByBase out;
  // Strata: one per gap (to the nanometre); only gaps run on both bases count.
  std::map<long long, std::vector<std::size_t>> strata;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (!cases[i]->signal_available) continue;
    if (cases[i]->base != "rough" && cases[i]->base != "smooth") continue;
    if (!cases[i]->gap || !std::isfinite(regimes[i].jam_rate)) continue;  // no stratum, or jams that cannot be placed
    strata[std::llround(*cases[i]->gap * 1e9)].push_back(i);
  }
  std::vector<std::vector<std::size_t>> kept;
  std::vector<double> rate;
  std::vector<bool> rough;
  for (auto& [gap, members] : strata) {
    bool r = false, s = false;
    for (std::size_t i : members) (cases[i]->base == "rough" ? r : s) = true;
    if (!(r && s)) continue;
    std::vector<std::size_t> idx;
    for (std::size_t i : members) {
      idx.push_back(rate.size());
      rate.push_back(regimes[i].jam_rate);
      rough.push_back(cases[i]->base == "rough");
    }
    kept.push_back(std::move(idx));
  }
  out.strata = kept.size();
  out.arrangements = 1.0;
  for (const auto& idx : kept) {
    std::size_t k = 0;
    for (std::size_t i : idx) k += rough[i] ? 1 : 0;
    const double n = static_cast<double>(idx.size()), r = static_cast<double>(k);
    out.arrangements *= std::round(std::exp(std::lgamma(n + 1.0) - std::lgamma(r + 1.0) - std::lgamma(n - r + 1.0)));
  }
  auto split = [&](const std::vector<bool>& labels) {
    std::pair<std::vector<double>, std::vector<double>> rs;
    for (std::size_t i = 0; i < rate.size(); ++i) (labels[i] ? rs.first : rs.second).push_back(rate[i]);
    return rs;
  };
  const auto [r, s] = split(rough);
  out.rough_cases = r.size();
  out.smooth_cases = s.size();
  if (r.empty() || s.empty()) {
    out.rough_median = r.empty() ? kNaN : median(r);
    out.smooth_median = s.empty() ? kNaN : median(s);
    out.u = out.p_rough_more = out.p_smooth_more = kNaN;
    return out;
  }
  out.rough_median = median(r);
  out.smooth_median = median(s);
  out.u = mann_whitney_u(r, s);
  std::mt19937_64 rng(seed);
  std::vector<bool> labels = rough;
  std::vector<double> null, neg;
  for (std::size_t k = 0; k < permutations; ++k) {
    for (const auto& idx : kept) {
      for (std::size_t i = idx.size(); i > 1; --i) {
        const std::size_t j = index_below(rng, i);
        const bool t = labels[idx[i - 1]];
        labels[idx[i - 1]] = labels[idx[j]];
        labels[idx[j]] = t;
      }
    }
    const auto [pr, ps] = split(labels);
    null.push_back(mann_whitney_u(pr, ps));
    neg.push_back(-null.back());
  }
  out.p_rough_more = permutation_p(null, out.u);
  out.p_smooth_more = permutation_p(neg, -out.u);
  return out;
}

Verdict contrast_verdict(const std::string& claim, const std::optional<PooledContrast>& c) {
  Verdict v;
  v.claim = claim;
  v.test = "stratified permutation test of the 2D jam windows on the coverage mask (one-sided each way)";
  v.n_unit = "cases";
  v.effect_unit = "points of empty fraction, inside minus outside, mean over cases";
  if (!c) {
    v.verdict = "not testable";
    v.detail = "no case with jam windows on a layer";
    return v;
  }
  v.p_value = c->p_value;
  v.p_opposite = c->p_opposite;
  v.cases = v.n = c->cases;
  v.effect = 100 * c->mean_effect;
  if (c->interval) v.interval = std::make_pair(100 * c->interval->first, 100 * c->interval->second);
  v.detail = "empty fraction inside the jam windows minus elsewhere, mean over cases " + fixed_or_dash(100 * c->mean_effect, 1) +
             " points" +
             (c->interval ? " (95 % interval " + fixed_or_dash(100 * c->interval->first, 1) + " .. " + fixed_or_dash(100 * c->interval->second, 1) + ")"
                          : "") +
             ", " + std::to_string(c->windows) + " windows; opposite direction " + p_clause(c->p_opposite) +
             "; Fisher combination " + p_clause(c->fisher_p);
  return v;
}

// A claim's line with its test and units; its p-values and effect where the test could run (p finite).
Verdict claim_line(std::string claim, std::string test, std::string n_unit, std::string effect_unit, double p,
                   double p_opposite, double effect, std::size_t cases, std::size_t n) {
  Verdict v;
  v.claim = std::move(claim);
  v.test = std::move(test);
  v.n_unit = std::move(n_unit);
  v.effect_unit = std::move(effect_unit);
  v.cases = cases;
  v.n = n;
  if (std::isfinite(p)) {
    v.p_value = p;
    if (std::isfinite(p_opposite)) v.p_opposite = p_opposite;
    if (std::isfinite(effect)) v.effect = effect;
  }
  return v;
}

// The share of a base's cases that are jamming-limited; a base where they
// are not the majority has no jams to make defects (full slip, free flow).
bool jamming_limited(const std::vector<CaseRegime>& regimes, const std::string& base, std::string& why) {
  std::size_t n = 0, k = 0;
  for (const CaseRegime& g : regimes) {
    if (g.base != base) continue;
    ++n;
    k += g.regime == "jamming-limited" ? 1u : 0u;
  }
  why = std::to_string(k) + " of " + std::to_string(n) + " " + base + "-base cases are jamming-limited";
  return n > 0 && 2 * k > n;
}

// A test whose smallest attainable two-sided p (one-sided `floor`, doubled)
// is not below alpha cannot support or contradict anything, whatever the
// cases do: a property of the design, said as such and kept out of the family.
void not_testable_by_design(Verdict& v, double floor, double alpha) {
  const double two_sided = std::min(1.0, 2.0 * floor);
  if (!v.p_value || two_sided < alpha) return;
  v.verdict = "not testable";
  v.detail += "; the smallest two-sided p these cases allow is " + p_number(two_sided) + ", not below alpha = " +
              p_number(alpha) + ": no outcome could decide it (more cases needed)";
}

// What a test could have seen in these data (a planted curve of
// jam_stability_power.hpp or depletion_power.hpp), for its verdict's detail.
std::string curve_clause(const StabilityPowerCurve& c, double alpha, double target, double paper_effect) {
  const bool by_rho = c.test == "size_ratio_duration" || c.test == "depletion";
  const std::string on = c.test == "depletion" ? "classes" : c.test == "lag_scan" ? "profiles" : "events";
  std::string t = "; power on these " + on + " (planted, p < " + fixed_or_dash(alpha, 2) + "): ";
  if (c.test == "lag_scan") {
    t += c.min_detectable_realised
             ? fixed_or_dash(100 * target, 0) + " % at a pooled r of " + fixed_or_dash(*c.min_detectable_realised, 3) +
                   " at half the blade's thickness"
             : "below " + fixed_or_dash(100 * target, 0) + " % up to a planted r of " +
                   fixed_or_dash(c.effects.empty() ? kNaN : c.effects.back(), 2);
    return t + " (" + std::to_string(c.cases) + " cases)";
  }
  if (by_rho) {
    t += c.min_detectable_realised ? fixed_or_dash(100 * target, 0) + " % at a" +
                                         std::string(c.test == "depletion" ? " Spearman" : " within-case") + " rho of " +
                                         fixed_or_dash(*c.min_detectable_realised, 2)
                                   : "below " + fixed_or_dash(100 * target, 0) + " % up to a planted rho of " +
                                         fixed_or_dash(c.effects.empty() ? kNaN : c.effects.back(), 1) + " (realised " +
                                         fixed_or_dash(c.realised.empty() ? kNaN : c.realised.back(), 2) + ")";
  } else {
    t += fixed_or_dash(100 * power_at(c, paper_effect), 0) + " % at the paper's factor " + fixed_or_dash(paper_effect, 2) +
         ", " + fixed_or_dash(100 * target, 0) + " % at " +
         (c.min_detectable ? fixed_or_dash(*c.min_detectable, 2) : "none up to " + fixed_or_dash(c.effects.back(), 1));
  }
  if (c.test == "depletion") return t + " (" + std::to_string(c.events) + " classes)";
  return t + " (" + std::to_string(c.cases) + " cases can move it)";
}

std::string power_clause(const StabilityPower& sp, const std::string& test, double paper_effect) {
  for (const StabilityPowerCurve& c : sp.curves)
    if (c.test == test) return curve_clause(c, sp.alpha, sp.target, paper_effect);
  return "";
}

std::vector<Verdict> verdicts(const PooledResult& r, const std::vector<const PoolCase*>& cases) {
  std::vector<Verdict> out;
  {
    Verdict v = contrast_verdict("The layer is emptier where the blade was jammed (all cases, reported)", r.correlation.overall);
    // Both bases pooled: a summary, not a claim; the per-base lines are the claims.
    if (v.verdict != "not testable") v.verdict = "reported";
    out.push_back(v);
  }
  for (const auto& [base, c] : r.correlation.by_base) {
    Verdict v = contrast_verdict("The layer is emptier where the blade was jammed (" + base + " base)", c);
    std::string why;
    if (!jamming_limited(r.regimes, base, why)) {
      v.verdict = "not applicable";
      v.detail = why + ": no verdict on jam -> defect (reported: " + v.detail + ")";
    }
    out.push_back(v);
  }

  {
    Verdict v;
    v.claim = "A jam leaves its mark where x = U t - th places it (lag scan)";
    v.test = "pooled lag scan of force against emptiness, maximum over lags against circular-shift null (one-sided)";
    v.n_unit = "cases";
    v.effect_unit = "pooled Pearson r at its maximum";
    if (!r.lag.overall) {
      v.verdict = "not testable";
      v.detail = "no case with a signal, a blade path and a layer";
    } else {
      const LagCurve& c = *r.lag.overall;
      const auto [lo, hi] = under_blade_lags(cases);
      const double d = -lo, t = hi - d;  // the median D90 and blade thickness
      const bool under_blade = c.lag_of_max >= lo && c.lag_of_max <= hi;
      v.p_value = c.p_max;
      v.cases = v.n = c.cases;
      v.effect = c.r_max;
      v.detail = "pooled r peaks at " + fixed_or_dash(c.r_max, 3) + " at a lag of " + fixed_or_dash(c.lag_of_max * 1e3, 2) +
                 " mm (the blade's bottom face spans 0 .. " + fixed_or_dash(t * 1e3, 2) + " mm, D90 " + fixed_or_dash(d * 1e6, 0) + " µm)" +
                 (under_blade ? "" : "; the peak is not under the blade") +
                 (r.lag_power ? curve_clause(*r.lag_power, r.params.alpha, LagPowerParams{}.target, kNaN) : "");
      if (!under_blade) v.verdict = "not shown";
    }
    out.push_back(v);
  }
  {
    const Stability& s = r.stability;
    Verdict v = claim_line("Jammed chains with a larger size ratio last longer (Spearman, size ratio vs duration)",
                           "Spearman rho, permutations within cases (one-sided each way)", "events",
                           "Spearman rho within cases (event-weighted mean)", s.p_rho, s.p_rho_negative, s.rho_within,
                           s.cases, s.points.size());
    v.detail = "rho = " + fixed_or_dash(s.rho, 3) + " over " + std::to_string(s.points.size()) + " events, within cases " +
               fixed_or_dash(s.rho_within, 3) + " (" + std::to_string(s.rho_within_cases) + " cases); opposite " +
               p_clause(s.p_rho_negative) + power_clause(r.stability_power, "size_ratio_duration", kNaN);
    out.push_back(v);
    Verdict w = claim_line("Long jams have larger size ratios than short ones (paper Fig. 7: about 2 against 1.3)",
                           "Mann-Whitney U, permutations within cases (one-sided each way)", "events",
                           "size ratio, long minus short, median over cases", s.p_long_larger, s.p_long_smaller,
                           s.long_minus_short_per_case, s.cases, s.n_long + s.n_short);
    w.detail = "median size ratio long " + fixed_or_dash(s.median_long, 2) + " (" + std::to_string(s.n_long) + " events), short " +
               fixed_or_dash(s.median_short, 2) + " (" + std::to_string(s.n_short) + "); per case the median difference " +
               fixed_or_dash(s.long_minus_short_per_case, 2) + " over " + std::to_string(s.long_short_cases) + " cases; opposite " +
               p_clause(s.p_long_smaller) + power_clause(r.stability_power, "long_short", kPaperFig7Factor);
    out.push_back(w);
    Verdict q = claim_line("Persistent chains (the paper's stable jams) have larger size ratios than chains seen once",
                           "Mann-Whitney U, persistent against not, labels permuted within cases (one-sided each way)",
                           "events", "median size ratio, persistent minus not", s.p_persistent_larger,
                           s.p_persistent_smaller, s.median_persistent - s.median_fleeting, s.cases,
                           s.n_persistent + s.n_fleeting);
    q.detail = "median size ratio persistent " + fixed_or_dash(s.median_persistent, 2) + " (" + std::to_string(s.n_persistent) +
               " events), not " + fixed_or_dash(s.median_fleeting, 2) + " (" + std::to_string(s.n_fleeting) + ")" +
               power_clause(r.stability_power, "persistent", kPaperFig7Factor);
    out.push_back(q);
    // The same on 2-particle chains alone (Fig. 7's kind), reported beside: a chain's length sets d_max/d_min too.
    const Stability& t = r.stability_two;
    Verdict a = claim_line("2-particle chains only: larger size ratio lasts longer (reported)", v.test, "events",
                           v.effect_unit, t.p_rho, t.p_rho_negative, t.rho_within, t.cases, t.points.size());
    a.verdict = a.p_value ? "reported" : "not testable";
    a.detail = "rho = " + fixed_or_dash(t.rho, 3) + " over " + std::to_string(t.points.size()) + " events, within cases " +
               fixed_or_dash(t.rho_within, 3) + "; long " + fixed_or_dash(t.median_long, 2) + " (" + std::to_string(t.n_long) + "), short " +
               fixed_or_dash(t.median_short, 2) + " (" + std::to_string(t.n_short) + "), Mann-Whitney " + p_clause(t.p_long_larger);
    out.push_back(a);
  }
  {
    const LargeParticles& l = r.large;
    const double p_chains = l.chain_cases > 0 ? l.p_chains_larger : kNaN;
    Verdict v = claim_line("The particles that jam are larger than the heap's (sizes below the gap)",
                           "stratified permutation test over cases: chain mean diameter minus heap mean, against "
                           "draws from each case's own heap (one-sided each way)",
                           "cases", "% larger than the heap's mean diameter, mean over cases", p_chains,
                           l.p_chains_smaller, 100 * l.chain_excess, l.chain_cases, l.chain_cases);
    if (v.p_value && l.chain_excess_interval)
      v.interval = std::make_pair(100 * l.chain_excess_interval->first, 100 * l.chain_excess_interval->second);
    v.detail = std::to_string(l.chain_particles) + " particles below the gap in primary chains of " +
               std::to_string(l.chain_cases) + " cases (" + std::to_string(l.chain_particles_not_below_gap) +
               " at or above the gap left out), " + fixed_or_dash(100 * l.chain_excess, 1) +
               " % larger than their heap's mean; particle-level Mann-Whitney " + p_clause(l.particles_mann_whitney_p) +
               " (treats the particles as independent)";
    out.push_back(v);
    Verdict w = claim_line("The size classes missing from the layer are the ones that jam (paper Fig. 4)",
                           "Spearman rho across size classes (one-sided each way)", "size classes",
                           "Spearman rho (expected < 0)", l.classes_tested >= 3 ? l.p_rho_negative : kNaN,
                           l.p_rho_positive, l.rho, l.cases, l.classes_tested);
    w.detail = "Spearman rho " + fixed_or_dash(l.rho, 3) + " across " + std::to_string(l.classes_tested) +
               " classes between layer share / heap share and chain share / heap share (expected < 0)" +
               (r.depletion_power ? curve_clause(*r.depletion_power, r.params.alpha, DepletionPowerParams{}.target, kNaN) : "");
    out.push_back(w);
  }
  {
    Verdict v;
    v.claim = "Full slip on the smooth base at small gaps (<= " + fixed_or_dash(r.params.small_gap_d90, 1) + " D90), not on the rough";
    v.test = "Fisher's exact test (one-sided each way)";
    v.n_unit = "cases";
    v.effect_unit = "share of full-slip cases, smooth minus rough";
    std::size_t ks = 0, ns = 0, kr = 0, nr = 0;
    for (const CaseRegime& g : r.regimes) {
      if (!(g.gap_over_d90 <= r.params.small_gap_d90 + 0.05)) continue;
      const bool slip = g.regime == "full slip";
      if (g.base == "smooth") {
        ++ns;
        ks += slip;
      } else if (g.base == "rough") {
        ++nr;
        kr += slip;
      }
    }
    v.cases = v.n = ns + nr;
    if (ns == 0) {
      v.verdict = "not testable";
      v.detail = "no smooth-base case at a small gap";
    } else if (nr == 0) {
      v.verdict = "not testable";
      v.detail = std::to_string(ks) + " of " + std::to_string(ns) + " smooth small-gap cases in full slip, no rough case to compare";
    } else {
      v.p_value = fisher_exact_greater(ks, ns - ks, kr, nr - kr);
      v.p_opposite = fisher_exact_greater(kr, nr - kr, ks, ns - ks);
      v.effect = static_cast<double>(ks) / static_cast<double>(ns) - static_cast<double>(kr) / static_cast<double>(nr);
      v.detail = std::to_string(ks) + " of " + std::to_string(ns) + " smooth and " + std::to_string(kr) + " of " +
                 std::to_string(nr) + " rough small-gap cases in full slip (Fisher's exact test)";
      // The most extreme table: every smooth case slips, no rough one does.
      not_testable_by_design(v, fisher_exact_greater(ns, 0, 0, nr), r.params.alpha);
    }
    out.push_back(v);
  }
  {
    const JamRateByBase& j = r.jam_rate;
    Verdict v = claim_line("A rough base jams more often than a smooth one at the same gap",
                           "Mann-Whitney U of jams per mm at constant speed, base labels permuted within gaps "
                           "(one-sided each way)",
                           "cases", "median jams per mm, rough minus smooth", j.p_rough_more, j.p_smooth_more,
                           (j.rough_median - j.smooth_median) * 1e-3, j.rough_cases + j.smooth_cases,
                           j.rough_cases + j.smooth_cases);
    v.detail = "median jams per mm of layer rough " + fixed_or_dash(j.rough_median * 1e-3, 2) + ", smooth " + fixed_or_dash(j.smooth_median * 1e-3, 2) +
               " over " + std::to_string(j.strata) + " gaps; opposite " + p_clause(j.p_smooth_more);
    if (j.arrangements > 0.0)
      not_testable_by_design(v, std::max(1.0 / j.arrangements, 1.0 / static_cast<double>(r.params.permutations + 1)),
                             r.params.alpha);
    out.push_back(v);
  }

  // The family: every claim with a p that is not set aside. Holm over their two-sided p.
  std::vector<double> family;
  std::vector<std::size_t> member;
  for (std::size_t i = 0; i < out.size(); ++i) {
    Verdict& v = out[i];
    if (!v.p_value || v.verdict == "reported" || v.verdict == "not applicable" || v.verdict == "not testable") continue;
    // A test with one direction only (the lag scan's maximum) keeps its one-sided p.
    v.p_two_sided = v.p_opposite ? std::min(1.0, 2.0 * std::min(*v.p_value, *v.p_opposite)) : *v.p_value;
    family.push_back(*v.p_two_sided);
    member.push_back(i);
  }
  const std::vector<double> adjusted = holm_adjust(family);
  for (std::size_t k = 0; k < member.size(); ++k) {
    Verdict& v = out[member[k]];
    v.p_adjusted = adjusted[k];
    const bool forward = !v.p_opposite || *v.p_value <= *v.p_opposite;
    if (!v.verdict.empty()) continue;  // decided already (a lag maximum away from the blade)
    v.verdict = adjusted[k] < r.params.alpha ? (forward ? "supported" : "contradicted") : "not shown";
  }
  for (Verdict& v : out)
    if (v.verdict.empty()) v.verdict = "not testable";
  return out;
}

json contrast_json(const PooledContrast& c) {
  json per = json::array();
  for (const CaseContrast& k : c.per_case)
    per.push_back({{"case", k.name}, {"base", k.base}, {"windows", k.windows}, {"empty_inside", k.empty_inside},
                   {"empty_outside", k.empty_outside}, {"statistic", k.statistic}, {"p_value", k.p_value},
                   {"null_mean", k.null_mean}, {"null_sd", k.null_sd}});
  return {{"p_value", c.p_value},
          {"statistic", c.statistic},
          {"method", c.method},
          {"cases", c.cases},
          {"windows", c.windows},
          {"p_value_opposite", c.p_opposite},
          {"fisher_p_value", c.fisher_p},
          {"mean_effect", c.mean_effect},
          {"interval_95", c.interval ? json::array({c.interval->first, c.interval->second}) : json(nullptr)},
          {"per_case", std::move(per)}};
}

json jam_layer_json(const JamLayerPool& j) {
  json out = j.overall ? contrast_json(*j.overall)
                       : json{{"p_value", nullptr}, {"statistic", nullptr}, {"method", nullptr}, {"cases", 0},
                              {"windows", 0}, {"p_value_opposite", nullptr}, {"fisher_p_value", nullptr},
                              {"mean_effect", nullptr}, {"interval_95", nullptr}, {"per_case", json::array()}};
  out["window_mode"] = std::string(jam_layer::to_string(j.mode));
  json by = json::object();
  for (const auto& [base, c] : j.by_base) by[base] = contrast_json(c);
  out["by_base"] = std::move(by);
  return out;
}

json lag_json(const LagCurve& c) {
  json r = json::array(), lo = json::array(), hi = json::array();
  for (std::size_t i = 0; i < c.r.size(); ++i) {
    r.push_back(num(c.r[i]));
    lo.push_back(num(c.band_lo[i]));
    hi.push_back(num(c.band_hi[i]));
  }
  return {{"cases", c.cases}, {"lag", c.lag}, {"r", r}, {"band_lo", lo}, {"band_hi", hi},
          {"lag_of_max", c.lag_of_max}, {"r_max", c.r_max}, {"p_max", c.p_max}};
}

}  // namespace

std::vector<double> holm_adjust(const std::vector<double>& p) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::isfinite(p[i])) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> out(p.size(), kNaN);
  const std::size_t m = order.size();
  double running = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    // Step-down: the k-th smallest times (m - k), never below the one before it.
    running = std::max(running, std::min(1.0, static_cast<double>(m - k) * p[order[k]]));
    out[order[k]] = running;
  }
  return out;
}

std::vector<std::string> check_pool_params(const PoolParams& p) {
  std::vector<std::string> out;
  const auto finite_positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto fraction = [](double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; };
  if (!(std::isfinite(p.alpha) && p.alpha > 0.0 && p.alpha <= 0.5)) out.push_back("--alpha: must be in (0, 0.5]");
  if (p.correlation.permutations == 0) out.push_back("--permutations: must be >= 1");
  if (p.lag.permutations == 0) out.push_back("--lag-permutations: must be >= 1");
  if (p.permutations == 0) out.push_back("permutations: must be >= 1");
  if (!finite_positive(p.lag.max_lag)) out.push_back("--max-lag: must be a finite number > 0 [m]");
  if (p.lag.bin && !finite_positive(*p.lag.bin)) out.push_back("--lag-bin: must be a finite number > 0 [m]");
  if (p.correlation.after_peak_window && !finite_positive(*p.correlation.after_peak_window))
    out.push_back("--jam-window: must be a finite number > 0 [m]");
  if (!finite_positive(p.regime.front_length)) out.push_back("--front-length: must be a finite number > 0 [m]");
  if (!fraction(p.regime.slip_max_coverage)) out.push_back("--slip-max-coverage: must be in [0, 1]");
  if (!fraction(p.regime.free_min_coverage)) out.push_back("--free-min-coverage: must be in [0, 1]");
  if (!std::isfinite(p.small_gap_d90)) out.push_back("small_gap_d90: must be finite");
  if (p.half_width && !finite_positive(*p.half_width)) out.push_back("--half-width: must be a finite number > 0 [m]");
  if (p.power.resamples == 0) out.push_back("--power-resamples: must be >= 1");
  if (p.power.permutations == 0) out.push_back("--power-permutations: must be >= 1");
  if (p.power.plantings == 0) out.push_back("power plantings: must be >= 1");
  for (std::size_t n : p.power.case_counts)
    if (n < 1 || n > 100000) out.push_back("--power-cases: each must be in 1 .. 100000");
  for (double d : p.power.depths)
    if (!(std::isfinite(d) && d > 0.0 && d <= 1.0)) out.push_back("--power-depths: each must be in (0, 1]");
  if (!(std::isfinite(p.survival.floor) && p.survival.floor >= 0.0))
    out.push_back("--survival-floor: must be a finite duration >= 0 [s]");
  if (!(p.survival.level > 0.0 && p.survival.level < 1.0)) out.push_back("survival level: must be in (0, 1)");
  return out;
}

PooledResult pool_cases(const PoolInputs& inputs, const PoolParams& params) {
  if (const auto problems = check_pool_params(params); !problems.empty()) {
    const std::string& first = problems.front();
    const std::size_t colon = first.find(": ");
    throw ConfigError("pool parameters", first.substr(0, colon), first.substr(colon + 2));
  }
  if (inputs.cases.size() < 2) {
    std::string why;
    for (const std::string& n : inputs.notes) why += "\n  " + n;
    throw IoError("pool: expected at least 2 usable cases, got " + std::to_string(inputs.cases.size()) +
                  (why.empty() ? std::string() : ":" + why));
  }
  PooledResult r;
  r.params = params;
  r.notes = inputs.notes;
  std::vector<const PoolCase*> cases;
  for (const PoolCase& c : inputs.cases) {
    cases.push_back(&c);
    r.cases.push_back({c.name, c.base, c.dir.string(), c.gap, c.d90, c.seed, c.events.size(),
                       c.events_before_constant_speed(), c.constant_speed_time, c.empty_fraction, c.noise,
                       c.threshold_scale});
  }
  for (const PoolCase* c : cases) r.regimes.push_back(case_regime(*c, params.regime));
  // A full-slip case has no layer for a jam to mark: it stays out of jam -> defect.
  std::vector<const PoolCase*> layered;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (r.regimes[i].regime == "full slip") {
      r.correlation_left_out.push_back(cases[i]->name);
    } else {
      layered.push_back(cases[i]);
    }
  }
  if (!r.correlation_left_out.empty())
    r.notes.push_back(std::to_string(r.correlation_left_out.size()) +
                      " full-slip cases left out of the jam -> defect tests (regime)");
  Windows2DParams w2;
  w2.mode = params.correlation.mode;
  w2.after_peak_window = params.correlation.after_peak_window;
  w2.half_width = params.half_width;
  w2.permutations = params.correlation.permutations;
  w2.seed = params.correlation.seed;
  const JamLayerPool2D primary = pool_jam_layer_2d(layered, w2, r.notes);
  r.correlation = primary.pool;
  r.correlation_whole_width = primary.whole_width_windows;
  r.correlation_windows = primary.windows;
  std::vector<std::string> ignored;  // the primary test's notes say it already
  r.correlation_width_averaged = pool_jam_layer(layered, params.correlation, ignored);
  Windows2DParams other = w2;
  other.mode = other.mode == jam_layer::WindowMode::footprint ? jam_layer::WindowMode::after_peak : jam_layer::WindowMode::footprint;
  r.correlation_other_window = pool_jam_layer_2d(layered, other, ignored).pool;
  if (params.power_curve) {
    PowerParams pp = params.power;
    pp.alpha = params.alpha;
    r.power = jam_layer_power(layered, w2, pp, r.notes);
  }
  r.lag = lag_scan(cases, params.lag, r.notes);
  if (params.power_curve) {
    LagPowerParams lp;
    lp.alpha = params.alpha;
    lp.seed = params.power.seed + 4;
    r.lag_power = lag_scan_power(cases, params.lag, lp);
  }
  r.stability = jam_stability(cases, params.permutations, params.seed);
  r.stability_two = jam_stability(cases, params.permutations, params.seed, StabilityFilter{true});
  if (params.power_curve) {
    StabilityPowerParams sp;
    sp.resamples = params.power.resamples;
    sp.permutations = params.power.permutations;
    sp.alpha = params.alpha;
    sp.seed = params.power.seed + 2;
    r.stability_power = jam_stability_power(r.stability, sp);
  }
  r.large = large_particles(cases, params.permutations, params.seed);
  if (params.power_curve) {
    DepletionPowerParams dp;
    dp.resamples = params.power.resamples;
    dp.alpha = params.alpha;
    dp.seed = params.power.seed + 3;
    r.depletion_power = depletion_power(r.large, dp);
  }
  r.jam_rate = jam_rate_by_base(cases, r.regimes, params.permutations, params.seed);
  r.survival = jam_survival(cases, params.survival);
  r.by_gap = layer_vs_gap(cases, r.regimes, params.survival.level);
  r.verdicts = verdicts(r, cases);
  return r;
}

namespace {

json fit_json(const std::optional<stats::ExponentialFit>& f) {
  if (!f) return nullptr;
  return {{"n", f->n},
          {"t0", f->t0},
          {"rate", f->rate},
          {"rate_interval", {f->rate_lo, f->rate_hi}},
          {"level", f->level},
          {"mean_excess", 1.0 / f->rate},
          {"weibull_shape", f->weibull_shape},
          {"heavier_tail_z", f->heavier_tail_z},
          {"heavier_tail_p", f->heavier_tail_p}};
}

json group_json(const SurvivalGroup& g) {
  json s = json::array();
  for (const stats::SurvivalPoint& q : g.survival) s.push_back({q.t, q.surviving});
  return {{"name", g.name}, {"base", g.base},         {"cases", g.cases},    {"durations", g.durations.size()},
          {"censored", g.censored}, {"fit", fit_json(g.fit)}, {"survival", std::move(s)}};
}

json survival_json(const SurvivalPool& s) {
  json per_case = json::array(), by_base = json::array();
  for (const SurvivalGroup& g : s.per_case) per_case.push_back(group_json(g));
  for (const SurvivalGroup& g : s.by_base) by_base.push_back(group_json(g));
  return {{"floor", s.params.floor},
          {"level", s.params.level},
          {"method",
           "durations of the events at constant speed, those cut by the end of the signal left out; exponential "
           "above the floor: rate = n / sum(t - t0) with its exact Gamma(n, 1) interval; heavier tail: Weibull shape "
           "by maximum likelihood, one-sided signed-root likelihood-ratio p; equal rates across cases: likelihood "
           "ratio, chi^2 with cases - 1 degrees of freedom"},
          {"all", group_json(s.all)},
          {"by_base", std::move(by_base)},
          {"per_case", std::move(per_case)},
          {"heterogeneity", {{"cases", s.heterogeneity_cases}, {"lr", opt(s.heterogeneity_lr)}, {"p_value", opt(s.heterogeneity_p)}}}};
}

json power_curve_json(const StabilityPowerCurve& c) {
  json rows = json::array();
  for (std::size_t k = 0; k < c.effects.size(); ++k)
    rows.push_back({{"effect", c.effects[k]}, {"detection_rate", c.detection[k]}, {"realised", num(c.realised[k])}});
  return {{"test", c.test}, {"effect_unit", c.effect_unit}, {"events", c.events}, {"cases", c.cases},
          {"by_effect", std::move(rows)}, {"min_detectable", opt(c.min_detectable)},
          {"min_detectable_realised", opt(c.min_detectable_realised)}};
}

json stability_power_json(const StabilityPower& sp) {
  json curves = json::array();
  for (const StabilityPowerCurve& c : sp.curves) curves.push_back(power_curve_json(c));
  return {{"method", sp.method.empty() ? json(nullptr) : json(sp.method)}, {"alpha", sp.alpha},
          {"target_power", sp.target}, {"resamples", sp.resamples}, {"permutations", sp.permutations},
          {"curves", std::move(curves)}};
}

json depletion_power_json(const PooledResult& r) {
  if (!r.depletion_power) return nullptr;
  DepletionPowerParams dp;
  dp.resamples = r.params.power.resamples;
  dp.alpha = r.params.alpha;
  return {{"method", depletion_power_method(dp)}, {"alpha", dp.alpha}, {"target_power", dp.target},
          {"resamples", dp.resamples}, {"permutations", dp.permutations}, {"curve", power_curve_json(*r.depletion_power)}};
}

json over_json(const OverCases& o) { return {{"n", o.n}, {"mean", opt(o.mean)}, {"sd", opt(o.sd)}}; }

json by_gap_json(const std::vector<GapRow>& rows) {
  json out = json::array();
  for (const GapRow& g : rows)
    out.push_back({{"base", g.base},
                   {"gap_over_d90", g.gap_over_d90},
                   {"cases", g.cases},
                   {"jam_frequency",
                    {{"cases", g.counted_cases},
                     {"jams", g.jams},
                     {"layer_length", g.length},
                     {"per_mm", opt(g.per_mm)},
                     {"interval_per_mm", g.per_mm ? json::array({*g.per_mm_lo, *g.per_mm_hi}) : json(nullptr)}}},
                   {"empty_area_fraction", over_json(g.empty)},
                   {"packing_mean", over_json(g.packing_mean)},
                   {"packing_cv", over_json(g.packing_cv)},
                   {"sa", over_json(g.sa)},
                   {"laguerre_mean", over_json(g.laguerre_mean)},
                   {"patch_mean_length", over_json(g.patch_mean_length)},
                   {"patch_probability_d50_per_mm", over_json(g.patch_probability_d50)}});
  return out;
}

}  // namespace

json pooled_json(const PooledResult& r) {
  json cases = json::array();
  for (const CaseEntry& c : r.cases)
    cases.push_back({{"name", c.name}, {"base", c.base}, {"folder", c.folder}, {"gap_height", opt(c.gap)},
                     {"d90", opt(c.d90)}, {"seed", c.seed ? json(*c.seed) : json(nullptr)}, {"events", c.events},
                     {"events_before_constant_speed", c.events_before_constant_speed},
                     {"constant_speed_time", opt(c.constant_speed_time)},
                     {"empty_area_fraction", c.empty_fraction},
                     {"noise", opt(c.noise)},
                     {"threshold_scale", c.threshold_scale.empty() ? json(nullptr) : json(c.threshold_scale)}});
  std::size_t early = 0, all_events = 0;
  std::vector<double> sigmas;
  std::set<std::string> scales;
  for (const CaseEntry& c : r.cases) {
    early += c.events_before_constant_speed;
    all_events += c.events;
    if (c.noise) sigmas.push_back(*c.noise);
    scales.insert(c.threshold_scale.empty() ? "unknown" : c.threshold_scale);
  }
  std::sort(sigmas.begin(), sigmas.end());
  // Which scale the pooled jams were judged on: one given sigma for every case is the
  // study scale (`study --reanalyse --study-scale`), each its own is the signal scale.
  json jam_scale = {{"scales", std::vector<std::string>(scales.begin(), scales.end())},
                    {"noise_min", sigmas.empty() ? json(nullptr) : json(sigmas.front())},
                    {"noise_max", sigmas.empty() ? json(nullptr) : json(sigmas.back())},
                    {"one_sigma_for_all", !sigmas.empty() && sigmas.front() == sigmas.back() &&
                                              sigmas.size() == r.cases.size()}};
  json lag = {{"bin", r.lag.bin}, {"max_lag", r.lag.max_lag}, {"permutations", r.lag.permutations},
              {"blade_thickness", r.lag.blade_thickness},
              {"method",
               "pooled Pearson r (pair-weighted mean over cases) of F(x) = excess force over its baseline laid at "
               "x = x_front(t) - th and the empty fraction e(x + lag); null: each case's profile shifted circularly "
               "at random; band: pointwise 2.5-97.5 %; p_max: observed maximum against the null's maxima over all lags"}};
  if (r.lag_power) {
    LagPowerParams lp;
    lp.alpha = r.params.alpha;
    lag["power"] = {{"method", lag_power_method(lp)}, {"alpha", lp.alpha}, {"target_power", lp.target},
                    {"plantings", lp.plantings}, {"null_shifts_per_planting", lp.shifts},
                    {"curve", power_curve_json(*r.lag_power)}};
  } else {
    lag["power"] = nullptr;
  }
  if (r.lag.overall) {
    lag.update(lag_json(*r.lag.overall));
  } else {
    for (const char* k : {"cases", "lag_of_max", "r_max", "p_max"}) lag[k] = nullptr;
    for (const char* k : {"lag", "r", "band_lo", "band_hi"}) lag[k] = json::array();
  }
  json lag_by = json::object();
  for (const auto& [base, c] : r.lag.by_base) lag_by[base] = lag_json(c);
  lag["by_base"] = std::move(lag_by);

  const Stability& s = r.stability;
  json points = json::array();
  for (const StabilityPoint& p : s.points)
    points.push_back({{"case", p.case_name}, {"base", p.base}, {"class", p.jam_class}, {"size_ratio", p.size_ratio},
                      {"duration", p.duration}, {"largest_to_gap", p.largest_to_gap}, {"chain_size", p.chain_size}});
  json stability = {{"events", s.points.size()}, {"cases", s.cases}, {"spearman_rho", num(s.rho)},
                    {"p_value", num(s.p_rho)}, {"p_value_opposite", num(s.p_rho_negative)},
                    {"short", {{"count", s.n_short}, {"median_size_ratio", num(s.median_short)}}},
                    {"long", {{"count", s.n_long}, {"median_size_ratio", num(s.median_long)}}},
                    {"mann_whitney_u", num(s.u)}, {"mann_whitney_p", num(s.p_long_larger)},
                    {"mann_whitney_p_opposite", num(s.p_long_smaller)}, {"permutations", s.permutations},
                    {"spearman_rho_within_cases", num(s.rho_within)},
                    {"long_minus_short_median_over_cases", num(s.long_minus_short_per_case)},
                    {"persistent", {{"count", s.n_persistent}, {"median_size_ratio", num(s.median_persistent)},
                                    {"not_persistent_count", s.n_fleeting},
                                    {"not_persistent_median_size_ratio", num(s.median_fleeting)},
                                    {"mann_whitney_p", num(s.p_persistent_larger)},
                                    {"mann_whitney_p_opposite", num(s.p_persistent_smaller)}}},
                    {"two_particle_chains",
                     {{"events", r.stability_two.points.size()}, {"spearman_rho", num(r.stability_two.rho)},
                      {"spearman_rho_within_cases", num(r.stability_two.rho_within)},
                      {"p_value", num(r.stability_two.p_rho)},
                      {"p_value_opposite", num(r.stability_two.p_rho_negative)},
                      {"mann_whitney_p", num(r.stability_two.p_long_larger)},
                      {"mann_whitney_p_opposite", num(r.stability_two.p_long_smaller)}}},
                    {"power", stability_power_json(r.stability_power)},
                    {"method", "primary chain (peak_chain: the frame nearest the peak; else the strongest bottleneck) of each event at constant speed; Spearman rho of size ratio and duration, "
                               "Mann-Whitney U of long against short size ratios; p-values from permutations within "
                               "each case, one-sided in the paper's direction"},
                    {"points", std::move(points)}};

  const LargeParticles& l = r.large;
  json rows = json::array();
  for (const ClassRow& c : l.rows)
    rows.push_back({{"diameter", c.diameter}, {"heap", c.heap}, {"layer", c.layer}, {"chains", c.chains},
                    {"heap_share", num(c.heap_share)}, {"layer_share", num(c.layer_share)},
                    {"chain_share", num(c.chain_share)}, {"layer_over_heap", num(c.layer_ratio)},
                    {"chains_over_heap", num(c.chain_ratio)}});
  json large = {{"classes", std::move(rows)}, {"cases", l.cases}, {"chain_particles", l.chain_particles},
                {"unclassed_chain_particles", l.unclassed}, {"chains_larger_p_value", num(l.p_chains_larger)},
                {"chains_smaller_p_value", num(l.p_chains_smaller)}, {"chain_cases", l.chain_cases},
                {"chain_excess", num(l.chain_excess)},
                {"chain_excess_interval_95", l.chain_excess_interval ? json::array({l.chain_excess_interval->first,
                                                                                   l.chain_excess_interval->second})
                                                                     : json(nullptr)},
                {"chain_particles_not_below_gap", l.chain_particles_not_below_gap},
                {"particles_mann_whitney_p_value", num(l.particles_mann_whitney_p)},
                {"method", "classes with d below each case's gap only; chains against heaps: stratified permutation "
                           "over cases (chain mean minus heap mean against draws from the case's heap); depletion: "
                           "Spearman across classes, classes permuted"},
                {"depletion_spearman_rho", num(l.rho)}, {"depletion_p_value", num(l.p_rho_negative)},
                {"depletion_p_value_opposite", num(l.p_rho_positive)},
                {"classes_tested", l.classes_tested}, {"depletion_power", depletion_power_json(r)}};

  json regimes = json::array();
  for (const CaseRegime& g : r.regimes)
    regimes.push_back({{"case", g.name}, {"base", g.base}, {"gap_over_d90", num(g.gap_over_d90)}, {"regime", g.regime},
                       {"coverage", g.coverage}, {"front_share", num(g.front_share)}, {"front_share_threshold", g.front_threshold},
                       {"jams_on_layer", g.jams_on_layer}, {"long_jams_on_layer", g.long_jams_on_layer},
                       {"jam_rate", num(g.jam_rate)}, {"reason", g.reason}});

  const JamRateByBase& j = r.jam_rate;
  json verdicts = json::array();
  for (const Verdict& v : r.verdicts)
    verdicts.push_back({{"claim", v.claim}, {"verdict", v.verdict}, {"test", v.test}, {"p_value", opt(v.p_value)},
                        {"p_value_opposite", opt(v.p_opposite)}, {"p_two_sided", opt(v.p_two_sided)},
                        {"p_adjusted", opt(v.p_adjusted)}, {"cases", v.cases}, {"n", v.n}, {"n_unit", v.n_unit},
                        {"effect", opt(v.effect)}, {"effect_unit", v.effect_unit},
                        {"interval_95", v.interval ? json::array({v.interval->first, v.interval->second}) : json(nullptr)},
                        {"detail", v.detail}});
  json power_curves = json::array();
  for (const PowerCurve& c : r.power.curves) {
    json grid = json::array();
    for (std::size_t i = 0; i < c.grid_depths.size(); ++i)
      grid.push_back({{"depth", c.grid_depths[i]}, {"detection_rate", c.grid_detection[i]}});
    json depth_rows = json::array();
    for (std::size_t d = 0; d < c.depths.size(); ++d)
      depth_rows.push_back({{"depth", c.depths[d]}, {"mean_effect", c.mean_effect[d]}, {"detection_rate", c.detection[d]}});
    power_curves.push_back({{"group", c.group}, {"cases_given", c.cases_given}, {"case_counts", c.case_counts},
                            {"by_depth", std::move(depth_rows)}, {"at_given_cases", std::move(grid)},
                            {"min_detectable_depth", opt(c.min_detectable_depth)}});
  }
  json power = {{"method", r.power.method.empty() ? json(nullptr) : json(r.power.method)},
                {"alpha", r.power.alpha}, {"target_power", r.power.target},
                {"resamples", r.power.resamples}, {"permutations", r.power.permutations},
                {"curves", std::move(power_curves)}};
  json correlation = jam_layer_json(r.correlation);
  correlation["windows_whole_width"] = r.correlation_whole_width;
  correlation["windows_2d"] = r.correlation_windows;
  correlation["half_width"] = opt(r.params.half_width);
  correlation["left_out_full_slip"] = r.correlation_left_out;

  const PoolParams& p = r.params;
  return {{"schema", "jamscope.pooled/1"},
          {"survival", survival_json(r.survival)},
          {"by_gap", by_gap_json(r.by_gap)},
          {"notes", r.notes},
          {"cases", std::move(cases)},
          {"events", all_events},
          {"events_before_constant_speed", early},
          {"jam_scale", std::move(jam_scale)},
          {"correlation", std::move(correlation)},
          {"correlation_width_averaged", jam_layer_json(r.correlation_width_averaged)},
          {"correlation_other_window", jam_layer_json(r.correlation_other_window)},
          {"power", std::move(power)},
          {"multiplicity", {{"method", "Holm step-down over the two-sided p of every claim with a verdict"},
                            {"family_size", std::count_if(r.verdicts.begin(), r.verdicts.end(),
                                                          [](const Verdict& v) { return v.p_adjusted.has_value(); })},
                            {"alpha", r.params.alpha}}},
          {"lag_scan", std::move(lag)},
          {"stability", std::move(stability)},
          {"large_particles", std::move(large)},
          {"regime", std::move(regimes)},
          {"jam_rate",
           {{"rough_cases", j.rough_cases}, {"smooth_cases", j.smooth_cases}, {"gaps", j.strata},
            {"label_arrangements", j.arrangements},
            {"rough_median", num(j.rough_median)}, {"smooth_median", num(j.smooth_median)},
            {"mann_whitney_u", num(j.u)}, {"p_value", num(j.p_rough_more)}, {"p_value_opposite", num(j.p_smooth_more)},
            {"unit", "jams per metre of layer"}}},
          {"verdicts", std::move(verdicts)},
          {"parameters",
           {{"window_mode", std::string(jam_layer::to_string(p.correlation.mode))},
            {"after_peak_window", opt(p.correlation.after_peak_window)},
            {"correlation_permutations", p.correlation.permutations},
            {"lag_bin", r.lag.bin},
            {"max_lag", p.lag.max_lag},
            {"lag_permutations", p.lag.permutations},
            {"permutations", p.permutations},
            {"seed", p.seed},
            {"alpha", p.alpha},
            {"small_gap_d90", p.small_gap_d90},
            {"half_width", opt(p.half_width)},
            {"power_depths", p.power.depths},
            {"power_resamples", p.power.resamples},
            {"power_permutations", p.power.permutations},
            {"power_plantings", p.power.plantings},
            {"survival_floor", p.survival.floor},
            {"regime", {{"front_length", p.regime.front_length}, {"slip_max_coverage", p.regime.slip_max_coverage},
                        {"free_min_coverage", p.regime.free_min_coverage}}}}}};
}

}  // namespace jam::pool
