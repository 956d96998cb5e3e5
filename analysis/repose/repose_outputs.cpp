#include "analysis/repose/repose_outputs.hpp"

#include <cmath>
#include <numbers>

#include "analysis/plot/figure.hpp"
#include "analysis/formats/html.hpp"
#include "analysis/formats/vega_bundle.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::repose {

using nlohmann::json;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kMm = 1e3;

json or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

bool in_fit(const DirectionFit& d, std::size_t b) {
  if (!d.fitted || b < d.first_bin || !std::isfinite(d.height[b])) return false;
  return d.r[b] <= d.r_max;
}

const plot::Color kColours[] = {plot::palette::blue,   plot::palette::vermillion, plot::palette::green,
                                plot::palette::orange, plot::palette::purple,     plot::palette::sky_blue,
                                plot::palette::black,  plot::palette::yellow};

}  // namespace

json repose_json(const Repose& r, const FrameInfo& frame) {
  json dirs = json::array();
  for (const DirectionFit& d : r.directions) {
    json j = {{"direction", d.name}, {"azimuth_deg", d.azimuth * kDeg}, {"fitted", d.fitted}};
    if (d.fitted) {
      j["angle_deg"] = d.angle * kDeg;
      j["r_squared"] = d.r_squared;
      j["slope"] = d.slope;
      j["intercept"] = d.intercept;
      j["base_radius"] = d.base_radius;
      j["fit_window"] = {{"r_min", d.r_min}, {"r_max", d.r_max}, {"bins", d.bins}};
    } else {
      j["why_not"] = d.why_not;
    }
    dirs.push_back(j);
  }
  json j;
  j["format"] = "jamscope.repose/1";
  j["input"] = {{"dump", r.source}, {"frame", frame.index}, {"frames", frame.frames}, {"time", frame.time}};
  j["geometry"] = r.geometry;
  j["angle_deg"] = r.angle_mean * kDeg;
  j["spread_deg"] = r.angle_spread * kDeg;
  j["sem_deg"] = r.angle_sem * kDeg;
  j["angle_by_direction"] = dirs;
  j["directions_fitted"] = r.fitted_directions;
  j["r_squared"] = r.r_squared;
  j["fit_window"] = {
      {"height_fraction_min", r.fit_low},
      {"height_fraction_max", r.fit_high},
      {"bin_width", r.bin_width},
      {"span_diameters", r.fit_span_diameters},
      {"rule",
       "per direction, the bins from the first at or below height_fraction_max of the heap height outward, up to "
       "the first below height_fraction_min; the apex and the toe are left out"}};
  j["surface"] =
      "the highest particle top (z + r) in each cell of a grid of bin_width, averaged over the cells in each bin of "
      "distance from the axis and direction; the heap is the particles connected to the base through contacts (gaps "
      "under half a median diameter); the axis is the volume-weighted centroid of the particles in the top tenth of "
      "the heap";
  j["axis"] = r.geometry == "ridge" ? json{{"x", r.axis_x}} : json{{"x", r.axis_x}, {"y", r.axis_y}};
  j["base_z"] = r.base_z;
  j["base_from"] = r.base_from;
  j["heap_height"] = r.heap_height;
  j["base_radius"] = r.base_radius;
  j["median_diameter"] = r.median_diameter;
  j["particle_count"] = r.particle_count;
  j["particles_below_base"] = r.below_base;
  j["particles_not_connected"] = r.not_connected;
  j["solid_fraction"] = r.solid_fraction ? json(*r.solid_fraction) : json(nullptr);
  j["bulk_density"] = r.bulk_density ? json(*r.bulk_density) : json(nullptr);
  j["core"] = {{"radius", r.core_radius}, {"height", r.core_height}, {"particles", r.core_particles},
               {"shape", r.geometry == "ridge" ? "a slab of half-width radius across the periodic width"
                                               : "a cylinder about the axis"}};
  j["notes"] = r.notes;
  j["outputs"] = {{"profile", "repose_profile.csv"}, {"figure", "repose_profile.png"}, {"page", "repose.html"}};
  return j;
}

