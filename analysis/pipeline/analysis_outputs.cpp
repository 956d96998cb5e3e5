#include "analysis/pipeline/analysis_outputs.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

#include "analysis/layer/coverage_png.hpp"
#include "analysis/jam_layer/jam_layer_figures.hpp"
#include "analysis/jam_layer/jam_layer_outputs.hpp"
#include "analysis/layer/layer_figures.hpp"
#include "analysis/layer/layer_outputs.hpp"
#include "analysis/layer/layer_render.hpp"
#include "analysis/formats/staged_files.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/io_message.hpp"
#include "sim/schema/number_text.hpp"
#include "sim/schema/output_folder.hpp"

namespace jam::pipeline {

using namespace jamming;

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// ------------------------------------------------------------------ formatting

using schema::number_text;

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json vec3(const network::Vec3& v) { return json::array({v[0], v[1], v[2]}); }

json cluster_json(const network::JammedCluster& c, double threshold) {
  return {
      {"particle_ids", c.particle_ids},
      {"diameters", c.diameters},
      {"size_ratio", c.size_ratio},
      {"largest_to_gap", c.largest_to_gap},
      {"angle_from_vertical_deg", c.angle_from_vertical_deg},
      {"max_contact_force", c.max_contact_force},
      {"persistent", c.persistent},
      // Beyond the required keys:
      // The weakest link of the chain: what ranks the primary chain first.
      {"bottleneck_force", c.min_contact_force},
      {"min_contact_force", c.min_contact_force},
      {"cluster_ids", c.cluster_ids},
      {"frames_jammed", c.frames_jammed},
      {"event_frames", c.event_frames},
      {"first_seen", c.first_seen},
      {"last_seen", c.last_seen},
      {"formed_after", c.formed_after ? json(*c.formed_after) : json(nullptr)},
      {"gone_by", c.gone_by ? json(*c.gone_by) : json(nullptr)},
      {"lifetime_min", c.last_seen - c.first_seen},
      {"lifetime_max", c.formed_after && c.gone_by ? json(*c.gone_by - *c.formed_after) : json(nullptr)},
      {"time", c.time},
      {"blade_point", vec3(c.blade_point)},
      {"base_point", vec3(c.base_point)},
      {"strong_threshold", threshold},
  };
}

json event_json(const JammingAnalysis& a, std::size_t i) {
  const EventAnalysis& ev = a.events[i];
  const signal::JamEvent& e = ev.event;
  const std::optional<jam_layer::JamWindow> fp = jam_layer::jam_footprint(a, i);
  json clusters = nullptr;
  if (ev.clusters) {
    clusters = json::array();
    for (std::size_t k = 0; k < ev.clusters->size(); ++k)
      clusters.push_back(cluster_json((*ev.clusters)[k], ev.cluster_thresholds.at(k)));
  }
  return {
      {"t_start", e.t_start},
      {"t_peak", e.t_peak},
      {"t_end", e.t_end},
      {"duration", e.duration},
      {"peak_force", e.peak_force},
      {"prominence", e.prominence},
      {"class", std::string(signal::to_string(e.jam_class))},
      {"x_layer", optional_number(ev.x_layer)},
      {"clusters", clusters},
      // Beyond the required keys:
      {"excess_force", e.excess_force},
      {"impulse", e.impulse},
      {"peak_count", e.peak_count},
      {"contact_frames", ev.contact_frames},
      // [x_front(t_start) - th, x_front(t_end)]: the layer the blade's bottom face passed over during the jam.
      {"footprint", fp ? json{{"x_start", fp->x_start}, {"x_end", fp->x_start + fp->width}} : json(nullptr)},
      // Started during the blade's lift or acceleration: no window on the layer.
      {"before_constant_speed", ev.before_constant_speed},
      // clusters[peak_chain]: the primary chain of the contact frame nearest t_peak.
      {"peak_chain", ev.peak_chain ? json(*ev.peak_chain) : json(nullptr)},
  };
}

json resolved_json(const JammingAnalysis& a) {
  if (!a.signal_available) return nullptr;
  const signal::JamEventSettings& s = a.settings;
  const signal::JamEventParams& e = a.params.events;
  // The jam scale the peaks were judged on (issue 27): an absolute force, a sigma given from
  // outside (one for all cases of a study: `study --reanalyse --study-scale`), or each
  // signal's own noise.
  const char* scale = e.min_height ? "absolute" : e.noise ? "given_sigma" : "signal";
  return {
      {"threshold_scale", scale},
      {"dt", s.dt},
      {"baseline_window", s.baseline_window},
      {"baseline_span", static_cast<double>(s.baseline_window) * s.dt},
      {"baseline_refined", s.baseline_refined},
      {"noise", s.noise},
      {"min_height", s.min_height},
      {"min_prominence", s.min_prominence},
      {"edge_threshold", s.edge_threshold},
      {"merge_gap", s.merge_gap},
      {"short_long_boundary", s.long_min_duration},
  };
}

// ------------------------------------------------------------------ figure helpers

using schema::fixed;

const EventAnalysis* longest(const JammingAnalysis& a, signal::JamClass c) {
  const EventAnalysis* best = nullptr;
  for (const auto& ev : a.events) {
    if (ev.event.jam_class != c) continue;
    const bool better = !best || (c == signal::JamClass::long_jam
                                      ? ev.event.duration > best->event.duration
                                      : ev.event.excess_force > best->event.excess_force);
    if (better) best = &ev;
  }
  return best;
}

std::string cluster_text(const EventAnalysis& ev) {
  if (!ev.clusters) return "clusters not computed";
  if (ev.clusters->empty()) return "no jammed cluster";
  const auto& c = ev.clusters->front();
  std::string ids;
  for (auto id : c.particle_ids) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
  const std::string more =
      ev.clusters->size() > 1 ? " (+" + std::to_string(ev.clusters->size() - 1) + " more)" : "";
  return "jammed " + ids + more + ": d_max/d_min " + fixed(c.size_ratio, 2) + ", d_max/gap " +
         fixed(c.largest_to_gap, 2) + (c.persistent ? ", persistent" : "");
}

}  // namespace

