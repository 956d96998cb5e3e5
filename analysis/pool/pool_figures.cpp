#include "analysis/pool/pool_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "sim/schema/number_text.hpp"

namespace jam::pool {

using schema::fixed_or_dash;
using schema::p_number;

using namespace plot;

namespace {

std::string p_short(double p) { return "p " + p_number(p); }

Color base_colour(const std::string& base) {
  if (base == "rough") return palette::vermillion;
  if (base == "smooth") return palette::blue;
  return palette::grey;
}

}  // namespace

Figure effect_figure(const PooledResult& r, int width) {
  const JamLayerPool& j = r.correlation;
  std::size_t rows = 0;
  for (const auto& [base, c] : j.by_base) rows += c.per_case.size() + 2;
  Figure fig(width, std::max(360, 170 + 22 * static_cast<int>(rows)));
  fig.title("Empty fraction inside the jam windows (" + std::string(jam_layer::to_string(j.mode)) +
            ") minus elsewhere, per case and pooled");
  Axes& ax = fig.add_axes();
  double lo = 0.0, hi = 0.0;
  for (const auto& [base, c] : j.by_base) {
    for (const CaseContrast& k : c.per_case) {
      lo = std::min(lo, 100.0 * k.statistic);
      hi = std::max(hi, 100.0 * k.statistic);
    }
    if (c.interval) {
      lo = std::min(lo, 100.0 * c.interval->first);
      hi = std::max(hi, 100.0 * c.interval->second);
    }
  }
  const double span = std::max(hi - lo, 1.0);
  // The labels get the left part of the panel, the data the right.
  const double x_left = lo - 0.8 * span, x_text = x_left + 0.01 * span;
  double y = 0.0;
  for (const auto& [base, c] : j.by_base) {
    const Color col = base_colour(base);
    std::vector<double> xs, ys;
    for (const CaseContrast& k : c.per_case) {
      y -= 1.0;
      xs.push_back(100.0 * k.statistic);
      ys.push_back(y);
      ax.text(x_text, y - 0.2, k.name + " (" + p_short(k.p_value) + ")", palette::grey);
    }
    ax.scatter(xs, ys, {MarkerShape::circle, col, 8, true}, base + " base, per case");
    y -= 1.3;
    const double m = 100.0 * c.mean_effect;
    if (c.interval) {
      const std::vector<double> bx{100.0 * c.interval->first, 100.0 * c.interval->second}, by{y, y};
      ax.plot(bx, by, {col, 3, Dash::solid});
    }
    const std::vector<double> mx{m}, my{y};
    ax.scatter(mx, my, {MarkerShape::square, col, 13, true}, base + " base, mean with 95 % interval");
    ax.text(x_text, y - 0.2, "pooled " + base + ": " + fixed_or_dash(m, 1) + " points, " + p_short(c.p_value) + ", " +
                                 std::to_string(c.cases) + " cases", col);
    y -= 0.7;
  }
  const std::vector<double> zx{0.0, 0.0}, zy{y - 0.5, 0.5};
  ax.plot(zx, zy, {palette::black, 1, Dash::dashed}, "no effect");
  ax.xlim(x_left, hi + 0.1 * span).ylim(y - 0.5, 0.5);
  ax.yticks(false).xlabel("empty inside the windows - elsewhere [percentage points]").legend(Corner::above, 3);
  if (!r.correlation.overall) ax.title("no case with jam windows on its layer");
  return fig;
}

Figure lag_figure(const PooledResult& r, int width) {
  Figure fig(width, 560);
  fig.title("Force laid over the layer (x = U t - th) against the empty fraction, pooled lag scan");
  Axes& ax = fig.add_axes();
  if (!r.lag.overall) {
    ax.title("no case with a signal, a blade path and a layer");
    return fig;
  }
  const LagCurve& c = *r.lag.overall;
  if (r.lag.blade_thickness > 0.0)
    ax.xspan(0.0, r.lag.blade_thickness * 1e3, {palette::yellow, 0.25, std::nullopt}, "under the blade's bottom face");
  std::vector<double> lag_mm;
  for (double l : c.lag) lag_mm.push_back(l * 1e3);
  ax.plot(lag_mm, c.band_lo, {palette::grey, 1, Dash::dashed}, "null 2.5-97.5 % (circular shifts)");
  ax.plot(lag_mm, c.band_hi, {palette::grey, 1, Dash::dashed});
  for (const auto& [base, b] : r.lag.by_base) {
    if (r.lag.by_base.size() < 2) break;
    std::vector<double> l;
    for (double v : b.lag) l.push_back(v * 1e3);
    ax.plot(l, b.r, {base_colour(base), 1, Dash::solid}, base + " base (" + std::to_string(b.cases) + " cases)");
  }
  ax.plot(lag_mm, c.r, {palette::black, 2, Dash::solid}, "all cases (" + std::to_string(c.cases) + ")");
  const std::vector<double> mx{c.lag_of_max * 1e3}, my{c.r_max};
  ax.scatter(mx, my, {MarkerShape::triangle_down, palette::black, 11, true},
             "maximum: " + fixed_or_dash(c.r_max, 3) + " at " + fixed_or_dash(c.lag_of_max * 1e3, 2) + " mm, " + p_short(c.p_max));
  ax.hline(0.0, {palette::light_grey, 1, Dash::solid});
  ax.xlabel("lag: empty fraction at x + lag [mm]").ylabel("pooled Pearson r").legend(Corner::above, 2);
  return fig;
}

Figure stability_figure(const PooledResult& r, int width) {
  const Stability& s = r.stability;
  Figure fig(width, 600);
  fig.title("Primary jammed chain: size ratio against the jam's duration (paper Fig. 7)");
  Axes& ax = fig.add_axes();
  std::vector<double> sx, sy, lx, ly;
  for (const StabilityPoint& p : s.points) {
    (p.jam_class == "long" ? lx : sx).push_back(p.size_ratio);
    (p.jam_class == "long" ? ly : sy).push_back(p.duration * 1e3);
  }
  ax.scatter(sx, sy, {MarkerShape::circle, palette::sky_blue, 8, true},
             "short jams (" + std::to_string(s.n_short) + ", median ratio " + fixed_or_dash(s.median_short, 2) + ")");
  ax.scatter(lx, ly, {MarkerShape::triangle_up, palette::vermillion, 10, true},
             "long jams (" + std::to_string(s.n_long) + ", median ratio " + fixed_or_dash(s.median_long, 2) + ")");
  ax.title("Spearman rho " + fixed_or_dash(s.rho, 3) + " (" + p_short(s.p_rho) + "), long vs short Mann-Whitney " +
           p_short(s.p_long_larger) + "; the paper: about 1.3 short, 2 long");
  ax.xlabel("size ratio d_max / d_min of the primary chain").ylabel("duration [ms]").legend(Corner::best);
  return fig;
}

Figure sizes_figure(const PooledResult& r, int width) {
  const LargeParticles& l = r.large;
  Figure fig(width, 560);
  fig.title("Size classes: heap, layer and primary jammed chains (paper Fig. 4)");
  Axes& ax = fig.add_axes();
  std::vector<double> d, heap, layer, chains;
  for (const ClassRow& c : l.rows) {
    d.push_back(c.diameter * 1e6);
    heap.push_back(100.0 * c.heap_share);
    layer.push_back(100.0 * c.layer_share);
    chains.push_back(100.0 * c.chain_share);
  }
  ax.plot(d, heap, {palette::black, 2, Dash::dashed}, "heap");
  ax.scatter(d, heap, {MarkerShape::circle, palette::black, 6, true});
  ax.plot(d, layer, {palette::green, 2, Dash::solid}, "layer");
  ax.scatter(d, layer, {MarkerShape::square, palette::green, 7, true});
  ax.plot(d, chains, {palette::vermillion, 2, Dash::solid},
          "primary jammed chains (" + std::to_string(l.chain_particles) + " particles)");
  ax.scatter(d, chains, {MarkerShape::triangle_up, palette::vermillion, 9, true});
  ax.title("sizes below the gap; chains larger than the heap (over cases): " + p_short(l.p_chains_larger) +
           "; depletion in the layer vs over-representation in chains: rho " + fixed_or_dash(l.rho, 2) + ", " +
           p_short(l.p_rho_negative));
  ax.xlabel("particle diameter [µm]").ylabel("number share [%]").legend(Corner::upper_left);
  return fig;
}

Figure power_figure(const PooledResult& r, int width) {
  Figure fig(width, 420);
  fig.title("Power of the 2D jam -> empty-patch test: planted strips in the real jam windows");
  Axes& ax = fig.add_axes();
  const Color colours[] = {palette::black, palette::vermillion, palette::blue, palette::grey};
  const MarkerShape shapes[] = {MarkerShape::circle, MarkerShape::square, MarkerShape::triangle_up, MarkerShape::cross};
  std::size_t k = 0;
  for (const PowerCurve& c : r.power.curves) {
    const Color col = colours[std::min<std::size_t>(k++, 3)];
    std::vector<double> x, y;
    for (std::size_t i = 0; i < c.grid_depths.size(); ++i) {
      x.push_back(100.0 * c.grid_depths[i]);
      y.push_back(c.grid_detection[i]);
    }
    ax.plot(x, y, {col, 2, Dash::solid}, c.group + ": " + std::to_string(c.cases_given) + " cases (given)");
    for (std::size_t n = 0; n < c.case_counts.size(); ++n) {
      if (c.case_counts[n] == c.cases_given) continue;
      std::vector<double> dx, dy;
      for (std::size_t d = 0; d < c.depths.size(); ++d) {
        dx.push_back(100.0 * c.depths[d]);
        dy.push_back(c.detection[d][n]);
      }
      // Fewer cases than given dashed, more dotted; a marker per number of cases.
      const bool fewer = c.case_counts[n] < c.cases_given;
      ax.plot(dx, dy, {col, 1, fewer ? Dash::dashed : Dash::dotted});
      ax.scatter(dx, dy, {shapes[n % 4], col, 8, !fewer}, c.group + ": " + std::to_string(c.case_counts[n]) + " cases");
    }
  }
  const std::vector<double> tx{0.0, 100.0}, ty{r.power.target, r.power.target};
  ax.plot(tx, ty, {palette::grey, 1, Dash::dashed}, "target power");
  ax.xlim(0.0, 100.0).ylim(0.0, 1.05);
  ax.xlabel("planted depth: share of the cover removed in the jam windows [%]").ylabel("detection rate");
  ax.legend(Corner::above, 3);
  if (r.power.curves.empty()) ax.title("no case with 2D jam windows: no power curve");
  return fig;
}

Figure survival_figure(const PooledResult& r, int width) {
  const SurvivalPool& sv = r.survival;
  Figure fig(width, 560);
  fig.title("How long jams last: ln S(t), the share of jams at constant speed lasting longer than t");
  Axes& ax = fig.add_axes();
  double t_max = 0.0;
  for (const SurvivalGroup& g : sv.by_base) {
    const Color col = base_colour(g.base);
    std::vector<double> t, ln_s;
    for (const stats::SurvivalPoint& q : g.survival) {
      if (!(q.surviving > 0.0)) continue;  // ln 0: the longest jam has no point
      t.push_back(q.t * 1e3);
      ln_s.push_back(std::log(q.surviving));
      t_max = std::max(t_max, q.t * 1e3);
    }
    ax.scatter(t, ln_s, {MarkerShape::circle, col, 6, true},
               g.base + " base: " + std::to_string(g.durations.size()) + " jams in " + std::to_string(g.cases) + " cases");
    if (!g.fit) continue;
    // Above the floor the exponential's survival is S(t0) exp(-rate (t - t0)).
    double s0 = 0.0;
    for (double d : g.durations) s0 += d >= g.fit->t0 ? 1.0 : 0.0;
    s0 /= static_cast<double>(g.durations.size());
    const double t1 = g.durations.back();
    const std::vector<double> fx{g.fit->t0 * 1e3, t1 * 1e3},
        fy{std::log(s0), std::log(s0) - g.fit->rate * (t1 - g.fit->t0)};
    ax.plot(fx, fy, {col, 2, Dash::dashed},
            "fit: rate " + fixed_or_dash(g.fit->rate, 0) + " /s (" + fixed_or_dash(g.fit->rate_lo, 0) + " .. " +
                fixed_or_dash(g.fit->rate_hi, 0) + "), Weibull k " + fixed_or_dash(g.fit->weibull_shape, 2) +
                ", heavier tail " + p_short(g.fit->heavier_tail_p));
  }
  ax.xlabel("t [ms]").ylabel("ln S(t)").legend(Corner::upper_right);
  if (t_max > 0.0) ax.xlim(0.0, 1.05 * t_max);
  ax.title("floor t0 = " + fixed_or_dash(sv.params.floor * 1e3, 2) + " ms" +
           (sv.heterogeneity_p ? "; one rate for all " + std::to_string(sv.heterogeneity_cases) +
                                     " cases with a fit: " + p_short(*sv.heterogeneity_p)
                               : std::string()) +
           (sv.by_base.empty() ? "; no jams" : std::string()));
  return fig;
}

Figure gap_figure(const PooledResult& r, int width) {
  Figure fig(width, 1000);
  fig.title("The layer and its jams against the gap, per base (mean ± sd over the cases of each gap)");
  struct Panel {
    const char* ylabel;
    double scale;
    const OverCases GapRow::*field;
  };
  Axes& jams = fig.add_axes();
  Axes* axes[4] = {&jams, &fig.add_axes(), &fig.add_axes(), &fig.add_axes()};
  const Panel panels[3] = {{"P(patch >= D50 disc in 1 mm)", 1.0, &GapRow::patch_probability_d50},
                           {"mean patch length [µm]", 1e6, &GapRow::patch_mean_length},
                           {"Laguerre local packing", 1.0, &GapRow::laguerre_mean}};
  std::map<std::string, std::vector<const GapRow*>> by_base;
  for (const GapRow& g : r.by_gap) by_base[g.base].push_back(&g);
  for (const auto& [base, rows] : by_base) {
    const Color col = base_colour(base);
    std::vector<double> x, f;
    for (const GapRow* g : rows) {
      if (!g->per_mm) continue;
      x.push_back(g->gap_over_d90);
      f.push_back(*g->per_mm);
      const std::vector<double> bx{g->gap_over_d90, g->gap_over_d90}, by{*g->per_mm_lo, *g->per_mm_hi};
      jams.plot(bx, by, {col, 2, Dash::solid});
    }
    jams.plot(x, f, {col, 1, Dash::dashed});
    jams.scatter(x, f, {MarkerShape::circle, col, 9, true}, base + " base");
    for (int k = 0; k < 3; ++k) {
      std::vector<double> px, py;
      for (const GapRow* g : rows) {
        const OverCases& o = g->*(panels[k].field);
        if (!o.mean) continue;
        px.push_back(g->gap_over_d90);
        py.push_back(*o.mean * panels[k].scale);
        if (o.sd) {
          const std::vector<double> bx{g->gap_over_d90, g->gap_over_d90},
              by{(*o.mean - *o.sd) * panels[k].scale, (*o.mean + *o.sd) * panels[k].scale};
          axes[k + 1]->plot(bx, by, {col, 2, Dash::solid});
        }
      }
      axes[k + 1]->plot(px, py, {col, 1, Dash::dashed});
      axes[k + 1]->scatter(px, py, {MarkerShape::circle, col, 9, true}, base + " base");
    }
  }
  jams.ylabel("jams per mm").title("jam frequency at constant speed, with its exact 95 % Poisson interval").legend(Corner::best);
  for (int k = 0; k < 3; ++k) axes[k + 1]->ylabel(panels[k].ylabel).legend(Corner::best);
  // Room beside the first and last gap, so their markers and bars show whole.
  double lo = 0.0, hi = 0.0;
  for (std::size_t k = 0; k < r.by_gap.size(); ++k) {
    lo = k == 0 ? r.by_gap[k].gap_over_d90 : std::min(lo, r.by_gap[k].gap_over_d90);
    hi = k == 0 ? r.by_gap[k].gap_over_d90 : std::max(hi, r.by_gap[k].gap_over_d90);
  }
  const double pad = 0.08 * std::max(hi - lo, 0.5);
  if (!r.by_gap.empty())
    for (Axes* a : axes) a->xlim(lo - pad, hi + pad);
  axes[3]->xlabel("gap / D90");
  return fig;
}

}  // namespace jam::pool