std::string repose_profile_csv(const Repose& r) {
  std::string out = "direction,r,height,count,in_fit\n";
  for (const DirectionFit& d : r.directions) {
    for (std::size_t b = 0; b < d.r.size(); ++b) {
      if (d.count[b] == 0) continue;
      out += "\"" + d.name + "\"," + schema::general(d.r[b], 9) + "," + schema::general(d.height[b], 9) + "," +
             std::to_string(d.count[b]) + "," + (in_fit(d, b) ? "1" : "0") + "\n";
    }
  }
  return out;
}

std::vector<std::uint8_t> repose_profile_png(const Repose& r) {
  plot::Figure fig(1200, 700);
  plot::Axes& ax = fig.add_axes();
  std::vector<double> ox, oy;
  for (const DirectionFit& d : r.directions)
    for (std::size_t b = 0; b < d.r.size(); ++b)
      if (d.count[b] > 0 && !in_fit(d, b)) {
        ox.push_back(d.r[b] * kMm);
        oy.push_back(d.height[b] * kMm);
      }
  ax.scatter(ox, oy, {plot::MarkerShape::circle, plot::palette::grey, 5, false}, "surface outside the fit");
  std::size_t c = 0;
  for (const DirectionFit& d : r.directions) {
    if (!d.fitted) continue;
    const plot::Color colour = kColours[c++ % std::size(kColours)];
    std::vector<double> x, y;
    for (std::size_t b = 0; b < d.r.size(); ++b)
      if (in_fit(d, b)) {
        x.push_back(d.r[b] * kMm);
        y.push_back(d.height[b] * kMm);
      }
    ax.scatter(x, y, {plot::MarkerShape::circle, colour, 6, true});
    const double lx[] = {0.0, d.base_radius * kMm};
    const double ly[] = {d.intercept * kMm, 0.0};
    ax.plot(lx, ly, {colour, 1, plot::Dash::dashed}, d.name + ": " + schema::fixed(d.angle * kDeg, 1) + " deg");
  }
  ax.hline(r.fit_low * r.heap_height * kMm, {plot::palette::grey, 1, plot::Dash::dotted}, "fit window");
  ax.hline(r.fit_high * r.heap_height * kMm, {plot::palette::grey, 1, plot::Dash::dotted});
  ax.xlabel("distance from the axis [mm]").ylabel("surface height above the base [mm]");
  ax.ylim(0.0, 1.1 * r.heap_height * kMm);
  ax.legend(plot::Corner::upper_right, r.fitted_directions > 4 ? 2 : 1);
  ax.title("angle of repose " + schema::fixed(r.angle_mean * kDeg, 1) + " ± " + schema::fixed(r.angle_spread * kDeg, 1) +
           " deg over " + std::to_string(r.fitted_directions) + " directions (" + r.geometry + ")");
  return fig.encode_png();
}