// ------------------------------------------------------------------ summary and tables

LayerResults analyse_layer_results(const dump::Dump& dump, const JammingAnalysis& a,
                                   const AnalysisParams& params) {
  LayerResults r;
  r.analysed = true;
  r.layer_params = params.layer;
  r.correlation_params = params.correlation;
  r.layer = layer::analyse_layer(dump, params.layer, r.notes);
  if (!r.layer) {
    r.notes.emplace_back("no layer: correlation.* are null");
    return r;
  }
  if (!a.signal_available || a.events.empty()) {
    r.notes.emplace_back(std::string("no jamming events") +
                         (a.signal_available ? "" : " (no signal)") + ": correlation.* are null");
    return r;
  }
  const layer::LayerAnalysis& l = *r.layer;
  const std::optional<double> d90 = l.heap_d90 ? l.heap_d90 : l.d90;
  const double window = params.correlation.window ? *params.correlation.window
                                                  : (d90 ? 2.0 * *d90 : l.region.length() / 20.0);
  r.jams = jam_layer::place_jams(a, l.region.x_min, l.region.x_max, params.correlation.mode, window, r.notes);
  r.correlation = jam_layer::correlate_jams_with_layer(
      l.column_empty, l.region.x_min, l.raster.dx, [&] {
        std::vector<jam_layer::JamWindow> w;
        for (const auto& j : r.jams) w.push_back(j.window);
        return w;
      }(),
      params.correlation.permutations, static_cast<std::uint64_t>(params.correlation.seed));
  if (!r.correlation) {
    r.notes.emplace_back(r.jams.empty()
                             ? "no jamming event lies on the layer region: correlation.* are null"
                             : "the jams' windows cover the whole layer, nothing to compare with: "
                               "correlation.* are null");
  }
  return r;
}

