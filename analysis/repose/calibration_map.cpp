#include "analysis/repose/calibration_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "analysis/plot/figure.hpp"
#include "analysis/stats/statistics.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::repose {

namespace {

using json = nlohmann::json;
using schema::kNaN;

std::optional<double> number_of(const std::string& s) {
  std::size_t used = 0;
  try {
    const double v = std::stod(s, &used);
    if (used == s.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

// Whether every point's value of key k is a number.
bool numeric_key(const CalibrationMap& m, std::size_t k) {
  for (const auto& p : m.points)
    if (k >= p.values.size() || !number_of(p.values[k].second)) return false;
  return !m.points.empty();
}

json opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The iso-target crossings along one line of points (x ascending).
void crossings(const std::vector<const CalibrationPoint*>& line, const std::vector<double>& x, double target,
               bool pooled, std::size_t along, std::optional<double> level, std::vector<IsoTarget>& out) {
  const auto low = [&](const CalibrationPoint* p) { return pooled ? p->pooled_low : p->ci_low; };
  const auto high = [&](const CalibrationPoint* p) { return pooled ? p->pooled_high : p->ci_high; };
  // The mean and the interval, linearly interpolated on a fine grid between points.
  const int per = 200;
  std::vector<double> xs, mean, lo, hi;
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    for (int s = 0; s < per || (i + 2 == x.size() && s == per); ++s) {
      const double f = static_cast<double>(s) / per;
      xs.push_back(x[i] + f * (x[i + 1] - x[i]));
      mean.push_back(line[i]->angle_mean + f * (line[i + 1]->angle_mean - line[i]->angle_mean));
      lo.push_back(low(line[i]) + f * (low(line[i + 1]) - low(line[i])));
      hi.push_back(high(line[i]) + f * (high(line[i + 1]) - high(line[i])));
    }
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double a = line[i]->angle_mean - target, b = line[i + 1]->angle_mean - target;
    if (!(a * b <= 0.0) || a == b) continue;
    if (b == 0.0 && i + 2 < x.size()) continue;  // counted as the next segment's start
    IsoTarget t;
    t.along = along;
    t.level = level;
    t.line_min = x.front();
    t.line_max = x.back();
    t.value = x[i] + a / (a - b) * (x[i + 1] - x[i]);
    // Walk out from the crossing while the target stays inside the interval.
    std::size_t c = 0;
    while (c + 1 < xs.size() && xs[c + 1] <= t.value) ++c;
    const auto inside = [&](std::size_t j) { return lo[j] <= target && target <= hi[j]; };
    if (std::isfinite(lo[c]) && std::isfinite(hi[c])) {
      std::size_t l = c, h = c;
      while (l > 0 && inside(l - 1)) --l;
      while (h + 1 < xs.size() && inside(h + 1)) ++h;
      if (l > 0) t.low = xs[l];
      if (h + 1 < xs.size()) t.high = xs[h];
    }
    out.push_back(t);
  }
}

}  // namespace

bool kept_run(const CalibrationRun& r) {
  const bool emptied = r.particles <= 0 || static_cast<double>(r.retained_in_funnel) <= 0.05 * static_cast<double>(r.particles);
  return r.done && r.angle_deg && r.end == "at_rest" && emptied;
}

void summarise_calibration(CalibrationMap& m) {
  for (CalibrationPoint& p : m.points) {
    std::vector<double> a, d;
    p.clogged = 0;
    for (const CalibrationRun& r : p.runs) {
      if (r.done && r.angle_deg && !kept_run(r)) ++p.clogged;
      if (!kept_run(r)) continue;
      a.push_back(*r.angle_deg);
      if (r.bulk_density) d.push_back(*r.bulk_density);
    }
    if (p.clogged > 0)
      m.notes.push_back(p.name + ": " + std::to_string(p.clogged) + " of " + std::to_string(p.runs.size()) +
                        " runs left out: the funnel held more than 5 % of the fill (an arch) or the heap never came "
                        "to rest");
    p.n = a.size();
    p.angle_mean = a.empty() ? kNaN : stats::mean(a);
    p.angle_sd = stats::sample_sd(a);
    const double half = p.n >= 2 ? stats::student_t_975(p.n - 1) * p.angle_sd / std::sqrt(static_cast<double>(p.n)) : kNaN;
    p.ci_low = p.angle_mean - half;
    p.ci_high = p.angle_mean + half;
    p.density_mean = d.empty() ? kNaN : stats::mean(d);
    p.density_sd = stats::sample_sd(d);
    p.reproduces.reset();
    if (p.n >= 2) p.reproduces = p.ci_low <= m.target_angle && m.target_angle <= p.ci_high;
    p.within_one_sd = p.n >= 2 && std::abs(p.angle_mean - m.target_angle) <= p.angle_sd;
  }
  double sum_sq = 0.0;
  m.pooled_df = 0;
  for (const CalibrationPoint& p : m.points)
    if (p.n >= 2) {
      sum_sq += static_cast<double>(p.n - 1) * p.angle_sd * p.angle_sd;
      m.pooled_df += p.n - 1;
    }
  m.pooled_sd = m.pooled_df > 0 ? std::sqrt(sum_sq / static_cast<double>(m.pooled_df)) : kNaN;
  for (CalibrationPoint& p : m.points) {
    const double half = m.pooled_df > 0 && p.n > 0
                            ? stats::student_t_975(m.pooled_df) * m.pooled_sd / std::sqrt(static_cast<double>(p.n))
                            : kNaN;
    p.pooled_low = p.angle_mean - half;
    p.pooled_high = p.angle_mean + half;
    p.reproduces_pooled.reset();
    if (std::isfinite(half)) p.reproduces_pooled = p.pooled_low <= m.target_angle && m.target_angle <= p.pooled_high;
  }
  // Pooling helps only when it adds degrees of freedom beyond a single point's.
  std::size_t most = 0;
  for (const CalibrationPoint& p : m.points) most = std::max(most, p.n >= 2 ? p.n - 1 : 0);
  m.iso_bars_pooled = m.pooled_df > most;
  m.iso.clear();
  const bool first = m.keys.size() >= 1 && numeric_key(m, 0);
  if (!first) {
    m.notes.push_back("no iso-target curve: the first varied input is not numeric (a list of model choices)");
    return;
  }
  const bool two = m.keys.size() == 2 && numeric_key(m, 1);
  // Along input `along`, one line per level of the other input (one line for one input).
  const auto trace = [&](std::size_t along) {
    const std::size_t other = 1 - along;
    std::map<double, std::vector<std::pair<double, const CalibrationPoint*>>> lines;  // level -> (x, point)
    for (const CalibrationPoint& p : m.points) {
      if (p.n == 0) continue;
      const double level = two ? *number_of(p.values[other].second) : 0.0;
      lines[level].push_back({*number_of(p.values[along].second), &p});
    }
    for (auto& [level, pts] : lines) {
      std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      std::vector<double> x;
      std::vector<const CalibrationPoint*> line;
      for (const auto& [xv, p] : pts) {
        x.push_back(xv);
        line.push_back(p);
      }
      const std::size_t before = m.iso.size();
      crossings(line, x, m.target_angle, m.iso_bars_pooled, along, two ? std::optional<double>(level) : std::nullopt, m.iso);
      if (m.iso.size() == before)
        m.notes.push_back("the mean angle does not cross " + schema::fixed_or_dash(m.target_angle, 1) + " deg over " + m.keys[along] +
                          (two ? " at " + m.keys[other] + " = " + schema::general_or_dash(level, 4) : std::string()) +
                          " on this grid (from " + schema::fixed_or_dash(line.front()->angle_mean, 1) + " to " +
                          schema::fixed_or_dash(line.back()->angle_mean, 1) + " deg)");
    }
  };
  trace(0);
  if (two) trace(1);
}

json calibration_json(const CalibrationMap& m) {
  json j;
  j["format"] = "jamscope.calibration/1";
  j["target_angle_deg"] = m.target_angle;
  j["varied"] = m.keys;
  j["points"] = json::array();
  for (const CalibrationPoint& p : m.points) {
    json pj;
    pj["name"] = p.name;
    pj["values"] = json::object();
    for (const auto& [k, v] : p.values) pj["values"][k] = number_of(v) ? json(*number_of(v)) : json(v);
    pj["runs"] = p.runs.size();
    pj["n"] = p.n;
    pj["runs_left_out"] = p.clogged;
    pj["angle_deg"] = {{"mean", finite_or_null(p.angle_mean)},
                       {"sd", finite_or_null(p.angle_sd)},
                       {"ci95", {finite_or_null(p.ci_low), finite_or_null(p.ci_high)}},
                       {"ci95_pooled", {finite_or_null(p.pooled_low), finite_or_null(p.pooled_high)}}};
    pj["bulk_density"] = {{"mean", finite_or_null(p.density_mean)}, {"sd", finite_or_null(p.density_sd)}};
    pj["reproduces_target"] = p.reproduces ? json(*p.reproduces) : json(nullptr);
    pj["target_within_one_sd"] = p.within_one_sd;
    pj["reproduces_target_pooled"] = p.reproduces_pooled ? json(*p.reproduces_pooled) : json(nullptr);
    pj["seeds"] = json::array();
    for (const CalibrationRun& r : p.runs)
      pj["seeds"].push_back({{"seed", r.seed},
                             {"done", r.done},
                             {"angle_deg", opt(r.angle_deg)},
                             {"spread_deg", opt(r.spread_deg)},
                             {"bulk_density", opt(r.bulk_density)},
                             {"end", r.end},
                             {"retained_in_funnel", r.retained_in_funnel},
                             {"kept", kept_run(r)},
                             {"simulate_seconds", r.simulate_seconds},
                             {"particle_steps_per_second", r.particle_steps_per_second},
                             {"error", r.error}});
    j["points"].push_back(pj);
  }
  j["pooled_seed_sd"] = {{"sd_deg", finite_or_null(m.pooled_sd)}, {"df", m.pooled_df}};
  j["iso_target_interval"] = m.iso_bars_pooled ? "the 95 % interval from the pooled seed SD" : "each point's 95 % interval";
  j["iso_target"] = json::array();
  for (const IsoTarget& t : m.iso)
    j["iso_target"].push_back({{"along", m.keys.at(t.along)},
                               {"at", t.level && m.keys.size() == 2 ? json(m.keys[1 - t.along]) : json(nullptr)},
                               {"level", opt(t.level)},
                               {"value", t.value},
                               {"low", opt(t.low)},
                               {"high", opt(t.high)}});
  j["notes"] = m.notes;
  return j;
}

std::string calibration_runs_csv(const CalibrationMap& m) {
  std::string s;
  for (const auto& k : m.keys) s += k + ",";
  s += "seed,done,angle_deg,spread_deg,bulk_density,end,retained_in_funnel,simulate_seconds,particle_steps_per_second\n";
  const auto cell = [](const std::optional<double>& v) { return v ? schema::general_or_dash(*v, 6) : std::string(); };
  for (const CalibrationPoint& p : m.points)
    for (const CalibrationRun& r : p.runs) {
      for (const auto& [k, v] : p.values) s += v + ",";
      s += std::to_string(r.seed) + "," + (r.done ? "1" : "0") + "," + cell(r.angle_deg) + "," + cell(r.spread_deg) +
           "," + cell(r.bulk_density) + "," + r.end + "," + std::to_string(r.retained_in_funnel) + "," +
           schema::fixed_or_dash(r.simulate_seconds, 1) + "," + schema::general_or_dash(r.particle_steps_per_second, 4) + "\n";
    }
  return s;
}

std::vector<std::uint8_t> calibration_png(const CalibrationMap& m) {
  static const plot::Color colours[] = {plot::palette::blue,   plot::palette::vermillion, plot::palette::green,
                                        plot::palette::orange, plot::palette::purple,     plot::palette::sky_blue};
  const bool numeric = !m.keys.empty() && numeric_key(m, 0);
  const bool two = numeric && m.keys.size() == 2 && numeric_key(m, 1);
  plot::Figure fig(1200, two ? 1300 : 950);
  plot::Axes& angle = fig.add_axes(1.2);
  plot::Axes& density = fig.add_axes(0.8);
  // x of each point: its first input, or its place in the list.
  std::map<std::string, std::vector<std::size_t>> groups;  // level label -> points
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const auto& p = m.points[i];
    groups[two ? p.values[1].first + " = " + p.values[1].second : std::string()].push_back(i);
  }
  const auto x_of = [&](std::size_t i) {
    return numeric ? *number_of(m.points[i].values[0].second) : static_cast<double>(i + 1);
  };
  std::size_t g = 0;
  for (auto& [label, idx] : groups) {
    const plot::Color c = colours[g++ % std::size(colours)];
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return x_of(a) < x_of(b); });
    std::vector<double> x, a, d, sx, sa, sd;
    for (std::size_t i : idx) {
      const CalibrationPoint& p = m.points[i];
      if (p.n == 0) continue;
      x.push_back(x_of(i));
      a.push_back(p.angle_mean);
      d.push_back(p.density_mean);
      for (const auto& r : p.runs) {
        if (r.angle_deg) {
          sx.push_back(x_of(i));
          sa.push_back(*r.angle_deg);
        }
        if (r.bulk_density) sd.push_back(*r.bulk_density);
      }
      if (std::isfinite(p.angle_sd)) {
        const double ex[] = {x_of(i), x_of(i)}, ey[] = {p.angle_mean - p.angle_sd, p.angle_mean + p.angle_sd};
        angle.plot(ex, ey, {c, 2, plot::Dash::solid});
      }
      if (std::isfinite(p.density_sd)) {
        const double ex[] = {x_of(i), x_of(i)}, ey[] = {p.density_mean - p.density_sd, p.density_mean + p.density_sd};
        density.plot(ex, ey, {c, 2, plot::Dash::solid});
      }
    }
    bool any = false;
    for (std::size_t i : idx) any = any || m.points[i].n > 0;
    const std::string name = label.empty() ? "mean ± sd over seeds"
                                           : label + (any ? ": mean ± sd" : ": every run arched, no angle");
    if (numeric) angle.plot(x, a, {c, 1, plot::Dash::dashed});
    angle.scatter(x, a, {plot::MarkerShape::circle, c, 9, true}, name);
    angle.scatter(sx, sa, {plot::MarkerShape::circle, c, 6, false});
    if (numeric) density.plot(x, d, {c, 1, plot::Dash::dashed});
    density.scatter(x, d, {plot::MarkerShape::circle, c, 9, true});
  }
  angle.hline(m.target_angle, {plot::palette::black, 1, plot::Dash::dotted}, "target " + schema::fixed_or_dash(m.target_angle, 1) + " deg");
  angle.ylabel("angle of repose [deg]").legend(plot::Corner::best);
  angle.title("funnel test: angle of repose over " + (m.keys.empty() ? std::string("the points") : m.keys[0]) +
              " (open circles: single seeds)");
  density.ylabel("bulk density [kg/m3]");
  const std::string xl = numeric ? m.keys[0] : "point (see calibration.json)";
  density.xlabel(xl);
  // A margin around the grid, so that its first and last points are not cut at the frame.
  const auto padded = [&](std::size_t k, auto&& set) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const CalibrationPoint& p : m.points) {
      const double v = *number_of(p.values[k].second);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    const double pad = hi > lo ? 0.04 * (hi - lo) : 0.05 * std::max(std::abs(lo), 1e-12);
    set(lo - pad, hi + pad);
  };
  if (numeric) {
    padded(0, [&](double lo, double hi) { angle.xlim(lo, hi); });
    padded(0, [&](double lo, double hi) { density.xlim(lo, hi); });
  }
  if (!numeric) {
    const auto [lo, hi] = angle.y_range();
    for (std::size_t i = 0; i < m.points.size(); ++i)
      angle.text(static_cast<double>(i + 1) - 0.3, lo + 0.04 * (hi - lo), m.points[i].name);
    angle.xlim(0.5, static_cast<double>(m.points.size()) + 0.5);
    density.xlim(0.5, static_cast<double>(m.points.size()) + 0.5);
  }
  if (two) {
    // The plane of both inputs: x the second, y the first.
    plot::Axes& iso = fig.add_axes(0.9);
    std::vector<double> gx, gy, ax, ay;
    for (const CalibrationPoint& p : m.points) {
      const double px = *number_of(p.values[1].second), py = *number_of(p.values[0].second);
      if (p.n > 0) {
        gx.push_back(px);
        gy.push_back(py);
        iso.text(px, py, " " + schema::fixed_or_dash(p.angle_mean, 1), plot::palette::grey);
      } else if (p.clogged > 0) {
        ax.push_back(px);
        ay.push_back(py);
      }
    }
    iso.scatter(gx, gy, {plot::MarkerShape::circle, plot::palette::grey, 6, true}, "grid point: mean angle [deg]");
    if (!ax.empty()) iso.scatter(ax, ay, {plot::MarkerShape::cross, plot::palette::grey, 10, false}, "every run arched");
    std::vector<std::pair<double, double>> curve;
    for (const IsoTarget& t : m.iso) {
      if (!t.level) continue;
      const bool along_first = t.along == 0;
      const double px = along_first ? *t.level : t.value, py = along_first ? t.value : *t.level;
      curve.push_back({px, py});
      // An open end reaches the last point of its line: the target is inside there still.
      const double lo = t.low.value_or(t.line_min), hi = t.high.value_or(t.line_max);
      const double ex[] = {along_first ? px : lo, along_first ? px : hi};
      const double ey[] = {along_first ? lo : py, along_first ? hi : py};
      iso.plot(ex, ey, {plot::palette::black, 2, plot::Dash::solid});
    }
    std::sort(curve.begin(), curve.end());
    std::vector<double> cx, cy;
    for (const auto& [px, py] : curve) {
      cx.push_back(px);
      cy.push_back(py);
    }
    iso.plot(cx, cy, {plot::palette::black, 1, plot::Dash::dashed});
    iso.scatter(cx, cy, {plot::MarkerShape::square, plot::palette::black, 8, true},
                "mean = " + schema::fixed_or_dash(m.target_angle, 1) + " deg (bars: the target inside the 95 % interval" +
                    (m.iso_bars_pooled ? " of the pooled seed SD" : "") + "; to a line's last point: beyond it too)");
    padded(1, [&](double lo, double hi) { iso.xlim(lo, hi); });
    padded(0, [&](double lo, double hi) { iso.ylim(lo, hi); });
    iso.xlabel(m.keys[1]).ylabel(m.keys[0]).legend(plot::Corner::above);
    iso.title("iso-target curve: " + schema::fixed_or_dash(m.target_angle, 1) + " deg");
  }
  return fig.encode_png();
}

}  // namespace jam::repose
