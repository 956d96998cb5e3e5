#include "analysis/jam_layer/jam_layer_figures.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/layer/layer_figures.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::jam_layer {

using namespace plot;

namespace {

constexpr double mm = 1e3, mN = 1e3;

std::string percent_text(double f) { return schema::fixed(100.0 * f, 1) + " %"; }

}  // namespace

Figure layer_strip_figure(const jamming::JammingAnalysis& jam, const layer::LayerAnalysis& a,
                          std::span<const PlacedJam> jams, const std::optional<JamLayerCorrelation>& correlation,
                          int width) {
  const std::optional<double> th = jam.case_parameters.blade_thickness;
  if (!jam.blade || !th || !jam.signal_available)
    throw std::invalid_argument("layer_strip_figure: needs the force signal, the blade path and its thickness");
  const int pw = layer::plot_width_of(width);
  const int ph = layer::picture_size(a.region, pw).second;
  const int force_h = 260, profile_h = 150;
  Figure fig(width, std::max(500, layer::figure_height({force_h, ph, profile_h}, true)));
  std::string title = "Force over the layer: x = x_front(t) - th";
  if (correlation) {
    title += "; after jams " + percent_text(correlation->empty_inside) + " empty vs " + percent_text(correlation->empty_outside) +
             " elsewhere, p = " + schema::fixed(correlation->p_value, 4);
  }
  fig.title(title);

  const FillStyle short_fill{palette::sky_blue, 0.45, std::nullopt};
  const FillStyle long_fill{palette::vermillion, 0.30, std::nullopt};
  const double x0 = a.region.x_min * mm, x1 = a.region.x_max * mm;

  Axes& force = fig.add_axes(force_h);
  std::vector<double> xs, fs;
  for (std::size_t i = 0; i < jam.time.size(); ++i) {
    const double x = jam.blade->front_x(jam.time[i]) - *th;
    if (x < a.region.x_min || x > a.region.x_max) continue;
    xs.push_back(x * mm);
    fs.push_back(jam.force[i] * mN);
  }
  bool short_done = false, long_done = false;
  for (const PlacedJam& pj : jams) {
    const auto& e = jam.events[pj.event].event;
    const bool is_long = e.jam_class == signal::JamClass::long_jam;
    bool& done = is_long ? long_done : short_done;
    const double lo = std::max(a.region.x_min, jam.blade->front_x(e.t_start) - *th) * mm;
    const double hi = std::min(a.region.x_max, jam.blade->front_x(e.t_end) - *th) * mm;
    force.xspan(lo, std::max(hi, lo + 1e-3), is_long ? long_fill : short_fill,
                done ? "" : (is_long ? "long jam" : "short jam"));
    done = true;
  }
  force.plot(xs, fs, {palette::blue, 1, Dash::solid},
             jam.params.signal == jamming::Signal::blade_force_x ? "-F_x on blade" : "-F_z on base");
  force.xlim(x0, x1).ylabel("force [mN]").legend(Corner::above, 3);

  Axes& pic = fig.add_axes(ph);
  layer::add_layer_picture(pic, a, pw);
  for (const PlacedJam& pj : jams) {
    const bool is_long = jam.events[pj.event].event.jam_class == signal::JamClass::long_jam;
    const double lo = pj.window.x_start, hi = std::min(a.region.x_max, pj.window.x_start + pj.window.width);
    pic.box(lo * mm, a.region.y_min * mm, hi * mm, (a.region.y_min + a.region.width) * mm,
            {is_long ? palette::vermillion : palette::sky_blue, 0.0,
             is_long ? palette::vermillion : palette::sky_blue});
  }
  pic.title("layer (colour: diameter, grey: empty base); boxes: [x_layer, x_layer + window] of each jam");

  Axes& prof = fig.add_axes(profile_h);
  std::vector<double> cx, ce;
  for (int i = 0; i < a.raster.nx; ++i) {
    cx.push_back(a.raster.x_of(i) * mm);
    ce.push_back(100.0 * a.column_empty[static_cast<std::size_t>(i)]);
  }
  for (const PlacedJam& pj : jams) {
    const bool is_long = jam.events[pj.event].event.jam_class == signal::JamClass::long_jam;
    prof.xspan(pj.window.x_start * mm, std::min(a.region.x_max, pj.window.x_start + pj.window.width) * mm,
               is_long ? long_fill : short_fill);
  }
  prof.plot(cx, ce, {palette::black, 1, Dash::solid});
  prof.xlim(x0, x1).ylim(0.0, 100.0).xlabel("x [mm] (blade's rear face when the force was measured)").ylabel("empty [%]");
  return fig;
}

}  // namespace jam::jam_layer
