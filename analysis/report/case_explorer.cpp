#include "analysis/report/case_explorer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "analysis/report/case_report.hpp"
#include "analysis/formats/html.hpp"
#include "analysis/formats/numeric_csv.hpp"
#include "analysis/formats/vega_bundle.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::report {

using namespace formats;
using schema::fixed;
using schema::fixed_or_dash;

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::optional<double> number(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return std::nullopt;
  const double v = j[key].get<double>();
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

// summary.json is read back, possibly hand-edited or from another version: a key of
// another type reads as absent, never as an exception of the JSON library.
std::string text(const json& j, const char* key, const std::string& fallback) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : fallback;
}
bool flag(const json& j, const char* key) { return j.is_object() && j.contains(key) && j[key].is_boolean() && j[key].get<bool>(); }

std::string g3(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}
json or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The figure's geometry [px]: the signal plot, the lines under it, the layer strip.
constexpr int plot_width = 960, signal_height = 300, info_gap = 48, info_height = 100;
constexpr int max_image_width = 2 * plot_width;  // twice the plot: sharp on high-density screens

// The layer render, shrunk to what the figure can show, as a data URI: a JPEG (quality 90),
// a quarter of the PNG's bytes for grey spheres, with no artefact visible at this size.
std::string layer_image_uri(const fs::path& png) {
  const cv::Mat img = cv::imread(png.string(), cv::IMREAD_GRAYSCALE);
  if (img.empty()) throw IoError(png.string() + ": not a readable image (the layer render of analyse)");
  cv::Mat shown = img;
  if (img.cols > max_image_width) {
    const double s = static_cast<double>(max_image_width) / img.cols;
    cv::resize(img, shown, cv::Size(max_image_width, std::max(1, static_cast<int>(std::lround(img.rows * s)))), 0, 0,
               cv::INTER_AREA);
  }
  std::vector<std::uint8_t> bytes;
  cv::imencode(".jpg", shown, bytes, {cv::IMWRITE_JPEG_QUALITY, 90});
  return "data:image/jpeg;base64," + base64(bytes);
}

