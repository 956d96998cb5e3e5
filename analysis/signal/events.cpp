#include "analysis/signal/events.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/signal/baseline.hpp"
#include "analysis/signal/peaks.hpp"

namespace jam::signal {
namespace {

void check_input(const std::vector<double>& t, const std::vector<double>& force,
                 const JamEventParams& p) {
  if (t.size() != force.size()) throw std::invalid_argument("events: t and force sizes differ");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(force[i])) {
      throw std::invalid_argument("events: t and force must be finite");
    }
    if (i > 0 && !(t[i] > t[i - 1]))
      throw std::invalid_argument("events: t must be strictly increasing");
  }
  if (!(p.baseline_span > 0.0)) throw std::invalid_argument("events: baseline_span must be > 0");
  if (!(p.long_min_duration > 0.0))
    throw std::invalid_argument("events: long_min_duration must be > 0");
  if (p.merge_gap && !(*p.merge_gap >= 0.0))
    throw std::invalid_argument("events: merge_gap must be >= 0");
  if (p.noise && !(*p.noise > 0.0)) throw std::invalid_argument("events: noise must be > 0");
}

double median_interval(const std::vector<double>& t) {
  std::vector<double> d(t.size() - 1);
  for (std::size_t i = 0; i + 1 < t.size(); ++i) d[i] = t[i + 1] - t[i];
  return median(std::move(d));
}

std::size_t odd_window(double span, double dt) {
  const double samples = std::max(1.0, std::round(span / dt));
  auto w = static_cast<std::size_t>(samples);
  if (w % 2 == 0) ++w;
  return std::max<std::size_t>(w, 3);
}

double estimate_noise(const std::vector<double>& force, const std::vector<double>& baseline,
                      const std::vector<bool>& exclude, NoiseEstimate how) {
  double sigma = how == NoiseEstimate::residual_mad ? noise_sigma_residual(force, baseline, exclude)
                                                    : noise_sigma_differences(force);
  if (sigma > 0.0) return sigma;
  // A MAD of zero means more than half the samples sit exactly on the baseline
  // (noise-free or coarsely quantised data); the RMS residual still measures
  // the spread, and is zero only for a signal that is all baseline.
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < force.size(); ++i) {
    if (!exclude.empty() && exclude[i]) continue;
    const double r = force[i] - baseline[i];
    sum += r * r;
    ++count;
  }
  return count > 0 ? std::sqrt(sum / static_cast<double>(count)) : 0.0;
}

// Time where r crosses `level` between samples a and b (r[a] <= level < r[b]
// or the reverse).
double crossing(const std::vector<double>& t, const std::vector<double>& r, std::size_t a,
                std::size_t b, double level) {
  const double dr = r[b] - r[a];
  const double w = dr != 0.0 ? std::clamp((level - r[a]) / dr, 0.0, 1.0) : 0.0;
  return t[a] + w * (t[b] - t[a]);
}

struct Span {
  std::size_t i_start, i_end, i_peak;
  double t_start, t_end;
  double prominence;
  std::size_t peak_count;
};

Span span_of(const std::vector<double>& t, const std::vector<double>& r, const Peak& pk,
             double edge) {
  const std::size_t n = r.size();
  std::size_t s = pk.index, e = pk.index;
  while (s > 0 && r[s - 1] > edge) --s;
  while (e + 1 < n && r[e + 1] > edge) ++e;
  Span sp{s, e, pk.index, t[s], t[e], pk.prominence, 1};
  if (s > 0 && r[s] > edge) sp.t_start = crossing(t, r, s - 1, s, edge);
  if (e + 1 < n && r[e] > edge) sp.t_end = crossing(t, r, e, e + 1, edge);
  return sp;
}

// Trapezoid rule over [t_start, t_end] of the piecewise-linear residual.
double impulse_of(const std::vector<double>& t, const std::vector<double>& r, const Span& sp) {
  auto r_at = [&](double tq, std::size_t i) {  // tq lies in [t[i-1], t[i]] or equals t[i]
    if (tq >= t[i] || i == 0) return r[i];
    const double w = (tq - t[i - 1]) / (t[i] - t[i - 1]);
    return r[i - 1] + w * (r[i] - r[i - 1]);
  };
  double area = 0.0;
  double tp = sp.t_start;
  double rp = r_at(sp.t_start, sp.i_start);
  for (std::size_t i = sp.i_start; i <= sp.i_end; ++i) {
    area += 0.5 * (rp + r[i]) * (t[i] - tp);
    tp = t[i];
    rp = r[i];
  }
  if (sp.t_end > tp) {
    const double re = r_at(sp.t_end, sp.i_end + 1);
    area += 0.5 * (rp + re) * (sp.t_end - tp);
  }
  return area;
}

struct Pass {
  std::vector<double> baseline;
  double noise = 0.0, min_height = 0.0, min_prominence = 0.0, edge = 0.0;
  std::vector<JamEvent> events;
};

