#include "analysis/report/pool_report.hpp"

#include <cmath>
#include <cstdio>
#include <system_error>

#include "analysis/pool/pool_figures.hpp"
#include "sim/schema/number_text.hpp"
#include "analysis/report/study_explorer.hpp"
#include "analysis/formats/vega_bundle.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/atomic_file.hpp"

namespace jam::report {

using namespace formats;
using namespace pool;
using schema::fixed_or_dash;
using schema::p_number;

namespace fs = std::filesystem;

namespace {

std::string p_text(const std::optional<double>& p) { return p ? p_number(*p) : "-"; }

}  // namespace

void add_pool_sections(formats::Html& h, const PooledResult& r) {
  h.h2("The paper's claims, pooled over the cases", "pooled");
  std::vector<std::vector<std::string>> rows;
  for (const Verdict& v : r.verdicts) {
    const std::string effect =
        v.effect ? fixed_or_dash(*v.effect, 3) + (v.interval ? " (" + fixed_or_dash(v.interval->first, 2) + " .. " + fixed_or_dash(v.interval->second, 2) + ")" : "") +
                       " " + v.effect_unit
                 : "-";
    rows.push_back({v.claim, v.verdict, v.test, std::to_string(v.n) + " " + v.n_unit, effect, p_text(v.p_value),
                    p_text(v.p_two_sided), p_text(v.p_adjusted), v.detail});
  }
  h.table({"claim", "verdict", "test", "n", "effect (95 % interval)", "p (one-sided)", "p (two-sided)", "p (Holm)",
           "numbers"},
          rows, {false, false, false, true, false, true, true, true, false});
  h.p("Verdicts: each claim's two-sided p (twice the smaller one-sided p) is adjusted by Holm's step-down over every "
      "claim with a verdict; supported when the adjusted p is below " + fixed_or_dash(r.params.alpha, 2) +
      " and the effect lies in the paper's direction, contradicted when it lies the other way, not shown otherwise "
      "(the power curve below says whether the jam -> defect test could have seen it). Full-slip cases are left out "
      "of jam -> defect, and a base without a majority of jamming-limited cases gets no verdict on it (not "
      "applicable). The methods are in docs/pipeline.md (\"Pooling cases\").");

  {
    std::size_t early = 0, events = 0;
    for (const CaseEntry& c : r.cases) {
      early += c.events_before_constant_speed;
      events += c.events;
    }
    h.p(std::to_string(early) + " of " + std::to_string(events) +
        " events started before the blade reached constant speed (lift or acceleration): they get no window on "
        "the layer and do not count in the jam rates." +
        (r.correlation_left_out.empty()
             ? std::string()
             : " " + std::to_string(r.correlation_left_out.size()) + " full-slip cases are left out of jam -> defect."));
  }
  h.h3("Jams and empty patches");
  h.figure(effect_figure(r).encode_png(),
           "Empty fraction inside each case's jam windows minus elsewhere (dots), and per base the mean over cases "
           "with its 95 % bootstrap interval (squares and bars); the p-values are the stratified permutation test's");
  if (r.correlation.overall) {
    const PooledContrast& c = *r.correlation.overall;
    const PooledContrast* o = r.correlation_other_window.overall ? &*r.correlation_other_window.overall : nullptr;
    h.p("Window " + std::string(jam_layer::to_string(r.correlation.mode)) + ": " + std::to_string(c.windows) +
        " windows in " + std::to_string(c.cases) + " cases, pooled p = " + p_text(c.p_value) + " (Fisher " +
        p_text(c.fisher_p) + ")" +
        (o ? "; with the " + std::string(jam_layer::to_string(r.correlation_other_window.mode)) + " window p = " +
                 p_text(o->p_value) + " (mean " + fixed_or_dash(100 * o->mean_effect, 1) + " points)"
           : std::string()) +
        ".");
  }
  if (r.correlation_width_averaged.overall) {
    const PooledContrast& c = *r.correlation_width_averaged.overall;
    h.p("The same windows on the width-averaged columns (the earlier test): mean " + fixed_or_dash(100 * c.mean_effect, 1) +
        " points, pooled p = " + p_text(c.p_value) + " over " + std::to_string(c.cases) + " cases. " +
        std::to_string(r.correlation_whole_width) + " of " + std::to_string(r.correlation_windows) +
        " 2D windows had no chain and span the whole width.");
  }
  h.figure(power_figure(r).encode_png(),
           "Detection rate at p < " + fixed_or_dash(r.params.alpha, 2) +
               " of strips planted in the real jam windows (a share of the particles' cover removed) against that "
               "share, at the given number of cases (solid) and others (dashed, dotted)");
  for (const PowerCurve& c : r.power.curves)
    h.p(c.group + ": smallest depth detected with power " + fixed_or_dash(r.power.target, 2) + " by " +
        std::to_string(c.cases_given) + " cases: " +
        (c.min_detectable_depth ? fixed_or_dash(100 * *c.min_detectable_depth, 0) + " % of the cover removed" : "not reached at 100 %") + ".");
  h.figure(lag_figure(r).encode_png(),
           "Pooled correlation of the force laid over the layer at x = U t - th with the empty fraction at x + lag, "
           "with the band of circularly shifted profiles");

  h.h3("Stability of the jammed chains");
  h.figure(stability_figure(r).encode_png(),
           "Size ratio of each event's primary chain against its duration, short and long jams");

  h.h3("How long jams last");
  h.figure(survival_figure(r).encode_png(),
           "ln S(t) of the jam durations at constant speed per base (dots), and the exponential fitted above the "
           "floor t0 (dashed): a straight line is an exponential, a curve bending up a heavier tail");
  {
    std::vector<std::vector<std::string>> survival_rows;
    const auto row = [&](const SurvivalGroup& g) {
      const auto& f = g.fit;
      survival_rows.push_back({g.name, std::to_string(g.cases), std::to_string(g.durations.size()), std::to_string(g.censored),
                      f ? std::to_string(f->n) : "-", f ? fixed_or_dash(f->rate, 0) : "-",
                      f ? fixed_or_dash(f->rate_lo, 0) + " .. " + fixed_or_dash(f->rate_hi, 0) : "-",
                      f ? fixed_or_dash(1e3 / f->rate, 2) : "-", f ? fixed_or_dash(f->weibull_shape, 2) : "-",
                      f ? p_number(f->heavier_tail_p) : "-"});
    };
    for (const SurvivalGroup& g : r.survival.by_base) row(g);
    row(r.survival.all);
    h.table({"group", "cases", "jams", "cut by the run's end", "above t0", "rate [1/s]", "95 % interval",
             "mean excess [ms]", "Weibull shape", "p (heavier tail)"},
            survival_rows, {false, true, true, true, true, true, false, true, true, true});
    h.p("Floor t0 = " + fixed_or_dash(r.survival.params.floor * 1e3, 2) +
        " ms, fixed in docs/pipeline.md (\"Jam survival\") before the paper-scale data. The rate is n / sum(t - t0) "
        "with its exact interval; the heavier-tail p is the one-sided likelihood-ratio test of a Weibull of shape "
        "below 1 against the exponential. " +
        (r.survival.heterogeneity_p
             ? "One rate for the " + std::to_string(r.survival.heterogeneity_cases) +
                   " cases with a fit: likelihood ratio " + fixed_or_dash(*r.survival.heterogeneity_lr, 2) +
                   ", p = " + p_number(*r.survival.heterogeneity_p) + " (chi-square)."
             : std::string("Fewer than 2 cases have a fit: no test of one rate for all.")) +
        " These are measurements beside the verdicts, not in Holm's family.");
  }

  h.h3("The layer and its jams against the gap");
  h.figure(gap_figure(r).encode_png(),
           "Per base against gap/D90: jams per mm of layer (exact 95 % Poisson interval), the probability that 1 mm "
           "of layer holds a patch at least as large as the D50 disc, the mean patch length and the mean Laguerre "
           "local packing (mean +- sd over the cases of each gap)");
  {
    std::vector<std::vector<std::string>> gap_rows;
    const auto mean_sd = [](const OverCases& o, double scale, int digits) {
      return o.mean ? fixed_or_dash(*o.mean * scale, digits) + (o.sd ? " +- " + fixed_or_dash(*o.sd * scale, digits) : "")
                    : std::string("-");
    };
    for (const GapRow& g : r.by_gap)
      gap_rows.push_back({g.base, fixed_or_dash(g.gap_over_d90, 2), std::to_string(g.cases), std::to_string(g.jams),
                      g.per_mm ? fixed_or_dash(*g.per_mm, 3) + " (" + fixed_or_dash(*g.per_mm_lo, 3) + " .. " +
                                     fixed_or_dash(*g.per_mm_hi, 3) + ")"
                               : "-",
                      mean_sd(g.empty, 100.0, 1), mean_sd(g.patch_probability_d50, 1.0, 2),
                      mean_sd(g.patch_mean_length, 1e6, 0), mean_sd(g.packing_mean, 1.0, 3), mean_sd(g.packing_cv, 1.0, 2),
                      mean_sd(g.sa, 1e6, 1), mean_sd(g.laguerre_mean, 1.0, 3)});
    h.table({"base", "gap / D90", "cases", "jams", "jams per mm (95 %)", "empty [%]", "P(patch >= D50 disc per mm)",
             "mean patch length [µm]", "packing mean", "packing CV", "Sa [µm]", "Laguerre packing"},
            gap_rows, {false, true, true, true, false, false, false, false, false, false, false, false});
  }

  h.h3("Which sizes jam");
  h.figure(sizes_figure(r).encode_png(), "Number share per size class in the heaps, the layers and the primary chains");
  std::vector<std::vector<std::string>> sizes;
  for (const ClassRow& c : r.large.rows)
    sizes.push_back({fixed_or_dash(c.diameter * 1e6, 1), std::to_string(c.heap), std::to_string(c.layer), std::to_string(c.chains),
                     fixed_or_dash(c.layer_ratio, 2), fixed_or_dash(c.chain_ratio, 2)});
  h.table({"diameter [µm]", "heap", "layer", "primary chains", "layer / heap share", "chains / heap share"}, sizes,
          {true, true, true, true, true, true});

  h.h3("Regime of each case");
  std::vector<std::vector<std::string>> reg;
  for (const CaseRegime& g : r.regimes)
    reg.push_back({g.name, g.base, fixed_or_dash(g.gap_over_d90, 2), g.regime, fixed_or_dash(100 * g.coverage, 1), fixed_or_dash(100 * g.front_share, 1),
                   std::to_string(g.jams_on_layer), fixed_or_dash(g.jam_rate * 1e-3, 2), g.reason});
  h.table({"case", "base", "gap / D90", "regime", "coverage [%]", "volume on first 2 mm [%]", "jams on layer",
           "jams per mm", "why"},
          reg, {false, false, true, false, true, true, true, true, false});

  if (r.correlation.overall) {
    h.h3("Per-case jam-layer contrasts");
    std::vector<std::vector<std::string>> per;
    for (const CaseContrast& k : r.correlation.overall->per_case)
      per.push_back({k.name, k.base, std::to_string(k.windows), fixed_or_dash(100 * k.empty_inside, 1), fixed_or_dash(100 * k.empty_outside, 1),
                     fixed_or_dash(100 * k.statistic, 1), p_text(k.p_value)});
    h.table({"case", "base", "windows", "empty inside [%]", "empty elsewhere [%]", "difference [points]", "p (this case)"},
            per, {false, false, true, true, true, true, true});
  }
  if (!r.notes.empty()) {
    h.h3("Notes");
    h.list(r.notes);
  }
}

namespace {

// The paper's Fig. 3 over the pooled cases, with the layers measured on photos.
void add_empty_vs_gap(formats::Html& h, const PooledResult& r, const std::vector<report::MeasuredLayer>& measured,
                      const fs::path& out) {
  bool in_d90 = true;
  std::vector<double> d90s;
  for (const CaseEntry& c : r.cases) {
    in_d90 = in_d90 && c.gap && c.d90 && *c.d90 > 0;
    d90s.push_back(c.d90.value_or(std::nan("")));
  }
  std::vector<report::StudyPoint> points;
  for (const CaseEntry& c : r.cases) {
    if (!c.gap) continue;
    report::StudyPoint p;
    p.base = c.base;
    p.name = c.name;
    const fs::path case_report = fs::path(c.folder).parent_path() / "report.html";
    std::error_code ec;
    if (fs::exists(case_report, ec)) p.href = (out.empty() ? case_report : fs::relative(case_report, out, ec)).generic_string();
    p.seed = c.seed ? static_cast<int>(*c.seed) : 0;
    p.gap_height = *c.gap;
    p.x = in_d90 ? *c.gap / *c.d90 : *c.gap * 1e6;
    p.empty = c.empty_fraction;
    p.empty_exact = std::nan("");
    p.phi = std::nan("");
    points.push_back(std::move(p));
  }
  std::vector<std::string> unplaced;
  const std::vector<report::MeasuredPoint> m = report::place_measured(measured, report::shared_heap_d90(d90s), in_d90, unplaced);
  h.h2("Empty area against the gap (paper Fig. 3)", "empty-vs-gap");
  for (const std::string& u : unplaced) h.p(u);
  h.p("Every pooled case (hover for its numbers, click for its report where it has one), the mean +- sd of each gap "
      "and base, the paper's Fig. 3 values" + std::string(m.empty() ? "" : " and the layers measured on photos") + ".");
  h.raw(formats::vega_page_figure("jamscope-pool", report::study_explorer_spec(points, m, in_d90)));
}

}  // namespace

std::string pooled_html(const PooledResult& r, const std::string& title,
                        const std::vector<report::MeasuredLayer>& measured, const fs::path& out) {
  formats::Html h(title);
  h.h1(title);
  std::string names;
  for (const CaseEntry& c : r.cases) names += (names.empty() ? "" : ", ") + c.name;
  h.p(std::to_string(r.cases.size()) + " cases: " + names + ".");
  add_empty_vs_gap(h, r, measured, out);
  add_pool_sections(h, r);
  return h.str();
}

PoolFiles write_pool_outputs(const fs::path& out, const PooledResult& r, const std::string& title,
                             const std::vector<report::MeasuredLayer>& measured) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    throw IoError(out.string() + ": cannot create the output folder" + (ec ? " (" + ec.message() + ")" : ""));
  // Everything is rendered before the first byte is written.
  const std::string html = pooled_html(r, title, measured, out);
  const std::string json_text = pooled_json(r).dump(2) + "\n";
  PoolFiles files{out / "pooled.json", out / "pooled.html"};
  schema::write_file_atomically(files.html, html);
  schema::write_file_atomically(files.json, json_text);
  return files;
}

}  // namespace jam::report