json summary_json(const JammingAnalysis& a, const LayerResults& lr, const OutputOptions& options) {
  const dump::Parameters& p = a.case_parameters;
  json notes = a.notes;
  if (!lr.analysed) notes.push_back("layer analysis not run: layer.* and correlation.* are null");
  for (const auto& n : lr.notes) notes.push_back("layer: " + n);

  json jamming = {
      {"signal", std::string(to_string(a.params.signal))},
      {"signal_dataset", signal_dataset(a.params.signal)},
      {"signal_definition", a.params.signal == Signal::blade_force_x
                                ? "-F_x of the force of the particles on the blade: the push of "
                                  "the heap against the blade's motion, positive under load [N]"
                                : "-F_z of the force of the particles on the base: their push "
                                  "down on the base, positive under load [N]"},
      {"short_count", nullptr},
      {"long_count", nullptr},
      {"events", nullptr},
      {"x_layer_source",
       a.blade_source ? json(std::string(to_string(*a.blade_source))) : json(nullptr)},
      {"clusters_computed", a.clusters_computed},
      {"constant_speed_time", optional_number(a.constant_speed_time)},
  };
  if (a.signal_available) {
    jamming["short_count"] = a.count(signal::JamClass::short_jam);
    jamming["long_count"] = a.count(signal::JamClass::long_jam);
    json events = json::array();
    for (std::size_t i = 0; i < a.events.size(); ++i) events.push_back(event_json(a, i));
    jamming["events"] = std::move(events);
    jamming["events_before_constant_speed"] = a.events_before_constant_speed();
    jamming["samples"] = a.time.size();
    jamming["t_first"] = a.time.empty() ? json(nullptr) : json(a.time.front());
    jamming["t_last"] = a.time.empty() ? json(nullptr) : json(a.time.back());
  }

  json layer = layer::layer_json(lr.layer);
  json correlation = jam_layer::correlation_json(lr.correlation, lr.correlation_params.mode, lr.jams);

  AnalysisParams used;
  static_cast<JammingParams&>(used) = a.params;
  used.layer = lr.layer_params;
  used.correlation = lr.correlation_params;
  json parameters = parameters_json(used);
  parameters["resolved"] = resolved_json(a);
  if (!options.invocation.is_null()) parameters["invocation"] = options.invocation;

  return {
      {"schema", "jamscope.summary/1"},
      {"input", a.input},
      {"notes", std::move(notes)},
      {"case",
       {{"gap_height", optional_number(p.gap_height)},
        {"blade_speed", optional_number(p.blade_speed)},
        {"blade_thickness", optional_number(p.blade_thickness)},
        {"base_type", p.base_type ? json(*p.base_type) : json(nullptr)},
        {"d90", optional_number(p.d90)}}},
      {"jamming", std::move(jamming)},
      {"layer", std::move(layer)},
      {"correlation", std::move(correlation)},
      {"parameters", std::move(parameters)},
  };
}

std::string events_csv(const JammingAnalysis& a) {
  std::string out =
      "event,class,t_start,t_peak,t_end,duration,peak_force,excess_force,prominence,impulse,"
      "x_layer,peak_count,contact_frames,cluster_count\n";
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    const EventAnalysis& ev = a.events[i];
    const signal::JamEvent& e = ev.event;
    out += std::to_string(i) + "," + std::string(signal::to_string(e.jam_class)) + "," +
           number_text(e.t_start) + "," + number_text(e.t_peak) + "," + number_text(e.t_end) + "," + number_text(e.duration) +
           "," + number_text(e.peak_force) + "," + number_text(e.excess_force) + "," + number_text(e.prominence) + "," +
           number_text(e.impulse) + "," + (ev.x_layer ? number_text(*ev.x_layer) : "") + "," +
           std::to_string(e.peak_count) + "," + std::to_string(ev.contact_frames) + "," +
           (ev.clusters ? std::to_string(ev.clusters->size()) : "") + "\n";
  }
  return out;
}

std::string signal_csv(const JammingAnalysis& a) {
  std::string out = "time,force,baseline,blade_front_x\n";
  out.reserve(64 * a.time.size());
  for (std::size_t i = 0; i < a.time.size(); ++i) {
    out += number_text(a.time[i]) + "," + number_text(a.force[i]) + "," + number_text(a.baseline[i]) + "," +
           (a.blade ? number_text(a.blade->front_x(a.time[i])) : "") + "\n";
  }
  return out;
}

