#include "analysis/report/study_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <system_error>

#include "analysis/plot/figure.hpp"
#include "analysis/report/pool_report.hpp"
#include "analysis/formats/case_record.hpp"
#include "analysis/report/case_report.hpp"
#include "analysis/formats/html.hpp"
#include "analysis/report/paper_values.hpp"
#include "analysis/report/reference_study.hpp"
#include "analysis/report/case_explorer.hpp"
#include "analysis/report/study_explorer.hpp"
#include "analysis/formats/vega_bundle.hpp"
#include "sim/schema/io_message.hpp"
#include "sim/schema/number_text.hpp"
#include "sim/schema/atomic_file.hpp"

namespace jam::report {

using namespace formats;
using schema::fixed;
using schema::fixed_or_dash;

namespace fs = std::filesystem;
using nlohmann::json;
using namespace plot;

namespace {

using schema::kNaN;

struct Case {
  fs::path dir;
  CaseRecord record;
  std::optional<json> summary;  // analysed cases only
};

double layer_value(const Case& c, const char* key) {
  if (!c.summary) return kNaN;
  const json& l = (*c.summary)["layer"];
  return l.contains(key) && l[key].is_number() ? l[key].get<double>() : kNaN;
}

struct Stat {
  double mean = kNaN, sd = kNaN;
  std::size_t n = 0;
};

Stat stat(const std::vector<double>& v) {
  Stat s;
  std::vector<double> f;
  for (double x : v)
    if (std::isfinite(x)) f.push_back(x);
  s.n = f.size();
  if (f.empty()) return s;
  double m = 0.0;
  for (double x : f) m += x;
  m /= static_cast<double>(f.size());
  double q = 0.0;
  for (double x : f) q += (x - m) * (x - m);
  s.mean = m;
  s.sd = f.size() > 1 ? std::sqrt(q / static_cast<double>(f.size() - 1)) : kNaN;  // one seed: no spread known
  return s;
}

// One (gap, base) of the matrix, over its seeds.
struct Group {
  double gap = 0.0, d90 = 0.0;
  std::string base;
  std::vector<const Case*> cases;
};

std::vector<Group> groups_of(const std::vector<Case>& cases) {
  std::map<std::pair<std::string, long long>, Group> m;
  for (const Case& c : cases) {
    const auto key = std::make_pair(c.record.spec.base, std::llround(c.record.spec.gap_height * 1e9));
    Group& g = m[key];
    g.gap = c.record.spec.gap_height;
    g.d90 = c.record.d90;
    g.base = c.record.spec.base;
    g.cases.push_back(&c);
  }
  std::vector<Group> out;
  for (auto& [k, g] : m) out.push_back(g);
  return out;
}

Stat group_stat(const Group& g, const char* key, double scale) {
  std::vector<double> v;
  for (const Case* c : g.cases) v.push_back(layer_value(*c, key) * scale);
  return stat(v);
}

Color base_colour(const std::string& base) { return base == "rough" ? palette::vermillion : palette::blue; }

// x of a group: gap / D90 when the heap's D90 is known, else the gap in um.
double gap_x(const Group& g, bool in_d90) { return in_d90 ? g.gap / g.d90 : g.gap * 1e6; }

// Another study's (base, gap) means in a figure's units: x as gap_x, y, and the sd (NaN
// for one seed).
struct ReferencePoint {
  double x, y, sd;
};

std::vector<ReferencePoint> reference_points(const ReferenceStudy& r, const std::string& base, bool empty, bool in_d90) {
  std::vector<ReferencePoint> out;
  for (const ReferenceGroup& g : r.groups) {
    if (g.base != base || g.cases == 0 || (in_d90 && !g.gap_over_d90)) continue;
    const double y = empty ? 100.0 * g.empty_mean : g.phi_mean ? 1e6 * *g.phi_mean : kNaN;
    if (!std::isfinite(y)) continue;
    const double sd = empty && g.empty_sd ? 100.0 * *g.empty_sd : kNaN;
    out.push_back({in_d90 ? *g.gap_over_d90 : g.gap_height * 1e6, y, sd});
  }
  std::sort(out.begin(), out.end(), [](const ReferencePoint& a, const ReferencePoint& b) { return a.x < b.x; });
  return out;
}

// Mean +- sd against the gap for each base, with the paper's values, the layers measured on
// photos and another study (dashed, hollow markers) where given. `key`: a layer key of
// summary.json; a reference study gives empty_area_fraction and phi.
Figure versus_gap(const std::vector<Group>& groups, const char* key, double scale, const std::string& ylabel,
                  const std::string& title, bool with_paper, const std::vector<MeasuredPoint>& measured = {},
                  const std::optional<ReferenceStudy>& reference = std::nullopt) {
  const bool in_d90 = std::all_of(groups.begin(), groups.end(), [](const Group& g) { return g.d90 > 0.0; });
  Figure fig(1100, 560);
  fig.title(title);
  Axes& ax = fig.add_axes();
  for (const std::string base : {"rough", "smooth"}) {
    std::vector<double> x, y, ex, ey;
    for (const Group& g : groups) {
      if (g.base != base) continue;
      const Stat s = group_stat(g, key, scale);
      if (!std::isfinite(s.mean)) continue;
      x.push_back(gap_x(g, in_d90));
      y.push_back(s.mean);
      // The error bar as a vertical segment; NaN breaks the polyline between bars.
      ex.insert(ex.end(), {x.back(), x.back(), kNaN});
      ey.insert(ey.end(), {s.mean - s.sd, s.mean + s.sd, kNaN});
    }
    if (x.empty()) continue;
    const Color c = base_colour(base);
    ax.plot(x, y, {c, 2, Dash::solid},
            base + " base (" + (reference ? std::string("this study") : std::string("jamscope")) + ", mean +- sd over seeds)");
    ax.plot(ex, ey, {c, 2, Dash::solid});
    ax.scatter(x, y, {MarkerShape::circle, c, 9, true});
  }
  if (with_paper && in_d90) {
    std::vector<double> rx, ry, sx, sy, ux, uy;
    for (const PaperEmptyArea& p : paper_fig3()) {
      auto& x = p.base == "rough" ? rx : p.upper_bound ? ux : sx;
      auto& y = p.base == "rough" ? ry : p.upper_bound ? uy : sy;
      x.push_back(p.gap_over_d90);
      y.push_back(p.empty_percent);
    }
    ax.scatter(rx, ry, {MarkerShape::square, palette::vermillion, 11, false}, "paper, rough base");
    ax.scatter(sx, sy, {MarkerShape::square, palette::blue, 11, false}, "paper, smooth base");
    ax.scatter(ux, uy, {MarkerShape::triangle_down, palette::blue, 11, false}, "paper, smooth: below this");
  }
  if (reference)
    for (const std::string base : {"rough", "smooth"}) {
      const auto pts = reference_points(*reference, base, std::string(key) == "empty_area_fraction", in_d90);
      if (pts.empty()) continue;
      std::vector<double> x, y, ex, ey;
      for (const ReferencePoint& p : pts) {
        x.push_back(p.x);
        y.push_back(p.y);
        if (std::isfinite(p.sd)) {
          ex.insert(ex.end(), {p.x, p.x, kNaN});
          ey.insert(ey.end(), {p.y - p.sd, p.y + p.sd, kNaN});
        }
      }
      const Color c = base_colour(base);
      ax.plot(x, y, {c, 2, Dash::dashed}, reference->label + ", " + base + " base");
      if (!ex.empty()) ax.plot(ex, ey, {c, 1, Dash::solid});
      ax.scatter(x, y, {MarkerShape::circle, c, 9, false});
    }
  for (const std::string base : {"rough", "smooth"}) {
    std::vector<double> mx, my;
    for (const MeasuredPoint& m : measured)
      if (m.base == base) mx.push_back(m.x), my.push_back(m.empty * 100.0);
    if (!mx.empty()) ax.scatter(mx, my, {MarkerShape::triangle_up, base_colour(base), 11, true}, "measured (photo), " + base + " base");
  }
  // Room on both sides: the gaps' markers sit on the panel's edges otherwise, half cut.
  const auto [x_lo, x_hi] = ax.x_range();
  const double room = 0.05 * (x_hi > x_lo ? x_hi - x_lo : std::max(std::abs(x_lo), 1.0));
  ax.xlim(x_lo - room, x_hi + room);
  ax.xlabel(in_d90 ? "gap height / D90" : "gap height [µm]").ylabel(ylabel).legend(Corner::best);
  return fig;
}

// Number fraction per size class of the layer for each gap, against the heap.
Figure psd_figure(const std::vector<Group>& groups) {
  Figure fig(1100, 900);
  fig.title("Layer size distribution per gap against the heap (paper Fig. 4)");
  const std::vector<Color> cycle{palette::orange, palette::green, palette::purple, palette::sky_blue,
                                 palette::vermillion, palette::blue, palette::yellow, palette::grey};
  for (const std::string base : {"rough", "smooth"}) {
    Axes& ax = fig.add_axes();
    bool heap_done = false;
    std::size_t colour = 0;
    for (const Group& g : groups) {
      if (g.base != base) continue;
      // The first analysed case of the group (seeds share the heap's PSD).
      const Case* c = nullptr;
      for (const Case* k : g.cases)
        if (k->summary && (*k->summary)["layer"].contains("size_classes")) c = k;
      if (!c) continue;
      std::vector<double> d, heap, layer;
      for (const json& k : (*c->summary)["layer"]["size_classes"]) {
        d.push_back(k["diameter"].get<double>() * 1e6);
        heap.push_back(k["heap_fraction"].get<double>() * 100.0);
        layer.push_back(k["layer_fraction"].is_number() ? k["layer_fraction"].get<double>() * 100.0 : kNaN);
      }
      if (!heap_done) {
        ax.plot(d, heap, {palette::black, 2, Dash::dashed}, "heap");
        heap_done = true;
      }
      const Color col = cycle[colour++ % cycle.size()];
      ax.plot(d, layer, {col, 2, Dash::solid}, "layer, gap " + fixed(g.gap * 1e6, 0) + " µm" +
                                                   (g.d90 > 0 ? " (" + fixed(g.gap / g.d90, 2) + " D90)" : ""));
      ax.scatter(d, layer, {MarkerShape::circle, col, 6, true});
    }
    ax.title(base + " base").xlabel("particle diameter [µm]").ylabel("number fraction [%]").legend(Corner::upper_right);
  }
  return fig;
}

// A CSV cell: the round-trip text, empty for a missing value.
std::string csv_number(double v) { return std::isfinite(v) ? schema::number_text(v) : ""; }

// The keys the study report reads from a case's summary.json (const access to
// a missing key would be undefined).
bool summary_has_study_keys(const json& s) {
  if (!s.is_object() || !s.contains("layer") || !s["layer"].is_object()) return false;
  if (!s.contains("jamming") || !s["jamming"].is_object()) return false;
  const json& j = s["jamming"];
  if (!j.contains("events") || !j["events"].is_array() || !j.contains("short_count") || !j.contains("long_count"))
    return false;
  for (const json& e : j["events"])
    if (!e.is_object() || !e.contains("class") || !e.contains("t_start") || !e.contains("t_peak") ||
        !e.contains("t_end") || !e.contains("duration") ||
        !e.contains("peak_force") || !e.contains("x_layer") || !e.contains("clusters"))
      return false;
  if (!s.contains("correlation") || !s["correlation"].is_object()) return false;
  return s["correlation"].contains("p_value") && s["correlation"].contains("statistic");
}

// The measured layers at the figure's x, and a line in the page for each that cannot be.
std::vector<MeasuredPoint> place_measured(const std::vector<MeasuredLayer>& measured, const std::vector<Case>& cases,
                                          bool in_d90, Html& h) {
  std::vector<double> d90s;
  for (const Case& c : cases) d90s.push_back(c.record.d90);
  std::vector<std::string> unplaced;
  std::vector<MeasuredPoint> out = jam::report::place_measured(measured, shared_heap_d90(d90s), in_d90, unplaced);
  for (const std::string& u : unplaced) h.p(u);
  return out;
}

// The interactive Fig. 3, or a line saying why there is none.
void explore_study(Html& h, const fs::path& dir, const std::vector<Case>& cases, const std::vector<MeasuredPoint>& measured,
                   bool in_d90) {
  std::vector<StudyPoint> points;
  for (const Case& c : cases) {
    const double e = layer_value(c, "empty_area_fraction");
    if (!std::isfinite(e)) continue;
    StudyPoint p;
    p.base = c.record.spec.base;
    p.name = case_name(c.record.spec);
    p.href = (fs::relative(c.dir, dir) / "report.html").generic_string();
    p.seed = static_cast<int>(c.record.spec.seed);
    p.gap_height = c.record.spec.gap_height;
    p.x = in_d90 ? c.record.spec.gap_height / c.record.d90 : c.record.spec.gap_height * 1e6;
    p.empty = e;
    p.empty_exact = layer_value(c, "empty_area_fraction_exact");
    p.phi = layer_value(c, "phi");
    const double n = layer_value(c, "particle_count");
    p.particles = std::isfinite(n) ? std::lround(n) : -1;
    const json& j = (*c.summary)["jamming"];
    p.short_jams = j["short_count"].is_number() ? j["short_count"].get<long>() : -1;
    p.long_jams = j["long_count"].is_number() ? j["long_count"].get<long>() : -1;
    points.push_back(std::move(p));
  }
  h.p("Every analysed case (hover for its numbers, click for its report), the mean +- sd of each gap and base, the "
      "paper's Fig. 3 values" + std::string(measured.empty() ? "" : " and the layers measured on photos") + ".");
  h.raw(vega_page_figure("jamscope-study", study_explorer_spec(points, measured, in_d90)));
}

}  // namespace

StudyFiles write_study_report(const fs::path& dir, const std::vector<fs::path>& case_dirs, const std::string& title,
                              const std::vector<MeasuredLayer>& measured, const std::optional<ReferenceStudy>& reference) {
  // One unreadable case (a damaged case.json, a deleted analysis) is listed
  // with its reason; it does not cost the report of the others.
  std::vector<Case> cases;
  std::vector<std::string> unreadable;
  for (const fs::path& d : case_dirs) {
    try {
      const std::optional<CaseRecord> r = read_case_record(d);
      if (!r) continue;
      Case c{d, *r, std::nullopt};
      if (r->state == "done" || r->state == "analysed") {
        json sj = read_summary(d);
        if (!summary_has_study_keys(sj))
          throw IoError((d / "analysis" / "summary.json").string() +
                        ": lacks layer, jamming.events/short_count/long_count or correlation.p_value/statistic");
        c.summary = std::move(sj);
      }
      cases.push_back(std::move(c));
    } catch (const std::exception& e) {
      unreadable.push_back(e.what());
    }
  }
  std::sort(cases.begin(), cases.end(), [](const Case& a, const Case& b) {
    if (a.record.spec.base != b.record.spec.base) return a.record.spec.base < b.record.spec.base;
    if (a.record.spec.gap_height != b.record.spec.gap_height) return a.record.spec.gap_height < b.record.spec.gap_height;
    return a.record.spec.seed < b.record.spec.seed;
  });
  const std::vector<Group> groups = groups_of(cases);

  Html h(title);
  h.h1(title);
  std::size_t done = 0, failed = 0;
  for (const Case& c : cases) {
    done += c.summary ? 1u : 0u;
    failed += !c.summary && c.record.failed ? 1u : 0u;
  }
  h.p(std::to_string(cases.size()) + " cases: " + std::to_string(done) + " analysed, " + std::to_string(failed) +
      " failed, " + std::to_string(cases.size() - done - failed) + " not finished.");
  for (const std::string& u : unreadable) h.p("Left out, unreadable: " + u);

  // ---------------------------------------------------------------- headline
  h.h2("Headline: empty area against gap and base (paper Fig. 3)");
  auto paper = [](const Group& g) -> std::string {
    if (!(g.d90 > 0)) return "-";
    const double r = g.gap / g.d90;
    if (g.base == "rough") {
      if (std::abs(r - 1.5) < 0.05) return "60 %";
      if (std::abs(r - 3.0) < 0.05) return "16 %";
      return "between 60 % (1.5 D90) and 16 % (3.0 D90)";
    }
    if (r < 2.25) return "about 100 %";
    return "below 50 %";
  };
  std::vector<std::vector<std::string>> rows;
  json groups_json = json::array();
  for (const Group& g : groups) {
    const Stat e = group_stat(g, "empty_area_fraction", 100.0), ex = group_stat(g, "empty_area_fraction_exact", 100.0),
               phi = group_stat(g, "phi", 1e6), np = group_stat(g, "particle_count", 1.0);
    auto pm = [](const Stat& s, int dec) {
      if (!std::isfinite(s.mean)) return std::string("-");
      return fixed(s.mean, dec) + (s.n > 1 ? " +- " + fixed(s.sd, dec) : "");
    };
    rows.push_back({g.base, fixed(g.gap * 1e6, 0), g.d90 > 0 ? fixed(g.gap / g.d90, 2) : "-", std::to_string(e.n),
                    pm(np, 0), pm(e, 1), pm(ex, 1), paper(g), pm(phi, 1)});
    if (reference) {
      const ReferenceGroup* r =
          reference_group_at(*reference, g.base, g.gap, g.d90 > 0 ? std::optional<double>(g.gap / g.d90) : std::nullopt);
      rows.back().push_back(!r || r->cases == 0 ? "-"
                                                : fixed(100.0 * r->empty_mean, 1) +
                                                      (r->empty_sd ? " +- " + fixed(100.0 * *r->empty_sd, 1) : "") + " (" +
                                                      std::to_string(r->cases) + ")");
    }
    groups_json.push_back({{"base", g.base}, {"gap_height", g.gap}, {"gap_over_d90", g.d90 > 0 ? json(g.gap / g.d90) : json(nullptr)},
                           {"cases", e.n}, {"empty_area_fraction_mean", std::isfinite(e.mean) ? json(e.mean / 100.0) : json(nullptr)},
                           {"empty_area_fraction_sd", std::isfinite(e.sd) ? json(e.sd / 100.0) : json(nullptr)},
                           {"empty_area_fraction_exact_mean", std::isfinite(ex.mean) ? json(ex.mean / 100.0) : json(nullptr)},
                           {"phi_mean", std::isfinite(phi.mean) ? json(phi.mean * 1e-6) : json(nullptr)},
                           {"paper_empty_area", paper(g)}});
  }
  std::vector<std::string> head{"base", "gap [µm]", "gap / D90", "seeds analysed", "particles on layer", "empty [%] image",
                                 "empty [%] exact", "paper (Fig. 3)", "phi [µm]"};
  std::vector<bool> numeric{false, true, true, true, true, true, true, false, true};
  if (reference) {
    head.push_back("empty [%] " + reference->label + " (seeds)");
    numeric.push_back(true);
    h.p("Beside: " + reference->label + " (" + reference->source + "), each gap and base as its mean +- sd over seeds.");
  }
  h.table(head, rows, numeric);

  const bool in_d90 = std::all_of(groups.begin(), groups.end(), [](const Group& g) { return g.d90 > 0.0; });
  const std::vector<MeasuredPoint> measured_points = place_measured(measured, cases, in_d90, h);
  explore_study(h, dir, cases, measured_points, in_d90);
  h.figure(versus_gap(groups, "empty_area_fraction", 100.0, "empty area [%]",
                      "Empty area of the layer against the gap (paper Fig. 3)", true, measured_points, reference)
               .encode_png(),
           "Empty-area percentage against the gap height, rough and smooth base (mean +- sd over seeds), with the "
           "paper's values (paper Fig. 3)" + std::string(measured_points.empty() ? "" : " and the layers measured on photos") +
               (reference ? "; dashed: " + reference->label : std::string()));
  h.figure(psd_figure(groups).encode_png(), "Number fraction per size class in the layer for each gap, against the heap (paper Fig. 4)");
  h.figure(versus_gap(groups, "phi", 1e6, "phi = V_p / (L W) [µm]", "Particle volume per area of the layer (paper Fig. 5)",
                      false, {}, reference)
               .encode_png(),
           "phi = V_p/(L W) against the gap height (paper Fig. 5)");

  // ---------------------------------------------------------------- pooled
  // The paper's claims over every analysed case (jamscope pool), when at
  // least two can be pooled; OUT/pooled.json beside study.json.
  std::optional<pool::PooledResult> pooled;
  {
    std::vector<fs::path> analysed;
    for (const Case& c : cases)
      if (c.summary) analysed.push_back(c.dir / "analysis");
    // The pool of the cases must not cost the report of each one.
    try {
      const pool::PoolInputs in = pool::read_pool_inputs(analysed);
      if (in.cases.size() >= 2) {
        pooled = pool::pool_cases(in, pool::PoolParams{});
        report::add_pool_sections(h, *pooled);
      } else {
        h.p("Pooled claims: fewer than 2 analysed cases with a layer, nothing to pool yet.");
      }
    } catch (const std::exception& e) {
      h.p(std::string("Pooled claims: not computed: ") + e.what());
    }
  }

  // ---------------------------------------------------------------- per case
  h.h2("Cases");
  std::vector<std::vector<std::string>> case_rows;
  std::string csv = "case,state,preset,base,gap_height,gap_over_d90,seed,particle_count,empty_area_fraction,"
                    "empty_area_fraction_exact,patch_count,phi,d50,d90,d_max,heap_d90,short_count,long_count,"
                    "correlation_statistic,correlation_p_value,simulate_seconds,analyse_seconds\n";
  std::string events_csv = "case,event,class,t_start,t_peak,t_end,duration,peak_force,x_layer,chains,size_ratios\n";
  json cases_json = json::array();
  for (const Case& c : cases) {
    const std::string name = case_name(c.record.spec);
    const json* s = c.summary ? &*c.summary : nullptr;
    auto jam_count = [&](const char* k) -> std::string {
      return s && (*s)["jamming"][k].is_number() ? std::to_string((*s)["jamming"][k].get<long>()) : "";
    };
    const double p = s && (*s)["correlation"]["p_value"].is_number() ? (*s)["correlation"]["p_value"].get<double>() : kNaN;
    const double st = s && (*s)["correlation"]["statistic"].is_number() ? (*s)["correlation"]["statistic"].get<double>() : kNaN;
    case_rows.push_back({name, c.record.failed ? "failed after " + c.record.state : c.record.state, fixed_or_dash(layer_value(c, "empty_area_fraction") * 100.0, 1),
                         fixed_or_dash(layer_value(c, "phi") * 1e6, 1), jam_count("short_count"), jam_count("long_count"),
                         std::isfinite(p) ? fixed(p, 3) : "-", fixed(c.record.simulate_seconds, 0),
                         c.record.error ? *c.record.error : ""});
    csv += name + "," + (c.record.failed ? "failed" : c.record.state) + "," + c.record.spec.preset + "," + c.record.spec.base + "," +
           csv_number(c.record.spec.gap_height) + "," + (c.record.d90 > 0 ? csv_number(c.record.spec.gap_height / c.record.d90) : "") +
           "," + std::to_string(c.record.spec.seed) + "," + csv_number(layer_value(c, "particle_count")) + "," +
           csv_number(layer_value(c, "empty_area_fraction")) + "," + csv_number(layer_value(c, "empty_area_fraction_exact")) + "," +
           csv_number(layer_value(c, "patch_count")) + "," + csv_number(layer_value(c, "phi")) + "," + csv_number(layer_value(c, "d50")) + "," +
           csv_number(layer_value(c, "d90")) + "," + csv_number(layer_value(c, "d_max")) + "," + csv_number(layer_value(c, "heap_d90")) + "," +
           jam_count("short_count") + "," + jam_count("long_count") + "," + csv_number(st) + "," + csv_number(p) + "," +
           csv_number(c.record.simulate_seconds) + "," + csv_number(c.record.analyse_seconds) + "\n";
    json cj = to_json(c.record);
    cj["folder"] = fs::relative(c.dir, dir).string();
    if (s) {
      cj["layer"] = (*s)["layer"];
      cj["jamming"] = {{"short_count", (*s)["jamming"]["short_count"]}, {"long_count", (*s)["jamming"]["long_count"]}};
      cj["correlation"] = (*s)["correlation"];
      if ((*s)["jamming"]["events"].is_array()) {
        std::size_t i = 0;
        for (const json& e : (*s)["jamming"]["events"]) {
          std::string ratios;
          std::size_t chains = 0;
          if (e["clusters"].is_array()) {
            chains = e["clusters"].size();
            for (const json& k : e["clusters"]) ratios += (ratios.empty() ? "" : ";") + csv_number(k["size_ratio"].get<double>());
          }
          events_csv += name + "," + std::to_string(i++) + "," + e["class"].get<std::string>() + "," +
                        csv_number(e["t_start"].get<double>()) + "," + csv_number(e["t_peak"].get<double>()) + "," +
                        csv_number(e["t_end"].get<double>()) + "," + csv_number(e["duration"].get<double>()) + "," +
                        csv_number(e["peak_force"].get<double>()) + "," +
                        (e["x_layer"].is_number() ? csv_number(e["x_layer"].get<double>()) : "") + "," + std::to_string(chains) +
                        "," + ratios + "\n";
        }
      }
    }
    cases_json.push_back(std::move(cj));
  }
  h.table({"case", "state", "empty [%]", "phi [µm]", "short jams", "long jams", "jam-layer p", "simulation [s]", "error"},
          case_rows, {false, false, true, true, true, true, true, true, false});

  for (const Case& c : cases) {
    if (!c.summary) continue;
    const std::string name = case_name(c.record.spec);
    h.h3(name);
    h.raw("<p><a href=\"" + escape(fs::relative(c.dir / "report.html", dir).string()) + "\">case report</a></p>");
    const fs::path a = c.dir / "analysis";
    h.figure_file(a / "signal.png", name + ": force signal with classified jams (paper Fig. 6)");
    h.figure_file(a / "clusters.png", name + ": jammed clusters from the side (paper Fig. 7)");
    h.figure_file(a / "layer_strip.png", name + ": force over the layer (paper Fig. 8)");
  }

  h.h2("Events of every case");
  std::vector<std::vector<std::string>> ev_rows;
  for (const Case& c : cases) {
    if (!c.summary || !(*c.summary)["jamming"]["events"].is_array()) continue;
    for (const json& e : (*c.summary)["jamming"]["events"]) {
      std::string ratios;
      if (e["clusters"].is_array())
        for (const json& k : e["clusters"])
          if (ratios.size() < 30) ratios += (ratios.empty() ? "" : ", ") + fixed(k["size_ratio"].get<double>(), 2);
      ev_rows.push_back({case_name(c.record.spec), e["class"].get<std::string>(), fixed(e["t_peak"].get<double>(), 4),
                         fixed(e["duration"].get<double>() * 1e3, 2), fixed(e["peak_force"].get<double>() * 1e3, 1),
                         number_or_dash(e["x_layer"], 1e3, 2), ratios.empty() ? "-" : ratios});
    }
  }
  h.table({"case", "class", "t_peak [s]", "duration [ms]", "peak [mN]", "x_layer [mm]", "size ratios of the chains"},
          ev_rows, {false, false, true, true, true, true, false});

  StudyFiles files{dir / "report.html", dir / "study.json", dir / "study.csv", dir / "study_events.csv", {}};
  schema::write_file_atomically(files.csv, csv);
  schema::write_file_atomically(files.events_csv, events_csv);
  schema::write_file_atomically(files.json, json{{"schema", "jamscope.study/1"}, {"title", title}, {"groups", groups_json},
                                          {"cases", cases_json}, {"measured", measured_json(measured)},
                                                 {"reference", reference_json(reference)}}
                                            .dump(2) +
                                        "\n");
  if (pooled) {
    files.pooled_json = dir / "pooled.json";
    schema::write_file_atomically(files.pooled_json, pool::pooled_json(*pooled).dump(2) + "\n");
  } else {
    std::error_code ignored;  // an earlier run's pooled results no longer describe these cases
    fs::remove(dir / "pooled.json", ignored);
  }
  schema::write_file_atomically(files.html, h.str());
  return files;
}

}  // namespace jam::report
