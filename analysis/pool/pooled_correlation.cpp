#include "analysis/pool/pooled_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "analysis/stats/statistics.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::pool {

using namespace stats;

namespace {

using schema::kNaN;
constexpr std::size_t bootstrap_resamples = 9999;

std::optional<CaseNull> case_null(const PoolCase& c, const CorrelationParams& p, std::vector<std::string>& notes) {
  if (c.column_empty.empty() || c.events.empty()) return std::nullopt;
  const std::vector<jam_layer::JamWindow> windows = case_windows(c, p.mode, p.after_peak_window);
  const std::size_t n = c.column_empty.size();
  const double x0 = c.column_first_x - 0.5 * c.column_dx;
  const std::vector<jam_layer::ColumnSpan> spans = jam_layer::column_spans(n, x0, c.column_dx, windows);
  if (spans.empty()) {
    notes.push_back(c.name + ": no jam window lies on the layer: left out of the correlation");
    return std::nullopt;
  }
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + c.column_empty[i];
  const auto observed = jam_layer::inside_outside_means(prefix, spans);
  if (!observed) {
    notes.push_back(c.name + ": the jam windows cover the whole layer: left out of the correlation");
    return std::nullopt;
  }
  CaseNull out;
  CaseContrast& k = out.contrast;
  k.name = c.name;
  k.base = c.base;
  k.windows = spans.size();
  k.empty_inside = observed->first;
  k.empty_outside = observed->second;
  k.statistic = observed->first - observed->second;
  std::mt19937_64 rng = case_stream(p.seed, c.name + "|" + c.dir.string());
  std::vector<jam_layer::ColumnSpan> moved = spans;
  out.null.resize(p.permutations);
  for (std::size_t i = 0; i < p.permutations; ++i) {
    jam_layer::place_at_random(moved, n, rng);
    const auto io = jam_layer::inside_outside_means(prefix, moved);
    out.null[i] = io ? io->first - io->second : 0.0;
  }
  if (!finish_case_null(out, notes)) return std::nullopt;
  return out;
}

std::string width_averaged_method(const CorrelationParams& p) {
  return "stratified permutation test: per case the mean empty fraction of the layer's columns (averaged over the "
         "width) inside the jam windows (" +
         std::string(jam_layer::to_string(p.mode)) +
         ") minus outside, standardised by the mean and sd of its own null (the same windows placed at random in "
         "the same layer, " +
         std::to_string(p.permutations) +
         " placements), summed over the cases; one-sided p against the sum of one placement per case per "
         "permutation";
}

// ------------------------------------------------------------------ lag scan

// Removes the least-squares line through the finite values (in place). A
// layer that thins out along x and a load that builds up with the heap are
// trends, not marks: left in, they correlate at every lag and under every
// shift alike, and the scan would see them instead of the jams.
void detrend(std::vector<double>& v) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) continue;
    const double x = static_cast<double>(i);
    n += 1;
    sx += x;
    sy += v[i];
    sxx += x * x;
    sxy += x * v[i];
  }
  if (n < 2) return;
  const double d = n * sxx - sx * sx;
  const double slope = d > 0 ? (n * sxy - sx * sy) / d : 0.0, icept = (sy - slope * sx) / n;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (std::isfinite(v[i])) v[i] -= icept + slope * static_cast<double>(i);
}

struct LagSeries {
  std::string base;
  std::vector<double> force, empty;  // per bin; force NaN where no sample fell
};