Pass detect(const std::vector<double>& t, const std::vector<double>& force, const JamEventParams& p,
            std::size_t window, double merge_gap, const std::vector<bool>& exclude) {
  Pass out;
  out.baseline = rolling_median(force, window, exclude);
  out.noise = p.noise ? *p.noise : estimate_noise(force, out.baseline, exclude, p.noise_estimate);
  out.min_height = p.min_height ? *p.min_height : p.height_sigmas * out.noise;
  out.min_prominence = p.min_prominence ? *p.min_prominence : p.prominence_sigmas * out.noise;
  out.edge = p.edge_threshold ? *p.edge_threshold : p.edge_sigmas * out.noise;

  std::vector<double> r(force.size());
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = force[i] - out.baseline[i];
  if (!(out.noise > 0.0)) return out;  // the signal is its baseline: nothing stands out

  PeakOptions opt;
  opt.height = Bound::at_least(out.min_height);
  opt.prominence = Bound::at_least(out.min_prominence);
  // Bases further away than the baseline window belong to other force levels.
  opt.wlen = static_cast<double>(window);
  const std::vector<Peak> peaks = find_peaks(r, opt);

  // Spans start in peak order (a later peak's span starts at or after an
  // earlier one's), so one sweep merges them.
  std::vector<Span> spans;
  for (const Peak& pk : peaks) {
    const Span sp = span_of(t, r, pk, out.edge);
    if (!spans.empty() && sp.t_start - spans.back().t_end < merge_gap) {
      Span& cur = spans.back();
      if (r[sp.i_peak] > r[cur.i_peak]) {
        cur.i_peak = sp.i_peak;
        cur.prominence = sp.prominence;
      }
      if (sp.i_end >= cur.i_end) {
        cur.i_end = sp.i_end;
        cur.t_end = sp.t_end;
      }
      ++cur.peak_count;
    } else {
      spans.push_back(sp);
    }
  }

  for (const Span& sp : spans) {
    JamEvent ev;
    ev.t_start = sp.t_start;
    ev.t_peak = t[sp.i_peak];
    ev.t_end = sp.t_end;
    ev.duration = sp.t_end - sp.t_start;
    ev.impulse = impulse_of(t, r, sp);
    ev.peak_force = force[sp.i_peak];
    ev.excess_force = r[sp.i_peak];
    ev.prominence = sp.prominence;
    ev.jam_class = ev.duration >= p.long_min_duration ? JamClass::long_jam : JamClass::short_jam;
    ev.i_start = sp.i_start;
    ev.i_peak = sp.i_peak;
    ev.i_end = sp.i_end;
    ev.peak_count = sp.peak_count;
    out.events.push_back(ev);
  }
  return out;
}

// Event spans widened by `pad` samples on each side: the rise and fall below
// the edge threshold still carry jam force.
std::vector<bool> event_mask(std::size_t n, const std::vector<JamEvent>& events, std::size_t pad) {
  std::vector<bool> mask(n, false);
  for (const JamEvent& ev : events) {
    const std::size_t a = ev.i_start > pad ? ev.i_start - pad : 0;
    const std::size_t b = std::min(n - 1, ev.i_end + pad);
    for (std::size_t i = a; i <= b; ++i) mask[i] = true;
  }
  return mask;
}

}  // namespace

std::string_view to_string(JamClass c) { return c == JamClass::long_jam ? "long" : "short"; }

std::size_t JamEvents::count(JamClass c) const {
  return static_cast<std::size_t>(std::count_if(
      events.begin(), events.end(), [c](const JamEvent& e) { return e.jam_class == c; }));
}

JamEvents find_jam_events(const std::vector<double>& t, const std::vector<double>& force,
                          const JamEventParams& params) {
  check_input(t, force, params);
  JamEvents out;
  out.settings.long_min_duration = params.long_min_duration;
  if (t.size() < 3) {  // no sample can be a peak
    out.baseline = force;
    return out;
  }
  const double dt = median_interval(t);
  const std::size_t window = odd_window(params.baseline_span, dt);
  const double merge_gap = params.merge_gap ? *params.merge_gap : std::max(1e-3, 3.0 * dt);

  Pass pass = detect(t, force, params, window, merge_gap, {});
  bool refined = false;
  if (params.refine_baseline && !pass.events.empty()) {
    const auto pad = static_cast<std::size_t>(std::ceil(merge_gap / dt));
    const std::vector<bool> mask = event_mask(t.size(), pass.events, pad);
    // A mask over every sample leaves nothing to estimate a baseline from.
    if (std::find(mask.begin(), mask.end(), false) != mask.end()) {
      pass = detect(t, force, params, window, merge_gap, mask);
      refined = true;
    }
  }

  out.events = std::move(pass.events);
  out.baseline = std::move(pass.baseline);
  out.settings.dt = dt;
  out.settings.baseline_window = window;
  out.settings.noise = pass.noise;
  out.settings.min_height = pass.min_height;
  out.settings.min_prominence = pass.min_prominence;
  out.settings.edge_threshold = pass.edge;
  out.settings.merge_gap = merge_gap;
  out.settings.baseline_refined = refined;
  return out;
}

}  // namespace jam::signal