std::string clusters_csv(const JammingAnalysis& a) {
  std::string out =
      "event,cluster,class,t_peak,position,particle_id,diameter,size_ratio,largest_to_gap,"
      "angle_from_vertical_deg,max_contact_force,min_contact_force,persistent,frames_jammed,"
      "event_frames,time\n";
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    const EventAnalysis& ev = a.events[i];
    if (!ev.clusters) continue;
    for (std::size_t k = 0; k < ev.clusters->size(); ++k) {
      const network::JammedCluster& c = (*ev.clusters)[k];
      for (std::size_t j = 0; j < c.particle_ids.size(); ++j) {
        out += std::to_string(i) + "," + std::to_string(k) + "," +
               std::string(signal::to_string(ev.event.jam_class)) + "," + number_text(ev.event.t_peak) +
               "," + std::to_string(j) + "," + std::to_string(c.particle_ids[j]) + "," +
               number_text(c.diameters[j]) + "," + number_text(c.size_ratio) + "," + number_text(c.largest_to_gap) + "," +
               number_text(c.angle_from_vertical_deg) + "," + number_text(c.max_contact_force) + "," +
               number_text(c.min_contact_force) + "," + (c.persistent ? "true" : "false") + "," +
               std::to_string(c.frames_jammed) + "," + std::to_string(c.event_frames) + "," +
               number_text(c.time) + "\n";
      }
    }
  }
  return out;
}

// ------------------------------------------------------------------ figure