std::optional<LagSeries> lag_series(const PoolCase& c, double bin, std::vector<std::string>& notes) {
  if (c.column_empty.empty() || c.time.empty() || c.events.empty()) return std::nullopt;
  if (!c.blade_thickness) {
    notes.push_back(c.name + ": no blade_thickness: left out of the lag scan");
    return std::nullopt;
  }
  const auto nb = static_cast<std::size_t>(std::floor((c.x_max - c.x_min) / bin));
  if (nb < 4) {
    notes.push_back(c.name + ": layer shorter than 4 lag bins: left out of the lag scan");
    return std::nullopt;
  }
  LagSeries s;
  s.base = c.base;
  std::vector<double> sum(nb, 0.0), cnt(nb, 0.0);
  for (std::size_t i = 0; i < c.column_empty.size(); ++i) {
    const double x = c.column_first_x + c.column_dx * static_cast<double>(i);
    const double b = std::floor((x - c.x_min) / bin);
    if (b < 0.0 || b >= static_cast<double>(nb)) continue;
    sum[static_cast<std::size_t>(b)] += c.column_empty[i];
    cnt[static_cast<std::size_t>(b)] += 1.0;
  }
  s.empty.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) s.empty[b] = cnt[b] > 0.0 ? sum[b] / cnt[b] : kNaN;
  std::fill(sum.begin(), sum.end(), 0.0);
  std::fill(cnt.begin(), cnt.end(), 0.0);
  std::size_t placed = 0;
  for (std::size_t i = 0; i < c.time.size(); ++i) {
    if (!std::isfinite(c.front_x[i])) continue;
    const double x = c.front_x[i] - *c.blade_thickness;  // x = U t - th
    const double b = std::floor((x - c.x_min) / bin);
    if (b < 0.0 || b >= static_cast<double>(nb)) continue;
    sum[static_cast<std::size_t>(b)] += c.force[i] - c.baseline[i];
    cnt[static_cast<std::size_t>(b)] += 1.0;
    ++placed;
  }
  if (placed == 0) {
    notes.push_back(c.name + ": no force sample with a known blade position over the layer: left out of the lag scan");
    return std::nullopt;
  }
  s.force.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) s.force[b] = cnt[b] > 0.0 ? sum[b] / cnt[b] : kNaN;
  detrend(s.force);
  detrend(s.empty);
  return s;
}

// Pooled r at each lag k (bins), the profiles shifted circularly by shift[c].
std::vector<double> pooled_r(const std::vector<const LagSeries*>& series, const std::vector<std::size_t>& shift,
                             long max_k) {
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(2 * max_k + 1));
  // Each profile rotated once, so the lag loop below indexes without a modulo.
  std::vector<std::vector<double>> rotated(series.size());
  for (std::size_t c = 0; c < series.size(); ++c) {
    const std::vector<double>& e = series[c]->empty;
    const std::size_t sh = e.empty() ? 0 : shift[c] % e.size();
    rotated[c].reserve(e.size());
    rotated[c].insert(rotated[c].end(), e.begin() + static_cast<long>(sh), e.end());
    rotated[c].insert(rotated[c].end(), e.begin(), e.begin() + static_cast<long>(sh));
  }
  for (long k = -max_k; k <= max_k; ++k) {
    double num = 0.0, weight = 0.0;
    for (std::size_t c = 0; c < series.size(); ++c) {
      const LagSeries& s = *series[c];
      const auto nb = static_cast<long>(s.empty.size());
      double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
      for (long i = std::max(0L, -k); i < std::min(nb, nb - k); ++i) {
        const double f = s.force[static_cast<std::size_t>(i)];
        const double e = rotated[c][static_cast<std::size_t>(i + k)];
        if (!std::isfinite(f) || !std::isfinite(e)) continue;
        n += 1;
        sx += f;
        sy += e;
        sxx += f * f;
        syy += e * e;
        sxy += f * e;
      }
      if (n < 3) continue;
      const double vx = sxx - sx * sx / n, vy = syy - sy * sy / n;
      if (!(vx > 0.0) || !(vy > 0.0)) continue;
      num += n * (sxy - sx * sy / n) / std::sqrt(vx * vy);
      weight += n;
    }
    out.push_back(weight > 0 ? num / weight : kNaN);
  }
  return out;
}

// A circular shift farther than the scanned lags from 0, so no null curve
// holds the observed one at any lag; on a layer too short for that, any shift.
std::size_t null_shift(std::size_t nb, long max_k, std::mt19937_64& rng) {
  const auto reach = static_cast<std::size_t>(max_k);
  return nb > 2 * reach + 2 ? reach + 1 + index_below(rng, nb - 2 * reach - 1) : 1 + index_below(rng, nb - 1);
}

