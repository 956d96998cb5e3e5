#include "analysis/report/study_explorer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "analysis/report/case_report.hpp"
#include "analysis/report/paper_values.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::report {

using namespace formats;
using schema::fixed;
using schema::fixed_or_dash;

using nlohmann::json;

namespace {


std::string gap_text(double x, bool in_d90) { return in_d90 ? fixed(x, 2) + " D90" : fixed(x, 0) + " µm"; }

const char* spec_template = R"json({
  "$schema": "https://vega.github.io/schema/vega/v5.json",
  "width": 900, "height": 420, "autosize": "none",
  "padding": {"left": 64, "right": 210, "top": 10, "bottom": 130},
  "signals": [
    {"name": "hover", "value": null, "on": [
      {"events": "@case_points:mouseover, @group_means:mouseover, @paper_points:mouseover, @measured_points:mouseover", "update": "datum"},
      {"events": "@case_points:mouseout, @group_means:mouseout, @paper_points:mouseout, @measured_points:mouseout", "update": "null"}]},
    {"name": "info", "update": "hover ? hover.lines : hint"}
  ],
  "data": [{"name": "cases"}, {"name": "groups"}, {"name": "paper"}, {"name": "measured"}],
  "scales": [
    {"name": "x", "type": "linear", "range": "width", "zero": false, "nice": false},
    {"name": "y", "type": "linear", "domain": [0, 100], "range": "height", "nice": true},
    {"name": "base", "type": "ordinal", "domain": ["rough", "smooth"], "range": ["#D55E00", "#0072B2"]},
    {"name": "kind", "type": "ordinal",
     "domain": ["jamscope: a seed (click: its report)", "jamscope: mean +- sd over seeds", "paper (Fig. 3)",
                "paper: below this", "measured on a photo"],
     "range": ["circle", "circle", "square", "triangle-down", "diamond"]}
  ],
  "axes": [
    {"orient": "bottom", "scale": "x", "title": {"signal": "x_title"}},
    {"orient": "left", "scale": "y", "title": "empty area of the layer [%]", "grid": true, "gridOpacity": 0.25}
  ],
  "legends": [
    {"stroke": "base", "title": "base", "orient": "right", "symbolType": "stroke", "symbolStrokeWidth": 3},
    {"shape": "kind", "title": "points", "orient": "right",
     "encode": {"symbols": {"update": {"stroke": {"value": "#555555"}, "fill": {"value": "transparent"}, "strokeWidth": {"value": 1.5}}}}}
  ],
  "marks": [
    {"type": "rule", "name": "group_bars", "from": {"data": "groups"},
     "encode": {"update": {"x": {"scale": "x", "field": "x"}, "y": {"scale": "y", "field": "lo"}, "y2": {"scale": "y", "field": "hi"},
                           "stroke": {"scale": "base", "field": "base"}, "strokeWidth": {"value": 2}}}},
    {"type": "group", "from": {"facet": {"name": "by_base", "data": "groups", "groupby": "base"}},
     "marks": [{"type": "line", "name": "group_lines", "from": {"data": "by_base"},
                "encode": {"update": {"x": {"scale": "x", "field": "x"}, "y": {"scale": "y", "field": "mean"},
                                      "stroke": {"scale": "base", "field": "base"}, "strokeWidth": {"value": 2}}}}]},
    {"type": "symbol", "name": "group_means", "from": {"data": "groups"},
     "encode": {"update": {"x": {"scale": "x", "field": "x"}, "y": {"scale": "y", "field": "mean"}, "shape": {"value": "circle"},
                           "size": {"value": 110}, "fill": {"scale": "base", "field": "base"},
                           "stroke": {"signal": "hover === datum ? '#000000' : '#ffffff'"}}}},
    {"type": "symbol", "name": "case_points", "from": {"data": "cases"},
     "encode": {"update": {"x": {"scale": "x", "signal": "datum.x + datum.dx"}, "y": {"scale": "y", "field": "empty"},
                           "shape": {"value": "circle"}, "size": {"value": 45}, "fill": {"value": "#ffffff"},
                           "stroke": {"scale": "base", "field": "base"}, "strokeWidth": {"signal": "hover === datum ? 3 : 1.5"},
                           "href": {"field": "href"}, "cursor": {"value": "pointer"}}}},
    {"type": "symbol", "name": "paper_points", "from": {"data": "paper"},
     "encode": {"update": {"x": {"scale": "x", "field": "x"}, "y": {"scale": "y", "field": "y"},
                           "shape": {"signal": "datum.bound ? 'triangle-down' : 'square'"}, "size": {"value": 150},
                           "fill": {"value": "transparent"}, "stroke": {"scale": "base", "field": "base"},
                           "strokeWidth": {"signal": "hover === datum ? 3.5 : 2"}}}},
    {"type": "symbol", "name": "measured_points", "from": {"data": "measured"},
     "encode": {"update": {"x": {"scale": "x", "field": "x"}, "y": {"scale": "y", "field": "y"}, "shape": {"value": "diamond"},
                           "size": {"value": 130}, "fill": {"scale": "base", "field": "base"}, "fillOpacity": {"value": 0.55},
                           "stroke": {"value": "#000000"}, "strokeWidth": {"signal": "hover === datum ? 2.5 : 1"}}}},
    {"type": "text", "name": "info",
     "encode": {"update": {"x": {"value": 0}, "y": {"signal": "height + 46"}, "text": {"signal": "info"}, "baseline": {"value": "top"},
                           "fontSize": {"value": 13}, "lineHeight": {"value": 18}, "font": {"value": "ui-monospace, monospace"},
                           "fill": {"value": "#222222"}}}}
  ]
})json";

}  // namespace