plot::Figure signal_figure(const JammingAnalysis& a, int width, int height) {
  using namespace plot;
  if (!a.signal_available) throw std::invalid_argument("signal_figure: the analysis has no signal");
  const bool blade = a.params.signal == Signal::blade_force_x;
  const std::string force_label = blade ? "-F_x on blade [mN]" : "-F_z on base [mN]";
  const double mN = 1e3, ms = 1e3;
  const double boundary_ms = a.settings.long_min_duration * ms;
  const std::string short_label = "short jam (< " + fixed(boundary_ms, 1) + " ms)";
  const std::string long_label = "long jam (>= " + fixed(boundary_ms, 1) + " ms)";
  const FillStyle short_fill{palette::sky_blue, 0.45, std::nullopt};
  const FillStyle long_fill{palette::vermillion, 0.30, std::nullopt};
  const LineStyle force_line{palette::blue, 1, Dash::solid};
  const LineStyle baseline_line{palette::orange, 2, Dash::dashed};
  const LineStyle threshold_line{palette::grey, 1, Dash::dotted};
  const MarkerStyle peak_marker{MarkerShape::triangle_down, palette::black, 9, true};

  const EventAnalysis* long_ev = longest(a, signal::JamClass::long_jam);
  const EventAnalysis* short_ev = longest(a, signal::JamClass::short_jam);
  Figure fig(width, height);
  const std::string file = fs::path(a.input).filename().string();
  fig.title(file + ": " + std::to_string(a.count(signal::JamClass::short_jam)) + " short, " +
            std::to_string(a.count(signal::JamClass::long_jam)) + " long jams on " +
            std::string(to_string(a.params.signal)));

  // Signal, baseline and detection height over [t0, t1], in the given time unit.
  auto draw = [&](Axes& ax, double t0, double t1, double unit, bool legend) {
    const auto lo = static_cast<std::size_t>(
        std::lower_bound(a.time.begin(), a.time.end(), t0) - a.time.begin());
    const auto hi = static_cast<std::size_t>(
        std::upper_bound(a.time.begin(), a.time.end(), t1) - a.time.begin());
    std::vector<double> t, f, b, h;
    for (std::size_t i = lo > 0 ? lo - 1 : 0; i < std::min(a.time.size(), hi + 1); ++i) {
      t.push_back(a.time[i] * unit);
      f.push_back(a.force[i] * mN);
      b.push_back(a.baseline[i] * mN);
      h.push_back((a.baseline[i] + a.settings.min_height) * mN);
    }
    bool short_labelled = false, long_labelled = false;
    std::vector<double> px, py;
    for (const auto& ev : a.events) {
      const signal::JamEvent& e = ev.event;
      if (e.t_end < t0 || e.t_start > t1) continue;
      const bool is_long = e.jam_class == signal::JamClass::long_jam;
      bool& labelled = is_long ? long_labelled : short_labelled;
      ax.xspan(e.t_start * unit, e.t_end * unit, is_long ? long_fill : short_fill,
               labelled || !legend ? "" : (is_long ? long_label : short_label));
      labelled = true;
      if (e.t_peak < t0 || e.t_peak > t1) continue;  // its marker would stretch the y axis
      px.push_back(e.t_peak * unit);
      py.push_back(e.peak_force * mN);
    }
    ax.plot(t, f, force_line, legend ? "force" : "");
    ax.plot(t, b, baseline_line, legend ? "baseline (rolling median)" : "");
    if (a.settings.min_height > 0.0) {
      ax.plot(t, h, threshold_line,
              legend ? "baseline + min height (" + fixed(a.settings.min_height * mN, 2) + " mN)"
                     : "");
    }
    ax.scatter(px, py, peak_marker, legend && !px.empty() ? "peak" : "");
    ax.xlim(t0 * unit, t1 * unit);
    ax.ylabel(force_label);
  };

  const std::size_t zooms = (long_ev ? 1u : 0u) + (short_ev ? 1u : 0u);
  Axes& whole = fig.add_axes(zooms > 0 ? 1.4 : 1.0);
  draw(whole, a.time.empty() ? 0.0 : a.time.front(), a.time.empty() ? 1.0 : a.time.back(), 1.0,
       true);
  // Above the panel: inside, a legend this long would hide some event.
  whole.xlabel("t [s]").legend(Corner::above, 3);
  whole.title("noise σ " + fixed(a.settings.noise * mN, 3) + " mN, baseline window " +
              fixed(static_cast<double>(a.settings.baseline_window) * a.settings.dt * ms, 0) +
              " ms");

  for (const EventAnalysis* ev : {long_ev, short_ev}) {
    if (!ev) continue;
    const signal::JamEvent& e = ev->event;
    const double pad = std::max(2e-3, 0.5 * e.duration);
    Axes& ax = fig.add_axes(1.0);
    draw(ax, std::max(e.t_start - pad, a.time.front()), std::min(e.t_end + pad, a.time.back()), ms,
         false);
    ax.xlabel("t [ms]");
    std::string where = ev->x_layer ? ", x_layer " + fixed(*ev->x_layer * 1e3, 3) + " mm" : "";
    ax.title(std::string(signal::to_string(e.jam_class)) + " jam at " + fixed(e.t_peak * ms, 2) +
             " ms (" + fixed(e.duration * ms, 2) + " ms), peak " +
             fixed(e.peak_force * mN, 1) + " mN" + where + "; " + cluster_text(*ev));
  }
  return fig;
}

// ------------------------------------------------------------------ writing