// The index of the largest finite value; v.size() when there is none.
std::size_t argmax_finite(const std::vector<double>& v) {
  std::size_t best = v.size();
  for (std::size_t i = 0; i < v.size(); ++i)
    if (std::isfinite(v[i]) && (best == v.size() || v[i] > v[best])) best = i;
  return best;
}

std::optional<LagCurve> lag_curve(const std::vector<const LagSeries*>& series, long max_k, double bin,
                                  const LagParams& p) {
  if (series.empty()) return std::nullopt;
  LagCurve c;
  c.cases = series.size();
  const std::vector<std::size_t> none(series.size(), 0);
  c.r = pooled_r(series, none, max_k);
  for (long k = -max_k; k <= max_k; ++k) c.lag.push_back(static_cast<double>(k) * bin);
  const std::size_t best = argmax_finite(c.r);
  if (best == c.r.size()) return std::nullopt;
  c.lag_of_max = c.lag[best];
  c.r_max = c.r[best];

  std::mt19937_64 rng(p.seed);
  std::vector<std::vector<double>> null_at(c.r.size());
  std::vector<double> null_max;
  std::vector<std::size_t> shift(series.size());
  for (std::size_t k = 0; k < p.permutations; ++k) {
    for (std::size_t s = 0; s < series.size(); ++s) shift[s] = null_shift(series[s]->empty.size(), max_k, rng);
    const std::vector<double> r = pooled_r(series, shift, max_k);
    double m = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (!std::isfinite(r[i])) continue;
      null_at[i].push_back(r[i]);
      m = std::max(m, r[i]);
    }
    null_max.push_back(m);
  }
  for (const auto& v : null_at) {
    c.band_lo.push_back(quantile(v, 0.025));
    c.band_hi.push_back(quantile(v, 0.975));
  }
  c.p_max = permutation_p(null_max, c.r_max);
  return c;
}

}  // namespace

std::mt19937_64 case_stream(std::uint64_t seed, const std::string& name) {
  // FNV-1a of the name.
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char ch : name) h = (h ^ ch) * 1099511628211ull;
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(h), static_cast<std::uint32_t>(h >> 32)};
  return std::mt19937_64(seq);
}

bool finish_case_null(CaseNull& c, std::vector<std::string>& notes) {
  CaseContrast& k = c.contrast;
  k.p_value = permutation_p(c.null, k.statistic);
  k.null_mean = mean(c.null);
  double q = 0.0;
  for (double v : c.null) q += (v - k.null_mean) * (v - k.null_mean);
  k.null_sd = c.null.size() > 1 ? std::sqrt(q / static_cast<double>(c.null.size() - 1)) : 0.0;
  if (!(k.null_sd > 0.0)) {
    notes.push_back(k.name + ": the layer's empty fraction does not vary where the windows can go: left out of "
                             "the correlation");
    return false;
  }
  return true;
}

std::optional<PooledContrast> combine_case_nulls(const std::vector<const CaseNull*>& cases, std::uint64_t seed,
                                                 const std::string& method) {
  if (cases.empty()) return std::nullopt;
  PooledContrast r;
  r.method = method;
  r.cases = cases.size();
  const std::size_t permutations = cases.front()->null.size();
  std::vector<double> total(permutations, 0.0), effects, ps;
  for (const CaseNull* c : cases) {
    const CaseContrast& k = c->contrast;
    r.windows += k.windows;
    r.statistic += (k.statistic - k.null_mean) / k.null_sd;
    for (std::size_t i = 0; i < permutations; ++i) total[i] += (c->null.at(i) - k.null_mean) / k.null_sd;
    effects.push_back(k.statistic);
    ps.push_back(k.p_value);
    r.per_case.push_back(k);
  }
  r.p_value = permutation_p(total, r.statistic);
  std::vector<double> negated(total.size());
  std::transform(total.begin(), total.end(), negated.begin(), [](double v) { return -v; });
  r.p_opposite = permutation_p(negated, -r.statistic);
  r.fisher_p = fisher_combined_p(ps);
  r.mean_effect = mean(effects);
  r.interval = bootstrap_mean_interval(effects, 0.95, bootstrap_resamples, seed);
  return r;
}