// The spec's fixed part: scales, signals, marks. The data and domains are set in
// case_explorer_spec. The names of the marks are what the browser test counts.
const char* spec_template = R"json({
  "$schema": "https://vega.github.io/schema/vega/v5.json",
  "autosize": "none",
  "padding": {"left": 72, "right": 16, "top": 8, "bottom": 44},
  "signals": [
    {"name": "down", "value": null, "on": [
      {"events": "window:mouseup", "update": "null"},
      {"events": "@plot:mousedown, @jam_windows:mousedown, @force_line:mousedown, @baseline_line:mousedown, @jam_peaks:mousedown", "update": "x()"}]},
    {"name": "tstart", "value": null, "on": [
      {"events": "@plot:mousedown, @jam_windows:mousedown, @force_line:mousedown, @baseline_line:mousedown, @jam_peaks:mousedown", "update": "slice(tdom)"}]},
    {"name": "drag", "value": 0, "on": [
      {"events": [{"source": "window", "type": "mousemove", "consume": true,
                   "between": [{"type": "mousedown"}, {"source": "window", "type": "mouseup"}]}],
       "update": "down == null ? 0 : down - x()"}]},
    {"name": "anchor", "value": 0, "on": [
      {"events": "@plot:wheel, @jam_windows:wheel, @force_line:wheel, @baseline_line:wheel, @jam_peaks:wheel", "update": "invert('t', x())"}]},
    {"name": "zoom", "value": 1, "on": [
      {"events": "@plot:wheel!, @jam_windows:wheel!, @force_line:wheel!, @baseline_line:wheel!, @jam_peaks:wheel!", "force": true,
       "update": "pow(1.001, event.deltaY * pow(16, event.deltaMode))"}]},
    {"name": "tdom", "update": "slice(tfull)", "on": [
      {"events": {"signal": "drag"}, "update": "tstart == null || down == null ? tdom : [tstart[0] + span(tstart) * drag / width, tstart[1] + span(tstart) * drag / width]"},
      {"events": {"signal": "zoom"}, "update": "[anchor + (tdom[0] - anchor) * zoom, anchor + (tdom[1] - anchor) * zoom]"},
      {"events": "dblclick", "update": "slice(tfull)"}]},
    {"name": "tcur", "value": null, "on": [
      {"events": "@plot:mousemove, @jam_windows:mousemove, @force_line:mousemove, @baseline_line:mousemove, @jam_peaks:mousemove", "update": "invert('t', x())"}]},
    {"name": "hover", "value": null, "on": [
      {"events": "@jam_windows:mouseover, @jam_peaks:mouseover, @layer_marks:mouseover", "update": "datum"},
      {"events": "@jam_windows:mouseout, @jam_peaks:mouseout, @layer_marks:mouseout", "update": "null"}]},
    {"name": "sel", "value": null, "on": [
      {"events": "@jam_windows:click, @jam_peaks:click, @layer_marks:click", "update": "datum"}]},
    {"name": "shown", "update": "hover ? hover : sel"},
    {"name": "info", "update": "shown ? shown.lines : hint"}
  ],
  "data": [
    {"name": "signal"},
    {"name": "events"},
    {"name": "footprints", "source": "events", "transform": [{"type": "filter", "expr": "datum.fp_start != null"}]},
    {"name": "x_layers", "source": "events", "transform": [{"type": "filter", "expr": "datum.x_layer != null"}]},
    {"name": "cursor", "source": "signal", "transform": [
      {"type": "filter", "expr": "tcur != null && datum.time <= tcur"},
      {"type": "aggregate", "ops": ["argmax"], "fields": ["time"], "as": ["at"]},
      {"type": "filter", "expr": "datum.at != null && datum.at.rear_x != null"}]}
  ],
  "scales": [
    {"name": "t", "type": "linear", "domain": {"signal": "tdom"}, "range": [0, {"signal": "width"}], "zero": false, "nice": false},
    {"name": "f", "type": "linear", "range": [{"signal": "H1"}, 0], "zero": false, "nice": true},
    {"name": "xs", "type": "linear", "range": [0, {"signal": "width"}], "zero": false, "nice": false},
    {"name": "ys", "type": "linear", "range": [0, {"signal": "LH"}], "zero": false, "nice": false},
    {"name": "cls", "type": "ordinal", "domain": ["short", "long"], "range": ["#E69F00", "#CC79A7"]}
  ],
  "marks": [
    {"type": "group", "name": "plot_frame",
     "encode": {"enter": {"x": {"value": 0}, "y": {"value": 0}, "width": {"signal": "width"}, "height": {"signal": "H1"}}},
     "axes": [
       {"orient": "bottom", "scale": "t", "title": "time [s]", "grid": false, "labelFlush": true},
       {"orient": "left", "scale": "f", "grid": true, "gridOpacity": 0.25, "title": {"signal": "force_title"},
        "encode": {"labels": {"update": {"text": {"signal": "format(datum.value * 1e3, '~g')"}}}}}],
     "marks": [
       {"type": "group", "name": "plot", "clip": true,
        "encode": {"enter": {"x": {"value": 0}, "y": {"value": 0}, "width": {"signal": "width"}, "height": {"signal": "H1"},
                             "fill": {"value": "#ffffff"}, "stroke": {"value": "#bbbbbb"}}},
        "marks": [
          {"type": "rect", "name": "jam_windows", "from": {"data": "events"},
           "encode": {"update": {"x": {"scale": "t", "field": "t_start"}, "x2": {"scale": "t", "field": "t_end"},
                                 "y": {"value": 0}, "y2": {"signal": "H1"}, "fill": {"scale": "cls", "field": "class"},
                                 "fillOpacity": {"signal": "sel && datum.index == sel.index ? 0.45 : 0.18"}, "cursor": {"value": "pointer"}}}},
          {"type": "line", "name": "baseline_line", "from": {"data": "signal"},
           "encode": {"update": {"x": {"scale": "t", "field": "time"}, "y": {"scale": "f", "field": "baseline"},
                                 "defined": {"signal": "datum.baseline != null"},
                                 "stroke": {"value": "#0072B2"}, "strokeWidth": {"value": 1}, "strokeDash": {"value": [5, 3]}}}},
          {"type": "line", "name": "force_line", "from": {"data": "signal"},
           "encode": {"update": {"x": {"scale": "t", "field": "time"}, "y": {"scale": "f", "field": "force"},
                                 "defined": {"signal": "datum.force != null"},
                                 "stroke": {"value": "#222222"}, "strokeWidth": {"value": 1}}}},
          {"type": "symbol", "name": "jam_peaks", "from": {"data": "events"},
           "encode": {"update": {"x": {"scale": "t", "field": "t_peak"}, "y": {"scale": "f", "field": "peak_force"},
                                 "shape": {"value": "triangle-down"}, "size": {"value": 90},
                                 "fill": {"scale": "cls", "field": "class"}, "stroke": {"value": "#000000"},
                                 "strokeWidth": {"signal": "sel && datum.index == sel.index ? 2 : 0.5"}, "cursor": {"value": "pointer"}}}},
          {"type": "rule", "name": "time_cursor",
           "encode": {"update": {"x": {"signal": "tcur == null ? -10 : scale('t', tcur)"}, "y": {"value": 0}, "y2": {"signal": "H1"},
                                 "stroke": {"value": "#777777"}, "strokeDash": {"value": [2, 2]}}}}
        ]}
     ]},
    {"type": "text", "name": "info",
     "encode": {"update": {"x": {"value": 0}, "y": {"signal": "H1 + 48"}, "text": {"signal": "info"}, "baseline": {"value": "top"},
                           "fontSize": {"value": 13}, "lineHeight": {"value": 18}, "font": {"value": "ui-monospace, monospace"},
                           "fill": {"value": "#222222"}}}},
    {"type": "group", "name": "layer_frame",
     "encode": {"enter": {"x": {"value": 0}, "y": {"signal": "LY"}, "width": {"signal": "width"}, "height": {"signal": "LH"},
                          "stroke": {"value": "#bbbbbb"}}},
     "axes": [
       {"orient": "bottom", "scale": "xs", "title": "x [mm] along the layer (blade rear face x = U t - th)",
        "encode": {"labels": {"update": {"text": {"signal": "format(datum.value * 1e3, '~g')"}}}}},
       {"orient": "left", "scale": "ys", "title": "y [mm]", "tickCount": 4,
        "encode": {"labels": {"update": {"text": {"signal": "format(datum.value * 1e3, '~g')"}}}}}],
     "marks": [
       {"type": "image", "name": "layer_image",
        "encode": {"enter": {"x": {"scale": "xs", "signal": "layer.x_min"}, "x2": {"scale": "xs", "signal": "layer.x_max"},
                             "y": {"value": 0}, "y2": {"signal": "LH"}, "url": {"signal": "layer.image"},
                             "aspect": {"value": false}, "smooth": {"value": true}}}},
       {"type": "rect", "name": "footprints", "from": {"data": "footprints"}, "interactive": false,
        "encode": {"update": {"x": {"scale": "xs", "field": "fp_start"}, "x2": {"scale": "xs", "field": "fp_end"},
                              "y": {"value": 0}, "y2": {"signal": "LH"}, "fill": {"scale": "cls", "field": "class"},
                              "fillOpacity": {"signal": "shown && datum.index == shown.index ? 0.35 : 0"},
                              "stroke": {"scale": "cls", "field": "class"},
                              "strokeWidth": {"signal": "shown && datum.index == shown.index ? 2 : 0"}}}},
       {"type": "rule", "name": "x_layer_rules", "from": {"data": "x_layers"}, "interactive": false,
        "encode": {"update": {"x": {"scale": "xs", "field": "x_layer"}, "y": {"value": 0}, "y2": {"signal": "LH"},
                              "stroke": {"scale": "cls", "field": "class"},
                              "strokeOpacity": {"signal": "shown && datum.index == shown.index ? 1 : 0.5"},
                              "strokeWidth": {"signal": "shown && datum.index == shown.index ? 3 : 1"}}}},
       {"type": "symbol", "name": "layer_marks", "from": {"data": "x_layers"},
        "encode": {"update": {"x": {"scale": "xs", "field": "x_layer"}, "y": {"value": -7}, "shape": {"value": "triangle-down"},
                              "size": {"value": 80}, "fill": {"scale": "cls", "field": "class"}, "stroke": {"value": "#000000"},
                              "strokeWidth": {"signal": "sel && datum.index == sel.index ? 2 : 0.5"}, "cursor": {"value": "pointer"}}}},
       {"type": "rule", "name": "blade_cursor", "from": {"data": "cursor"},
        "encode": {"update": {"x": {"scale": "xs", "field": "at.rear_x"}, "y": {"value": -6}, "y2": {"signal": "LH + 6"},
                              "stroke": {"value": "#333333"}, "strokeWidth": {"value": 2}, "strokeDash": {"value": [6, 3]}}}},
       {"type": "text", "name": "layer_note",
        "encode": {"enter": {"x": {"value": 6}, "y": {"value": 14}, "text": {"signal": "layer.note"}, "fontSize": {"value": 12},
                             "fill": {"value": "#aa0000"}}}}
     ]}
  ]
})json";

}  // namespace