OutputFiles write_outputs(const JammingAnalysis& a, const LayerResults& lr, const fs::path& dir,
                          const OutputOptions& options, const std::vector<ClusterView>& views) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw IoError(dir.string() + ": cannot create the output folder" +
                  (ec ? " (" + ec.message() + ")" : " (a file of that name exists)"));
  }
  // Everything is rendered before the first byte is written, so a failure in
  // rendering leaves DIR as it was.
  const std::string events = events_csv(a);
  const std::string clusters = clusters_csv(a);
  std::vector<std::uint8_t> png;
  if (options.plot && a.signal_available) {
    png = signal_figure(a, options.plot_width, options.plot_height).encode_png();
  }
  std::vector<std::uint8_t> layer_png, patches_png, strip_png, render_png, quality_png;
  const std::string file = fs::path(a.input).filename().string();
  if (options.plot && lr.layer) {
    layer_png = layer::layer_figure(*lr.layer, file + ": spread layer", options.plot_width).encode_png();
    patches_png = layer::patches_figure(*lr.layer, file + ": empty patches", options.plot_width).encode_png();
    render_png = layer::encode_grey_png(layer::render_layer(*lr.layer, layer::render_size(*lr.layer)));
    if (lr.layer->measures)
      quality_png = layer::quality_figure(*lr.layer, file + ": layer quality", options.plot_width).encode_png();
    if (a.signal_available && a.blade && a.case_parameters.blade_thickness) {
      strip_png = jam_layer::layer_strip_figure(a, *lr.layer, lr.jams, lr.correlation, options.plot_width).encode_png();
    }
  }
  std::vector<std::uint8_t> cluster_png;
  if (options.plot && !views.empty()) cluster_png = cluster_figure(a, views, options.plot_width).encode_png();
  const std::string summary = summary_json(a, lr, options).dump(2) + "\n";

  OutputFiles files;
  formats::StagedFiles staging(dir);
  files.events = staging.add("events.csv", events);
  files.clusters = staging.add("clusters.csv", clusters);
  if (a.signal_available) files.signal_table = staging.add("signal.csv", signal_csv(a));
  if (!png.empty()) files.signal_plot = staging.add("signal.png", png.data(), png.size());
  if (lr.layer) {
    files.patches = staging.add("patches.csv", layer::patches_csv(*lr.layer));
    files.layer_profile = staging.add("layer_profile.csv", layer::layer_profile_csv(*lr.layer));
    files.layer_columns = staging.add("layer_columns.csv", layer::layer_columns_csv(*lr.layer));
    files.size_classes = staging.add("size_classes.csv", layer::size_classes_csv(*lr.layer));
    const std::vector<std::uint8_t> mask = layer::encode_coverage_png(lr.layer->raster);
    files.layer_mask = staging.add("layer_mask.png", mask.data(), mask.size());
    if (lr.layer->measures) {
      files.packing = staging.add("layer_packing.csv", layer::packing_field_csv(*lr.layer));
      files.surface_profile = staging.add("layer_surface_profile.csv", layer::surface_profile_csv(*lr.layer));
      files.depth_spectrum = staging.add("layer_depth_spectrum.csv", layer::depth_spectrum_csv(*lr.layer));
      files.segregation = staging.add("layer_segregation.csv", layer::segregation_csv(*lr.layer));
      files.class_ratio = staging.add("layer_class_ratio.csv", layer::class_ratio_csv(*lr.layer));
      files.laguerre = staging.add("layer_laguerre.csv", layer::laguerre_csv(*lr.layer));
    }
  }
  if (!quality_png.empty()) files.quality_plot = staging.add("layer_quality.png", quality_png.data(), quality_png.size());
  if (!layer_png.empty()) files.layer_plot = staging.add("layer.png", layer_png.data(), layer_png.size());
  if (!patches_png.empty()) files.patches_plot = staging.add("patches.png", patches_png.data(), patches_png.size());
  if (!render_png.empty()) files.layer_render = staging.add("layer_render.png", render_png.data(), render_png.size());
  if (!strip_png.empty()) files.strip_plot = staging.add("layer_strip.png", strip_png.data(), strip_png.size());
  if (!cluster_png.empty()) files.cluster_plot = staging.add("clusters.png", cluster_png.data(), cluster_png.size());
  files.summary = staging.add("summary.json", summary);
  staging.commit();
  return files;
}

AnalyseRun analyse_to_directory(const std::string& dump_path, const fs::path& dir,
                                const AnalysisParams& params, const OutputOptions& options) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const dump::Dump d = dump::open_dump(dump_path);
  schema::require_output_folder(dir, "write the analysis");
  AnalyseRun run{analyse_jamming(d, params), {}, {}, {}, 0.0, 0.0};
  run.layer = analyse_layer_results(d, run.analysis, params);
  if (options.plot) run.cluster_views = cluster_views(d, run.analysis);
  const auto t1 = clock::now();
  run.files = write_outputs(run.analysis, run.layer, dir, options, run.cluster_views);
  const auto t2 = clock::now();
  run.read_and_analyse_seconds = std::chrono::duration<double>(t1 - t0).count();
  run.write_seconds = std::chrono::duration<double>(t2 - t1).count();
  return run;
}

}  // namespace jam::pipeline