std::vector<PlacedEvent> case_placed_events(const PoolCase& c, jam_layer::WindowMode mode,
                                            std::optional<double> after_peak_window) {
  std::vector<PlacedEvent> out;
  const std::optional<double> d90 = c.heap_d90 ? c.heap_d90 : c.d90;
  const double w = after_peak_window ? *after_peak_window : (d90 ? 2.0 * *d90 : (c.x_max - c.x_min) / 20.0);
  for (std::size_t i = 0; i < c.events.size(); ++i) {
    const PoolEvent& e = c.events[i];
    std::optional<jam_layer::JamWindow> footprint;
    if (e.footprint) footprint = jam_layer::JamWindow{e.footprint->first, e.footprint->second - e.footprint->first};
    const jam_layer::WindowPlacement p = jam_layer::place_window(mode, e.x_layer, footprint, c.blade_thickness, w, c.x_min,
                                                         c.x_max, e.before_constant_speed);
    if (p.window) out.push_back({i, *p.window});
  }
  return out;
}

std::vector<jam_layer::JamWindow> case_windows(const PoolCase& c, jam_layer::WindowMode mode,
                                           std::optional<double> after_peak_window) {
  std::vector<jam_layer::JamWindow> out;
  for (const PlacedEvent& e : case_placed_events(c, mode, after_peak_window)) out.push_back(e.window);
  return out;
}

JamLayerPool pool_jam_layer(const std::vector<const PoolCase*>& cases, const CorrelationParams& p,
                            std::vector<std::string>& notes) {
  JamLayerPool out;
  out.mode = p.mode;
  std::vector<CaseNull> nulls;
  for (const PoolCase* c : cases)
    if (auto n = case_null(*c, p, notes)) nulls.push_back(std::move(*n));
  std::vector<const CaseNull*> all;
  std::map<std::string, std::vector<const CaseNull*>> by_base;
  for (const CaseNull& n : nulls) {
    all.push_back(&n);
    by_base[n.contrast.base].push_back(&n);
  }
  const std::string method = width_averaged_method(p);
  out.overall = combine_case_nulls(all, p.seed, method);
  for (const auto& [base, list] : by_base)
    if (auto c = combine_case_nulls(list, p.seed, method)) out.by_base.emplace(base, std::move(*c));
  return out;
}

namespace {

// The bin, the lags scanned and each usable case's profiles, as lag_scan and
// its power use them; no series when the bin is not usable.
struct LagSetup {
  double bin = 0.0, max_lag = 0.0, blade_thickness = 0.0;
  long max_k = 0;
  std::vector<LagSeries> series;
};

LagSetup lag_setup(const std::vector<const PoolCase*>& cases, const LagParams& p, std::vector<std::string>& notes) {
  LagSetup out;
  out.max_lag = p.max_lag;
  if (p.bin) {
    out.bin = *p.bin;
  } else {
    std::vector<double> d50;
    for (const PoolCase* c : cases)
      if (c->heap_d50) d50.push_back(*c->heap_d50);
    // A quarter of the median particle: fine enough to place a mark within
    // 0.2 mm, coarse enough that a bin holds several force samples and columns.
    out.bin = d50.empty() ? 0.0 : median(d50) / 4.0;
    if (!(out.bin > 0.0)) {
      double len = 0.0;
      for (const PoolCase* c : cases) len = std::max(len, c->x_max - c->x_min);
      out.bin = len / 200.0;
    }
  }
  double longest = 0.0;
  for (const PoolCase* c : cases) longest = std::max(longest, c->x_max - c->x_min);
  // At most a million bins over the longest layer: a bin below that is a typo, not a choice.
  if (!(out.bin > 0.0) || !std::isfinite(out.bin) || !(longest > 0.0) || longest / out.bin > 1e6) {
    notes.push_back("lag scan: bin " + std::to_string(out.bin) + " m is not usable on layers of " +
                    std::to_string(longest) + " m: no lag scan");
    return out;
  }
  const double bins = std::floor(longest / out.bin);
  out.max_k = static_cast<long>(std::clamp(std::round(p.max_lag / out.bin), 1.0, std::max(1.0, bins - 1.0)));
  out.max_lag = static_cast<double>(out.max_k) * out.bin;
  std::vector<double> th;
  for (const PoolCase* c : cases)
    if (auto s = lag_series(*c, out.bin, notes)) {
      out.series.push_back(std::move(*s));
      th.push_back(*c->blade_thickness);
    }
  out.blade_thickness = th.empty() ? 0.0 : median(th);
  return out;
}

// Mean and sd over the finite values of v (sd 0 below 2).
std::pair<double, double> finite_mean_sd(const std::vector<double>& v) {
  double n = 0, s = 0, q = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      n += 1;
      s += x;
      q += x * x;
    }
  if (n < 2) return {0.0, 0.0};
  const double m = s / n;
  return {m, std::sqrt(std::max(0.0, (q - n * m * m) / (n - 1)))};
}

}  // namespace

