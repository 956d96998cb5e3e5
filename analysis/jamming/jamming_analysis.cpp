#include "analysis/jamming/jamming_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_set>
#include <utility>

#include "analysis/signal/constant_speed.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/io_message.hpp"
#include "sim/schema/schema.hpp"

namespace jam::jamming {

namespace sc = jam::schema;

std::string_view to_string(Signal s) {
  return s == Signal::blade_force_x ? "blade_force_x" : "base_force_z";
}

Signal parse_signal(std::string_view name) {
  if (name == "base_force_z") return Signal::base_force_z;
  if (name == "blade_force_x") return Signal::blade_force_x;
  throw std::invalid_argument("unknown signal '" + std::string(name) +
                              "'; expected base_force_z or blade_force_x");
}

std::string signal_dataset(Signal s) {
  return std::string(s == Signal::blade_force_x ? sc::blade_force : sc::base_force) + "/" +
         sc::value;
}

std::string_view to_string(BladePath::Source s) {
  return s == BladePath::Source::parameters ? "parameters" : "blade_position";
}

namespace {

// Linear interpolation of component c of the samples at t, constant beyond the ends.
double sample_at(const BladePath& b, double t, std::size_t c) {
  const auto& ts = b.time;
  if (t <= ts.front()) return b.position.front()[c];
  if (t >= ts.back()) return b.position.back()[c];
  const auto hi = static_cast<std::size_t>(std::lower_bound(ts.begin(), ts.end(), t) - ts.begin());
  if (ts[hi] == t) return b.position[hi][c];
  const std::size_t lo = hi - 1;
  const double w = (t - ts[lo]) / (ts[hi] - ts[lo]);
  return b.position[lo][c] + w * (b.position[hi][c] - b.position[lo][c]);
}

}  // namespace

double BladePath::front_x(double t) const {
  if (source == Source::blade_position) return sample_at(*this, t, 0);
  return start_x + speed * std::max(0.0, t - motion_start);
}

double BladePath::bottom_z_at(double t) const {
  if (source == Source::blade_position) return sample_at(*this, t, 2);
  return bottom_z;
}

std::optional<BladePath> blade_path(const dump::Timeseries* ts, const dump::Parameters& p,
                                    std::vector<std::string>& notes) {
  if (ts != nullptr && !ts->time.empty() && ts->blade_position.size() == ts->time.size()) {
    BladePath b;
    b.source = BladePath::Source::blade_position;
    b.time = ts->time;
    b.position = ts->blade_position;
    return b;
  }
  std::vector<std::string> missing;
  if (!p.blade_start_x) missing.emplace_back("blade_start_x");
  if (!p.blade_speed) missing.emplace_back("blade_speed");
  if (!p.motion_start_time) missing.emplace_back("motion_start_time");
  if (!p.base_top_z) missing.emplace_back("base_top_z");
  if (!p.gap_height) missing.emplace_back("gap_height");
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    notes.push_back(
        "blade position: no /timeseries/blade_position and /parameters lacks " + list +
        ", so x_layer is null and jammed clusters (which need the blade edge) are not computed");
    return std::nullopt;
  }
  BladePath b;
  b.source = BladePath::Source::parameters;
  b.start_x = *p.blade_start_x;
  b.speed = *p.blade_speed;
  b.motion_start = *p.motion_start_time;
  b.bottom_z = *p.base_top_z + *p.gap_height;
  notes.push_back(
      "blade position: no /timeseries/blade_position, so the blade is placed from /parameters "
      "at constant speed, x_front = blade_start_x + blade_speed * (t - motion_start_time); this "
      "ignores the acceleration after motion_start_time (x is then ahead by up to "
      "blade_speed * t_acc / 2), so x_layer of early events is approximate");
  return b;
}

std::size_t JammingAnalysis::events_before_constant_speed() const {
  return static_cast<std::size_t>(
      std::count_if(events.begin(), events.end(), [](const EventAnalysis& e) { return e.before_constant_speed; }));
}