namespace {

json vega_spec(const Repose& r) {
  json surface = json::array(), fits = json::array();
  for (const DirectionFit& d : r.directions) {
    const std::string label = d.fitted ? d.name + ": " + schema::fixed(d.angle * kDeg, 1) + " deg" : d.name;
    for (std::size_t b = 0; b < d.r.size(); ++b)
      if (d.count[b] > 0)
        surface.push_back({{"direction", d.name},
                           {"line", label},
                           {"r_mm", d.r[b] * kMm},
                           {"height_mm", or_null(d.height[b] * kMm)},
                           {"particles", d.count[b]},
                           {"in_fit", in_fit(d, b)}});
    if (!d.fitted) continue;
    fits.push_back({{"direction", label}, {"r_mm", 0.0}, {"height_mm", d.intercept * kMm}});
    fits.push_back({{"direction", label}, {"r_mm", d.base_radius * kMm}, {"height_mm", 0.0}});
  }
  json spec = json::parse(R"json({
  "$schema": "https://vega.github.io/schema/vega/v5.json",
  "width": 720, "height": 400, "padding": 8, "autosize": "pad",
  "scales": [
    {"name": "x", "type": "linear", "domain": {"fields": [{"data": "surface", "field": "r_mm"}, {"data": "fits", "field": "r_mm"}]}, "range": "width", "zero": true},
    {"name": "y", "type": "linear", "domain": {"fields": [{"data": "surface", "field": "height_mm"}, {"data": "fits", "field": "height_mm"}]}, "range": "height", "zero": true},
    {"name": "c", "type": "ordinal", "domain": {"data": "fits", "field": "direction"}, "range": "category"}
  ],
  "axes": [
    {"orient": "bottom", "scale": "x", "title": "distance from the axis [mm]"},
    {"orient": "left", "scale": "y", "title": "surface height above the base [mm]"}
  ],
  "legends": [{"fill": "c", "title": "fitted lines", "orient": "right"}],
  "marks": [
    {"type": "symbol", "name": "surface_points", "from": {"data": "surface"},
     "encode": {"update": {
       "x": {"scale": "x", "field": "r_mm"}, "y": {"scale": "y", "field": "height_mm"},
       "size": {"value": 30}, "stroke": {"value": "#555"},
       "fillOpacity": {"signal": "datum.in_fit ? 0.8 : 0"}, "fill": {"scale": "c", "field": "line"},
       "tooltip": {"signal": "{'direction': datum.direction, 'r [mm]': format(datum.r_mm, '.3f'), 'height [mm]': format(datum.height_mm, '.3f'), 'particles': datum.particles, 'in fit': datum.in_fit}"}}}},
    {"type": "group", "from": {"facet": {"name": "fit_line", "data": "fits", "groupby": "direction"}},
     "marks": [{"type": "line", "name": "fit_lines", "from": {"data": "fit_line"},
       "encode": {"update": {"x": {"scale": "x", "field": "r_mm"}, "y": {"scale": "y", "field": "height_mm"},
         "stroke": {"scale": "c", "field": "direction"}, "strokeDash": {"value": [6, 4]}, "strokeWidth": {"value": 1.5}}}}]}
  ]
})json");
  spec["data"] = json::array({{{"name", "surface"}, {"values", surface}}, {{"name", "fits"}, {"values", fits}}});
  return spec;
}

}  // namespace

std::string repose_page(const Repose& r, const FrameInfo& frame, const std::vector<std::uint8_t>& png) {
  formats::Html h("jamscope repose: " + r.source);
  h.h1("Angle of repose");
  h.p(r.source + ", particle frame " + std::to_string(frame.index) + " of " + std::to_string(frame.frames) + " (t = " +
      schema::general(frame.time * 1e3, 4) + " ms), a " + r.geometry + ".");
  h.table({"quantity", "value"},
          {{"angle of repose", schema::fixed(r.angle_mean * kDeg, 2) + " deg"},
           {"spread over directions (SD)", schema::fixed(r.angle_spread * kDeg, 2) + " deg over " +
                                               std::to_string(r.fitted_directions) + " directions"},
           {"r squared (all windows, one line)", schema::fixed(r.r_squared, 4)},
           {"heap height", schema::fixed(r.heap_height * kMm, 3) + " mm"},
           {"base radius (fitted line at the base)", schema::fixed(r.base_radius * kMm, 3) + " mm"},
           {"fit window", schema::fixed(r.fit_low, 2) + " - " + schema::fixed(r.fit_high, 2) + " of the height, bins of " +
                              schema::fixed(r.bin_width * 1e6, 0) + " µm, " + schema::fixed(r.fit_span_diameters, 1) +
                              " median diameters along the slope"},
           {"particles", std::to_string(r.particle_count)},
           {"solid fraction of the core", r.solid_fraction ? schema::fixed(*r.solid_fraction, 3) : "-"},
           {"bulk density", r.bulk_density ? schema::fixed(*r.bulk_density, 0) + " kg/m3" : "-"}},
          {false, true});
  std::vector<std::vector<std::string>> rows;
  for (const DirectionFit& d : r.directions)
    rows.push_back({d.name, d.fitted ? schema::fixed(d.angle * kDeg, 2) : "-", d.fitted ? schema::fixed(d.r_squared, 3) : "-",
                    d.fitted ? std::to_string(d.bins) : "-", d.fitted ? "" : d.why_not});
  h.h2("By direction");
  h.table({"direction", "angle [deg]", "r squared", "bins", "not fitted because"}, rows, {false, true, true, true, false});
  h.h2("Profile");
  h.raw(formats::vega_page_figure("jamscope-repose", vega_spec(r)));
  h.figure(png, "The surface per direction (filled: inside the fit window) and the fitted lines.");
  if (!r.notes.empty()) {
    h.h2("Notes");
    h.list(r.notes);
  }
  return h.str();
}

}  // namespace jam::repose