std::pair<double, double> under_blade_lags(const std::vector<const PoolCase*>& cases) {
  std::vector<double> th, d90;
  for (const PoolCase* k : cases) {
    if (k->blade_thickness) th.push_back(*k->blade_thickness);
    if (k->d90) d90.push_back(*k->d90);
  }
  const double t = th.empty() ? 0.0 : median(th), d = d90.empty() ? 0.0 : median(d90);
  return {-d - 1e-12, t + d + 1e-12};
}

LagScan lag_scan(const std::vector<const PoolCase*>& cases, const LagParams& p, std::vector<std::string>& notes) {
  LagScan out;
  out.max_lag = p.max_lag;
  out.permutations = p.permutations;
  const LagSetup setup = lag_setup(cases, p, notes);
  out.bin = setup.bin;
  if (setup.max_k == 0) return out;
  out.max_lag = setup.max_lag;
  out.blade_thickness = setup.blade_thickness;
  std::vector<const LagSeries*> all;
  std::map<std::string, std::vector<const LagSeries*>> by_base;
  for (const LagSeries& s : setup.series) {
    all.push_back(&s);
    by_base[s.base].push_back(&s);
  }
  out.overall = lag_curve(all, setup.max_k, out.bin, p);
  for (const auto& [base, list] : by_base)
    if (auto c = lag_curve(list, setup.max_k, out.bin, p)) out.by_base.emplace(base, std::move(*c));
  return out;
}

std::string lag_power_method(const LagPowerParams& p) {
  return "planted on the study's own profiles: each case's emptiness profile shifted circularly at random (as the "
         "null does, so none of the real relation is left), standardised, and mixed with the standardised force "
         "profile placed at half the blade's thickness, e' = r f(x - th/2) + sqrt(1 - r^2) e; each planting through "
         "the same statistic (maximum over lags of the pooled r), its p against the maxima of " +
         std::to_string(p.shifts) + " circular shifts of each of the " + std::to_string(p.plantings) +
         " plantings at that r pooled into one null (one-sided, p < " + schema::p_number(p.alpha) +
         "), passing only with its maximum under the blade; power = share of plantings that pass; the effect given "
         "is the pooled r realised at the planted lag";
}