std::optional<double> constant_speed_time(const BladePath& b, std::vector<std::string>& notes) {
  if (b.source == BladePath::Source::parameters) return b.motion_start;
  std::vector<double> x(b.position.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = b.position[i][0];
  const std::optional<signal::CruiseStart> c = signal::cruise_start(b.time, x);
  if (!c) {
    notes.emplace_back("blade position: the blade never runs at a steady speed: no event is judged to come before "
                       "constant speed");
    return std::nullopt;
  }
  return c->time;
}

std::size_t JammingAnalysis::count(signal::JamClass c) const {
  return static_cast<std::size_t>(std::count_if(
      events.begin(), events.end(), [c](const EventAnalysis& e) { return e.event.jam_class == c; }));
}

std::vector<std::string> check_params(const JammingParams& params) {
  std::vector<std::string> problems;
  const auto finite = [](double v) { return std::isfinite(v); };
  auto need = [&](bool ok, const char* key, const char* rule) {
    if (!ok) problems.push_back(std::string(key) + ": " + rule);
  };
  auto at_least = [&](double v, double lo, const char* key, const char* rule) {
    need(finite(v) && v >= lo, key, rule);
  };
  auto positive = [&](double v, const char* key) {
    need(finite(v) && v > 0.0, key, "must be a finite number > 0");
  };
  need(params.signal_sign == 1 || params.signal_sign == -1, "signal_sign", "must be 1 or -1");
  const signal::JamEventParams& e = params.events;
  positive(e.baseline_span, "events.baseline_span");
  if (e.noise) positive(*e.noise, "events.noise");
  at_least(e.height_sigmas, 0.0, "events.height_sigmas", "must be a finite number >= 0");
  if (e.min_height) at_least(*e.min_height, 0.0, "events.min_height", "must be a finite number >= 0");
  at_least(e.prominence_sigmas, 0.0, "events.prominence_sigmas", "must be a finite number >= 0");
  if (e.min_prominence)
    at_least(*e.min_prominence, 0.0, "events.min_prominence", "must be a finite number >= 0");
  at_least(e.edge_sigmas, 0.0, "events.edge_sigmas", "must be a finite number >= 0");
  if (e.edge_threshold)
    at_least(*e.edge_threshold, 0.0, "events.edge_threshold", "must be a finite number >= 0");
  if (e.merge_gap) at_least(*e.merge_gap, 0.0, "events.merge_gap", "must be a finite number >= 0");
  positive(e.long_min_duration, "events.short_long_boundary");

  const network::JamClusterParams& c = params.clusters;
  at_least(c.strong_factor, 0.0, "clusters.strong_factor", "must be a finite number >= 0");
  if (c.strong_force)
    at_least(*c.strong_force, 0.0, "clusters.strong_force", "must be a finite number >= 0");
  if (c.length_scale) positive(*c.length_scale, "clusters.length_scale");
  at_least(c.x_margin, 0.0, "clusters.x_margin", "must be a finite number >= 0");
  at_least(c.z_margin, 0.0, "clusters.z_margin", "must be a finite number >= 0");
  need(c.blade_id < 0, "clusters.blade_id", "must be a wall id (< 0)");
  need(c.base_id < 0, "clusters.base_id", "must be a wall id (< 0)");
  need(c.blade_id != c.base_id, "clusters.base_id", "must differ from clusters.blade_id");
  need(finite(c.min_jaccard) && c.min_jaccard > 0.0 && c.min_jaccard <= 1.0,
       "clusters.min_jaccard", "must be in (0, 1]");
  need(finite(c.persistent_fraction) && c.persistent_fraction >= 0.0 &&
           c.persistent_fraction <= 1.0,
       "clusters.persistent_fraction", "must be in [0, 1]");
  need(c.min_persistent_frames >= 1, "clusters.min_persistent_frames", "must be >= 1");

  return problems;
}

namespace {

// Everything the cluster step needs that does not change from event to event.
struct ClusterContext {
  const dump::Dump* dump = nullptr;
  BladePath blade;
  double thickness = 0.0;          // [m] 0: unknown, judged from the front face
  std::optional<double> base_top;  // [m]
  std::optional<double> gap;       // [m] /parameters gap_height
  network::JamClusterParams params;
};

// nullopt, with a note, when clusters cannot be computed for this dump.
std::optional<ClusterContext> cluster_context(const dump::Dump& dump,
                                              const std::optional<BladePath>& blade,
                                              const JammingParams& params,
                                              std::vector<std::string>& notes) {
  if (!dump.has().contacts || dump.contact_frame_count() == 0) {
    notes.emplace_back(
        "no contact frames: jammed clusters not computed (jamming.events[].clusters are null)");
    return std::nullopt;
  }
  if (dump.particle_frame_count() == 0) {
    notes.emplace_back(
        "no particle frames, so contact frames have no particle table: jammed clusters not "
        "computed (jamming.events[].clusters are null)");
    return std::nullopt;
  }
  if (!blade) {
    notes.emplace_back(
        "no blade position: jammed clusters not computed (jamming.events[].clusters are null)");
    return std::nullopt;
  }
  const dump::Parameters& p = dump.parameters();
  if (!p.base_top_z && !p.gap_height) {
    notes.emplace_back(
        "/parameters lacks both base_top_z and gap_height, so the gap under the blade is "
        "unknown: jammed clusters not computed (jamming.events[].clusters are null)");
    return std::nullopt;
  }
  ClusterContext ctx;
  ctx.dump = &dump;
  ctx.blade = *blade;
  ctx.base_top = p.base_top_z;
  ctx.gap = p.gap_height;
  ctx.params = params.clusters;
  if (p.blade_thickness) {
    ctx.thickness = *p.blade_thickness;
  } else {
    notes.emplace_back(
        "/parameters lacks blade_thickness: the jam region under the blade is judged from its "
        "front face only");
  }
  return ctx;
}

// The gap under the blade at t: blade bottom above the base top when both are
// known (right during the lift, too), else the nominal gap_height.
network::GapGeometry geometry_at(const ClusterContext& ctx, double t) {
  network::GapGeometry g;
  g.blade_front_x = ctx.blade.front_x(t);
  g.blade_thickness = ctx.thickness;
  g.blade_bottom_z = ctx.blade.bottom_z_at(t);
  g.gap_height = ctx.base_top ? g.blade_bottom_z - *ctx.base_top : *ctx.gap;
  return g;
}

// Ids of a frame's contacts that its particle table lacks (a particle created
// or removed between the contact frame and the particle frame it borrows its
// table from).
bool table_covers_contacts(const network::ContactFrame& f) {
  std::unordered_set<std::int64_t> ids;
  ids.reserve(f.particles.size());
  for (const auto& q : f.particles) ids.insert(q.id);
  for (const auto& c : f.contacts) {
    if (!ids.count(c.id_a)) return false;
    if (!c.with_wall() && !ids.count(c.id_b)) return false;
  }
  return true;
}

struct SkipCounts {
  std::size_t no_table = 0;  // frames whose contacts name particles missing from the table
  std::size_t no_gap = 0;    // frames where the blade sits at or below the base
};

void event_clusters(const ClusterContext& ctx, EventAnalysis& ev, SkipCounts& skipped) {
  const dump::Dump& dump = *ctx.dump;
  const auto& times = dump.contact_times();
  const auto first = static_cast<std::size_t>(
      std::lower_bound(times.begin(), times.end(), ev.event.t_start) - times.begin());
  const auto last = static_cast<std::size_t>(
      std::upper_bound(times.begin(), times.end(), ev.event.t_end) - times.begin());
  // A few frames at a time, each searched and dropped: a long event of a big dump never
  // sits in memory whole (each frame carries its particle table).
  constexpr std::size_t batch = 2;
  network::EventJams jams;
  try {
    std::vector<network::FrameJams> found;
    for (std::size_t at = first; at < last; at += batch) {
      std::vector<network::ContactFrame> frames = dump.read_contact_frames(at, std::min(batch, last - at));
      for (const auto& f : frames) {
        const network::GapGeometry g = geometry_at(ctx, f.time);
        if (!(g.gap_height > 0.0)) {
          ++skipped.no_gap;
          continue;
        }
        if (!table_covers_contacts(f)) {
          ++skipped.no_table;
          continue;
        }
        found.push_back(network::find_jammed_clusters(f, g, ctx.params));
      }
    }
    ev.contact_frames = found.size();
    jams = network::group_event_clusters(std::move(found), ctx.params);
  } catch (const IoError&) {
    throw;  // the dump's own problem, already named
  } catch (const std::exception& e) {
    throw IoError(dump.path() + ": " + sc::contacts + ": jammed clusters of the event at t = " +
                  sc::number_text(ev.event.t_peak) + " s: " + e.what());
  }
  ev.peak_chain = network::chain_nearest(jams, ev.event.t_peak);
  // When the jams formed and broke: followed through the frames before and after the event
  // (jam-triggered capture keeps them) until each is gone, at most kFollow frames each way.
  constexpr std::size_t kFollow = 64;
  for (const bool before : {true, false}) {
    std::vector<bool> following;
    for (const auto& c : jams.clusters) following.push_back(before ? !c.formed_after : !c.gone_by);
    std::size_t at = before ? first : last;  // before: the frame below `at`
    for (std::size_t walked = 0; walked < kFollow && std::find(following.begin(), following.end(), true) != following.end();
         ++walked) {
      if (before ? at == 0 : at >= times.size()) break;
      const std::size_t k = before ? at - 1 : at;
      at = before ? at - 1 : at + 1;
      const network::ContactFrame f = dump.read_contact_frame(k);
      const network::GapGeometry g = geometry_at(ctx, f.time);
      if (!(g.gap_height > 0.0) || !table_covers_contacts(f)) continue;
      try {
        network::follow_jams(jams.clusters, following, network::find_jammed_clusters(f, g, ctx.params), before, ctx.params);
      } catch (const std::exception& e) {
        throw IoError(dump.path() + ": " + sc::contacts + ": following the jams of the event at t = " +
                      sc::number_text(ev.event.t_peak) + " s: " + e.what());
      }
    }
  }
  ev.clusters = std::move(jams.clusters);
  for (const auto& c : *ev.clusters) {
    double threshold = 0.0;
    for (const auto& fj : jams.frames) {
      if (fj.time == c.time) threshold = fj.settings.strong_threshold;
    }
    ev.cluster_thresholds.push_back(threshold);
  }
}

}  // namespace

JammingAnalysis analyse_jamming(const dump::Dump& dump, const JammingParams& params) {
  if (const auto problems = check_params(params); !problems.empty()) {
    throw std::invalid_argument("analysis parameter " + problems.front());
  }
  JammingAnalysis out;
  out.input = dump.path();
  out.params = params;
  out.case_parameters = dump.parameters();
  out.notes = dump.notes();

  const std::string dataset = signal_dataset(params.signal);
  const std::string name(to_string(params.signal));
  if (!dump.has().timeseries) {
    if (params.require_signal) {
      sc::throw_io_error(dump.path(), dataset, "the signal " + name + " that was asked for",
                         "no /timeseries group in the dump");
    }
    out.notes.push_back("jamming: no /timeseries group, so no " + name +
                        " signal: jamming events are not computed (jamming.* are null)");
    return out;
  }
  const dump::Timeseries ts = dump.read_timeseries();
  const bool blade = params.signal == Signal::blade_force_x;
  const std::vector<network::Vec3>& raw = blade ? ts.blade_force : ts.base_force;
  const std::size_t axis = blade ? 0 : 2;
  out.signal_available = true;
  out.time = ts.time;
  out.force.resize(raw.size());
  // The push of the particles on the wall: the schema's force on the base
  // points down (-z) and the one on the blade backwards (-x) under load.
  const double sign = static_cast<double>(params.signal_sign);
  for (std::size_t i = 0; i < raw.size(); ++i) out.force[i] = -sign * raw[i][axis];
  const std::string component = std::string(sign > 0 ? "-" : "+") + (blade ? "F_x" : "F_z");
  out.notes.push_back(
      std::string("signal: ") + name + " = " + component + " of " + dataset +
      ", the push of the particles on the " + (blade ? "blade" : "base") +
      " (positive under load); peak_force and prominence are magnitudes");
  // A dump that stores the wall's force on the particles (the other sign)
  // would give a push below zero, and its jams would be dips that no peak
  // search finds: say so rather than report 0 events as if nothing jammed.
  if (!out.force.empty()) {
    std::vector<double> sorted = out.force;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double median = sorted[sorted.size() / 2];
    if (median < 0.0) {
      out.notes.push_back("signal: " + name + " (" + component + " of " + dataset + ") is mostly negative (median " +
                          sc::number_text(median) + " N), where the push on the " + (blade ? "blade" : "base") +
                          " is positive under load: the dump may store the " + (blade ? "blade" : "base") +
                          "'s force on the particles, the opposite of the schema's convention. Its jams would be "
                          "dips, not peaks; if so, rerun with --signal-sign " +
                          std::to_string(-params.signal_sign) + " (signal_sign = " +
                          std::to_string(-params.signal_sign) + " in the config)");
    }
  }
  if (out.time.size() < 3) {
    out.notes.push_back("jamming: the signal has fewer than 3 samples, so no peak can be found");
  }

  signal::JamEvents found;
  try {
    found = signal::find_jam_events(out.time, out.force, params.events);
  } catch (const std::invalid_argument& e) {
    throw IoError(dump.path() + ": " + dataset + ": " + e.what());
  }
  out.baseline = std::move(found.baseline);
  out.settings = found.settings;
  if (out.time.size() >= 3 && out.time.back() - out.time.front() < params.events.baseline_span) {
    out.notes.push_back(
        "jamming: the signal (" + sc::number_text(out.time.back() - out.time.front()) +
        " s) is shorter than the baseline window (events.baseline_span = " +
        sc::number_text(params.events.baseline_span) +
        " s), so the baseline is close to one median of the whole signal and a load that "
        "builds up over the run can count as a jam");
  }

  const std::optional<BladePath> path = blade_path(&ts, out.case_parameters, out.notes);
  if (path) out.blade_source = path->source;
  out.blade = path;
  const std::optional<double> thickness = out.case_parameters.blade_thickness;
  if (path && !thickness) {
    out.notes.emplace_back("/parameters lacks blade_thickness: x_layer (the blade's rear face) is null");
  }
  if (path) out.constant_speed_time = constant_speed_time(*path, out.notes);
  for (const signal::JamEvent& e : found.events) {
    EventAnalysis ev;
    ev.event = e;
    ev.before_constant_speed = out.constant_speed_time && e.t_start < *out.constant_speed_time;
    if (path && thickness) ev.x_layer = path->front_x(e.t_peak) - *thickness;
    out.events.push_back(std::move(ev));
  }

  const std::optional<ClusterContext> ctx = cluster_context(dump, path, params, out.notes);
  if (ctx) {
    SkipCounts skipped;
    for (EventAnalysis& ev : out.events) event_clusters(*ctx, ev, skipped);
    out.clusters_computed = true;
    if (skipped.no_table > 0) {
      out.notes.push_back(std::to_string(skipped.no_table) +
                          " contact frame(s) inside events name particles that the nearest "
                          "particle frame lacks: left out of the jammed-cluster search");
    }
    if (skipped.no_gap > 0) {
      out.notes.push_back(std::to_string(skipped.no_gap) +
                          " contact frame(s) inside events have the blade at or below the base "
                          "top: left out of the jammed-cluster search");
    }
  }
  return out;
}

}  // namespace jam::jamming