std::vector<std::size_t> samples_to_draw(const std::vector<double>& time, const std::vector<double>& value,
                                         const std::vector<std::pair<double, double>>& keep, std::size_t bins) {
  const std::size_t n = std::min(time.size(), value.size());
  std::vector<std::size_t> out;
  if (n == 0) return out;
  const double t0 = time.front(), t1 = time[n - 1];
  const bool thin = bins > 0 && n > 3 * bins && t1 > t0;
  auto kept = [&](double t) {
    for (const auto& [a, b] : keep)
      if (t >= a && t <= b) return true;
    return false;
  };
  std::size_t bin_of_first = std::numeric_limits<std::size_t>::max(), lo = 0, hi = 0;
  auto close_bin = [&](std::size_t first) {
    // The first sample of the bin, then its extremes in time order.
    out.push_back(first);
    for (std::size_t k : lo < hi ? std::vector<std::size_t>{lo, hi} : std::vector<std::size_t>{hi, lo})
      if (k != first && (out.empty() || out.back() != k)) out.push_back(k);
  };
  std::size_t first = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!thin || kept(time[i]) || i == n - 1) {
      if (bin_of_first != std::numeric_limits<std::size_t>::max()) close_bin(first);
      bin_of_first = std::numeric_limits<std::size_t>::max();
      out.push_back(i);
      continue;
    }
    // Clamped: a time out of order or NaN (a hand-edited table) must not leave the range.
    const double where = (time[i] - t0) / (t1 - t0) * static_cast<double>(bins);
    const auto bin = where >= 0.0 ? static_cast<std::size_t>(std::min(where, static_cast<double>(bins - 1))) : 0;
    if (bin != bin_of_first) {
      if (bin_of_first != std::numeric_limits<std::size_t>::max()) close_bin(first);
      bin_of_first = bin;
      first = lo = hi = i;
    } else {
      // NaN never wins a comparison, so a gap in the signal never becomes an extreme.
      if (value[i] < value[lo]) lo = i;
      if (value[i] > value[hi]) hi = i;
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::string> event_lines(const json& e, std::size_t index) {
  std::vector<std::string> l;
  const std::string cls = text(e, "class", "?");
  const auto t_start = number(e, "t_start"), t_end = number(e, "t_end"), t_peak = number(e, "t_peak");
  std::string first = "jam " + std::to_string(index) + ": " + cls;
  if (const auto pc = number(e, "peak_count")) first += ", " + fixed(*pc, 0) + (*pc == 1 ? " peak" : " peaks");
  if (t_start && t_end) first += ", t = " + fixed(*t_start, 5) + " to " + fixed(*t_end, 5) + " s";
  if (t_peak) first += " (peak at " + fixed(*t_peak, 5) + " s)";
  l.push_back(first);
  std::string second;
  if (const auto d = number(e, "duration")) second = "duration " + g3(*d * 1e3) + " ms";
  if (const auto p = number(e, "peak_force")) second += (second.empty() ? "" : ", ") + ("peak " + g3(*p * 1e3) + " mN");
  if (const auto x = number(e, "excess_force")) second += " (" + g3(*x * 1e3) + " mN above the baseline)";
  l.push_back(second);
  std::string third = "x_layer ";
  if (const auto x = number(e, "x_layer")) {
    third += fixed(*x * 1e3, 3) + " mm";
  } else {
    third += "-: the dump has no blade path";
  }
  if (e.contains("footprint") && e["footprint"].is_object()) {
    const auto a = number(e["footprint"], "x_start"), b = number(e["footprint"], "x_end");
    if (a && b) third += ", footprint on the layer " + fixed(*a * 1e3, 3) + " to " + fixed(*b * 1e3, 3) + " mm";
  }
  l.push_back(third);
  const json& cl = e.contains("clusters") ? e["clusters"] : json();
  if (cl.is_array() && !cl.empty() && cl[0].is_object()) {
    const json& c = cl[0];
    std::string ids;
    std::size_t n = 0;
    if (c.contains("particle_ids") && c["particle_ids"].is_array()) {
      n = c["particle_ids"].size();
      for (std::size_t k = 0; k < n && k < 8; ++k)
        ids += (k ? ", " : "") + (c["particle_ids"][k].is_number_integer() ? std::to_string(c["particle_ids"][k].get<long long>()) : "?");
      if (n > 8) ids += ", ...";
    }
    std::string s = "primary chain: " + std::to_string(n) + " particles (ids " + ids + ")";
    if (const auto r = number(c, "size_ratio")) s += ", size ratio " + fixed(*r, 2);
    if (const auto g = number(c, "largest_to_gap")) s += ", d_max/gap " + fixed(*g, 2);
    s += flag(c, "persistent") ? ", persistent" : ", not persistent";
    if (cl.size() > 1) s += "; " + std::to_string(cl.size()) + " chains in all";
    l.push_back(s);
  } else if (const auto frames = number(e, "contact_frames"); frames && *frames > 0) {
    l.push_back("no chain from blade edge to base in its " + fixed(*frames, 0) + " contact frames");
  } else {
    l.push_back("no contact frame inside this jam: its chains are not known");
  }
  return l;
}

json case_explorer_spec(const fs::path& dir, const json& s) {
  const fs::path a = dir / "analysis";
  const fs::path signal_csv = a / "signal.csv";
  const NumericTable sig = read_numeric_csv(signal_csv);
  const std::vector<double>& time = sig.column("time", signal_csv);
  const std::vector<double>& force = sig.column("force", signal_csv);
  const std::vector<double> none(time.size(), std::numeric_limits<double>::quiet_NaN());
  const std::vector<double>& baseline = sig.has("baseline") ? sig.column("baseline", signal_csv) : none;
  const std::vector<double>& front = sig.has("blade_front_x") ? sig.column("blade_front_x", signal_csv) : none;
  const json& c = s.contains("case") && s["case"].is_object() ? s["case"] : json::object();
  const double thickness = number(c, "blade_thickness").value_or(std::numeric_limits<double>::quiet_NaN());

  const json& jam = s.contains("jamming") && s["jamming"].is_object() ? s["jamming"] : json::object();
  const json& evs = jam.contains("events") && jam["events"].is_array() ? jam["events"] : json::array();
  json events = json::array();
  std::vector<std::pair<double, double>> keep;
  double fmin = std::numeric_limits<double>::infinity(), fmax = -fmin;
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo;
  for (std::size_t k = 0; k < evs.size(); ++k) {
    const json& e = evs[k];
    const auto t0 = number(e, "t_start"), t1 = number(e, "t_end"), tp = number(e, "t_peak"), pf = number(e, "peak_force");
    if (!t0 || !t1 || !tp || !pf) continue;
    const double widen = std::max(*t1 - *t0, 0.0);
    keep.emplace_back(*t0 - widen, *t1 + widen);
    fmax = std::max(fmax, *pf);
    json v = {{"index", k}, {"class", text(e, "class", "short") == "long" ? "long" : "short"}, {"t_start", *t0}, {"t_end", *t1},
              {"t_peak", *tp}, {"peak_force", *pf}, {"x_layer", nullptr}, {"fp_start", nullptr}, {"fp_end", nullptr},
              {"lines", event_lines(e, k)}};
    if (const auto x = number(e, "x_layer")) {
      v["x_layer"] = *x;
      xlo = std::min(xlo, *x);
      xhi = std::max(xhi, *x);
    }
    if (e.contains("footprint") && e["footprint"].is_object()) {
      const auto fa = number(e["footprint"], "x_start"), fb = number(e["footprint"], "x_end");
      if (fa && fb) {
        v["fp_start"] = *fa;
        v["fp_end"] = *fb;
        xlo = std::min(xlo, *fa);
        xhi = std::max(xhi, *fb);
      }
    }
    events.push_back(std::move(v));
  }

  json signal = json::array();
  for (std::size_t i : samples_to_draw(time, force, keep, 3000)) {
    if (std::isfinite(force[i])) fmin = std::min(fmin, force[i]), fmax = std::max(fmax, force[i]);
    if (std::isfinite(baseline[i])) fmin = std::min(fmin, baseline[i]), fmax = std::max(fmax, baseline[i]);
    signal.push_back({{"time", time[i]}, {"force", or_null(force[i])}, {"baseline", or_null(baseline[i])},
                      {"rear_x", or_null(front[i] - thickness)}});
  }
  if (!std::isfinite(fmin)) fmin = 0.0, fmax = 1.0;
  if (fmax <= fmin) fmax = fmin + 1e-9;

  const json& L = s.contains("layer") && s["layer"].is_object() ? s["layer"] : json::object();
  const auto x_min = number(L, "x_min"), x_max = number(L, "x_max"), width = number(L, "width");
  const double y_min = number(L, "y_min").value_or(0.0);
  json layer = {{"x_min", nullptr}, {"x_max", nullptr}, {"image", ""}, {"note", ""}};
  double layer_height = 120;
  if (x_min && x_max && width && *x_max > *x_min && *width > 0) {
    xlo = std::min(xlo, *x_min);
    xhi = std::max(xhi, *x_max);
    layer["x_min"] = *x_min;
    layer["x_max"] = *x_max;
    const fs::path png = a / "layer_render.png";
    if (fs::exists(png)) {
      layer["image"] = layer_image_uri(png);
    } else {
      layer["note"] = "no layer_render.png in " + a.string() + " (analysed before it was written): footprints only";
    }
  } else {
    layer["note"] = "summary.json has no layer region: the jams' footprints only";
  }
  if (!std::isfinite(xlo) || xhi <= xlo) xlo = 0.0, xhi = 1.0;
  // The strip is drawn to scale in y over the x range shown, within limits a page can hold.
  if (width && *width > 0) layer_height = std::clamp(plot_width * *width / (xhi - xlo), 60.0, 420.0);

  json spec = json::parse(spec_template);
  const int layer_y = signal_height + info_gap + info_height;
  spec["width"] = plot_width;
  spec["height"] = layer_y + static_cast<int>(layer_height);
  const std::string signal_name = text(jam, "signal", "force");
  json& sg = spec["signals"];
  const auto from_template = static_cast<std::ptrdiff_t>(sg.size());
  sg.push_back({{"name", "H1"}, {"value", signal_height}});
  sg.push_back({{"name", "LY"}, {"value", layer_y}});
  sg.push_back({{"name", "LH"}, {"value", std::lround(layer_height)}});
  sg.push_back({{"name", "tfull"}, {"value", {time.empty() ? 0.0 : time.front(), time.empty() ? 1.0 : time.back()}}});
  sg.push_back({{"name", "force_title"}, {"value", signal_name + " [mN]"}});
  sg.push_back({{"name", "layer"}, {"value", layer}});
  sg.push_back({{"name", "hint"},
                {"value", {"Hover or click a jam (its window, its peak, or its mark above the layer) for its numbers and its footprint.",
                           "Wheel: zoom in time; drag: pan; double-click: the whole signal.",
                           "The dashed line on the layer is the blade's rear face at the time under the cursor."}}});
  // The signals that the template's signals read come first.
  std::rotate(sg.begin(), sg.begin() + from_template, sg.end());
  for (json& d : spec["data"]) {
    if (d["name"] == "signal") d["values"] = std::move(signal);
    if (d["name"] == "events") d["values"] = std::move(events);
  }
  for (json& sc : spec["scales"]) {
    if (sc["name"] == "f") sc["domain"] = {fmin, fmax + 0.05 * (fmax - fmin)};
    if (sc["name"] == "xs") sc["domain"] = {xlo, xhi};
    if (sc["name"] == "ys") sc["domain"] = {y_min, y_min + width.value_or(1.0)};
  }
  return spec;
}

}  // namespace jam::report