std::optional<StabilityPowerCurve> lag_scan_power(const std::vector<const PoolCase*>& cases, const LagParams& lp,
                                                  const LagPowerParams& p) {
  std::vector<std::string> ignored;  // lag_scan's notes say it already
  const LagSetup setup = lag_setup(cases, lp, ignored);
  if (setup.series.empty()) return std::nullopt;
  const auto [lo, hi] = under_blade_lags(cases);
  const long k0 = std::lround(0.5 * setup.blade_thickness / setup.bin);
  StabilityPowerCurve c;
  c.test = "lag_scan";
  c.effect_unit = "planted correlation of emptiness with force at half the blade's thickness";
  c.effects = p.rs;
  c.cases = setup.series.size();
  std::vector<LagSeries> planted = setup.series;
  std::vector<const LagSeries*> list;
  for (const LagSeries& s : planted) list.push_back(&s);
  for (const LagSeries& s : setup.series)
    for (double f : s.force) c.events += std::isfinite(f) ? 1 : 0;
  // Each case's emptiness standardised and its force centred once (NaN where
  // it cannot take part); a planting only shifts and mixes them.
  std::vector<std::vector<double>> empty_z, force_c;
  std::vector<double> force_sd;
  for (const LagSeries& from : setup.series) {
    const auto [em, es] = finite_mean_sd(from.empty);
    const auto [fm, fs] = finite_mean_sd(from.force);
    std::vector<double> ez(from.empty.size()), fz(from.force.size());
    for (std::size_t j = 0; j < ez.size(); ++j)
      ez[j] = !std::isfinite(from.empty[j]) ? kNaN : es > 0.0 ? (from.empty[j] - em) / es : 0.0;
    for (std::size_t j = 0; j < fz.size(); ++j)
      fz[j] = std::isfinite(from.force[j]) && fs > 0.0 ? from.force[j] - fm : kNaN;
    empty_z.push_back(std::move(ez));
    force_c.push_back(std::move(fz));
    force_sd.push_back(fs);
  }
  const long reach = setup.max_k;
  const std::vector<std::size_t> none(list.size(), 0);
  std::vector<std::size_t> shift(list.size());
  for (std::size_t g = 0; g < p.rs.size(); ++g) {
    const double r = p.rs[g];
    std::mt19937_64 rng(p.seed + 7919 * (g + 1));
    std::size_t hits = 0, realised_n = 0;
    double realised = 0.0;
    std::vector<std::pair<double, double>> observed;  // per planting: r_max and its lag
    std::vector<double> null_max;
    for (std::size_t draw = 0; draw < p.plantings; ++draw) {
      for (std::size_t s = 0; s < planted.size(); ++s) {
        const std::vector<double>& ez = empty_z[s];
        const std::vector<double>& fc = force_c[s];
        const double fs = force_sd[s];
        const std::size_t nb = ez.size();
        const std::size_t by = null_shift(nb, reach, rng);
        std::vector<double>& e = planted[s].empty;
        for (std::size_t j = 0; j < nb; ++j) {
          const double base = ez[(j + by) % nb];
          const long i = static_cast<long>(j) - k0;
          const double f = i >= 0 && i < static_cast<long>(nb) ? fc[static_cast<std::size_t>(i)] : kNaN;
          e[j] = !std::isfinite(base) ? kNaN : std::isfinite(f) ? r * f / fs + std::sqrt(1.0 - r * r) * base : base;
        }
      }
      const std::vector<double> r_obs = pooled_r(list, none, reach);
      const std::size_t best = argmax_finite(r_obs);
      if (best == r_obs.size()) continue;
      const double at = r_obs[static_cast<std::size_t>(std::clamp(k0, -reach, reach) + reach)];
      if (std::isfinite(at)) {
        realised += at;
        ++realised_n;
      }
      observed.push_back({r_obs[best], static_cast<double>(static_cast<long>(best) - reach) * setup.bin});
      for (std::size_t k = 0; k < p.shifts; ++k) {
        for (std::size_t s = 0; s < list.size(); ++s) shift[s] = null_shift(planted[s].empty.size(), reach, rng);
        const std::vector<double> r_null = pooled_r(list, shift, reach);
        const std::size_t m = argmax_finite(r_null);
        null_max.push_back(m == r_null.size() ? -std::numeric_limits<double>::infinity() : r_null[m]);
      }
    }
    for (const auto& [r_max, lag] : observed)
      if (permutation_p(null_max, r_max) < p.alpha && lag >= lo && lag <= hi) ++hits;
    c.detection.push_back(static_cast<double>(hits) / static_cast<double>(p.plantings));
    c.realised.push_back(realised_n > 0 ? realised / static_cast<double>(realised_n) : kNaN);
  }
  set_min_detectable(c, p.target);
  return c;
}

}  // namespace jam::pool