json study_explorer_spec(const std::vector<StudyPoint>& cases, const std::vector<MeasuredPoint>& measured, bool in_d90) {
  double lo = 1e300, hi = -1e300;
  for (const StudyPoint& c : cases) lo = std::min(lo, c.x), hi = std::max(hi, c.x);
  for (const MeasuredPoint& m : measured) lo = std::min(lo, m.x), hi = std::max(hi, m.x);
  json paper = json::array();
  if (in_d90) {
    for (const PaperEmptyArea& p : paper_fig3()) {
      lo = std::min(lo, p.gap_over_d90), hi = std::max(hi, p.gap_over_d90);
      const std::string line = "paper (Xu, Ge & Nan), Fig. 3: " + p.base + " base at " + fixed(p.gap_over_d90, 1) + " D90: " +
                               (p.upper_bound ? "below " : "") + fixed(p.empty_percent, 0) + " % empty";
      paper.push_back({{"base", p.base}, {"x", p.gap_over_d90}, {"y", p.empty_percent}, {"bound", p.upper_bound},
                       {"lines", json::array({line})}});
    }
  }
  if (lo > hi) lo = 0.0, hi = 1.0;
  const double span = hi > lo ? hi - lo : std::max(std::abs(lo), 1.0);

  // Seeds of one (gap, base) side by side, a little apart, so none hides another.
  std::map<std::pair<std::string, long long>, std::vector<std::size_t>> members;
  for (std::size_t k = 0; k < cases.size(); ++k)
    members[{cases[k].base, std::llround(cases[k].x * 1e6)}].push_back(k);
  json points = json::array(), groups = json::array();
  std::vector<double> dx(cases.size(), 0.0);
  for (const auto& [key, idx] : members) {
    double sum = 0.0, sq = 0.0;
    for (std::size_t r = 0; r < idx.size(); ++r) {
      dx[idx[r]] = (static_cast<double>(r) - 0.5 * static_cast<double>(idx.size() - 1)) * 0.012 * span;
      sum += cases[idx[r]].empty * 100.0;
    }
    const double n = static_cast<double>(idx.size()), mean = sum / n;
    for (std::size_t k : idx) sq += (cases[k].empty * 100.0 - mean) * (cases[k].empty * 100.0 - mean);
    const double sd = idx.size() > 1 ? std::sqrt(sq / (n - 1.0)) : 0.0;
    const StudyPoint& c0 = cases[idx.front()];
    std::string line = c0.base + " base, gap " + gap_text(c0.x, in_d90) + ": " + fixed(mean, 1) + " % empty";
    line += idx.size() > 1 ? " +- " + fixed(sd, 1) + " (sd over " + std::to_string(idx.size()) + " seeds)" : " (one seed)";
    groups.push_back({{"base", c0.base}, {"x", c0.x}, {"mean", mean}, {"lo", mean - sd}, {"hi", mean + sd},
                      {"n", idx.size()}, {"lines", json::array({line})}});
  }
  std::sort(groups.begin(), groups.end(), [](const json& a, const json& b) { return a["x"].get<double>() < b["x"].get<double>(); });
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const StudyPoint& c = cases[k];
    std::string first = c.name + ": " + c.base + " base, gap " + gap_text(c.x, in_d90) + " (" +
                        fixed(c.gap_height * 1e6, 1) + " µm), seed " + std::to_string(c.seed);
    std::string second = "empty " + fixed(c.empty * 100.0, 1) + " %";
    if (std::isfinite(c.empty_exact)) second += " (exact " + fixed(c.empty_exact * 100.0, 2) + " %)";
    if (c.particles >= 0) second += ", " + std::to_string(c.particles) + " particles on the layer";
    if (std::isfinite(c.phi)) second += ", phi " + fixed(c.phi * 1e6, 1) + " µm";
    std::string third = c.short_jams >= 0 ? "jams: " + std::to_string(c.short_jams) + " short, " +
                                                std::to_string(c.long_jams) + " long; click for the case report"
                                          : "click for the case report";
    points.push_back({{"base", c.base}, {"x", c.x}, {"dx", dx[k]}, {"empty", c.empty * 100.0}, {"href", c.href},
                      {"lines", json::array({first, second, third})}});
  }
  json meas = json::array();
  for (const MeasuredPoint& m : measured)
    meas.push_back({{"base", m.base}, {"x", m.x}, {"y", m.empty * 100.0},
                    {"lines", json::array({"measured on a photo: " + m.base + " base, gap " + gap_text(m.x, in_d90) + ": " +
                                               fixed(m.empty * 100.0, 1) + " % empty",
                                           "source: " + m.source})}});

  json spec = json::parse(spec_template);
  spec["signals"].push_back({{"name", "x_title"}, {"value", in_d90 ? "gap height / D90" : "gap height [µm]"}});
  spec["signals"].push_back({{"name", "hint"}, {"value", json::array({"Hover a point for its numbers; click a seed's point for its case report."})}});
  for (json& d : spec["data"]) {
    const std::string n = d["name"];
    d["values"] = n == "cases" ? points : n == "groups" ? groups : n == "paper" ? paper : meas;
  }
  for (json& sc : spec["scales"]) {
    if (sc["name"] == "x") sc["domain"] = {lo - 0.06 * span, hi + 0.06 * span};
    // The legend names only the kinds of point drawn.
    if (sc["name"] != "kind") continue;
    for (const std::size_t k : {std::size_t{4}, std::size_t{3}, std::size_t{2}}) {
      if ((k == 4 && measured.empty()) || (k < 4 && paper.empty())) {
        sc["domain"].erase(k);
        sc["range"].erase(k);
      }
    }
  }
  return spec;
}

}  // namespace jam::report
