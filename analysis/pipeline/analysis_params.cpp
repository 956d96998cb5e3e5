#include "analysis/pipeline/analysis_params.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "sim/schema/errors.hpp"

namespace jam::pipeline {

using nlohmann::json;

namespace {

// The table: each parameter's key, flag, help and data-derived default, bound to its field
// of one AnalysisParams. Everything else (the echo, the reader, the kinds and the defaults
// of parameter_specs) is read off the field's type.
using Target = std::variant<double*, std::optional<double>*, bool*, std::size_t*, std::int64_t*,
                            signal::NoiseEstimate*, jamming::Signal*, jam_layer::WindowMode*>;
struct Field {
  const char* key;
  const char* flag;
  const char* help;
  Target target;
  const char* derived = nullptr;  // what the default is when the data decide it
};

std::vector<Field> fields(AnalysisParams& p) {
  signal::JamEventParams& e = p.events;
  network::JamClusterParams& c = p.clusters;
  layer::LayerParams& l = p.layer;
  jam_layer::CorrelationParams& r = p.correlation;
  return {
      {"signal", "--signal",
       "force signal: base_force_z (-F_z, the push on the base) or blade_force_x (-F_x, the push on the blade)",
       &p.signal},
      {"signal_sign", "--signal-sign",
       "1: the dump stores the force of the particles on the wall (the schema); -1: the wall's force on the "
       "particles",
       &p.signal_sign},
      {"events.baseline_span", "--baseline-span", "rolling-median baseline window [s]", &e.baseline_span},
      {"events.refine_baseline", "--refine-baseline",
       "second pass with the events left out of baseline and noise (true/false)", &e.refine_baseline},
      {"events.noise_estimate", "--noise-estimate",
       "noise sigma from residual_mad (MAD of force - baseline) or difference_mad (MAD of differences / sqrt 2)",
       &e.noise_estimate},
      {"events.noise", "--noise", "noise sigma [N], replaces the estimate", &e.noise,
       "the estimate (--noise-estimate)"},
      {"events.height_sigmas", "--height-sigma", "minimum peak height above the baseline, in noise sigmas",
       &e.height_sigmas},
      {"events.min_height", "--min-height", "minimum peak height above the baseline [N], replaces --height-sigma",
       &e.min_height, "height_sigmas x noise"},
      {"events.prominence_sigmas", "--prominence-sigma", "minimum peak prominence, in noise sigmas",
       &e.prominence_sigmas},
      {"events.min_prominence", "--min-prominence", "minimum peak prominence [N], replaces --prominence-sigma",
       &e.min_prominence, "prominence_sigmas x noise"},
      {"events.edge_sigmas", "--edge-sigma", "event edges: where force - baseline crosses this many noise sigmas",
       &e.edge_sigmas},
      {"events.edge_threshold", "--edge-threshold",
       "event edges at this force above the baseline [N], replaces --edge-sigma", &e.edge_threshold,
       "edge_sigmas x noise"},
      {"events.merge_gap", "--merge-gap", "spans closer than this are one event [s]", &e.merge_gap,
       "max(1 ms, 3 samples)"},
      {"events.short_long_boundary", "--short-long-boundary", "events at least this long are long jams [s]",
       &e.long_min_duration},
      {"clusters.strong_factor", "--strong-factor",
       "strong contact: |f| above this times the frame's mean particle-particle |f|", &c.strong_factor},
      {"clusters.strong_force", "--strong-force", "strong contact: |f| above this [N], replaces --strong-factor",
       &c.strong_force, "strong_factor x mean |f|"},
      {"clusters.length_scale", "--length-scale", "L of the region under the blade edge [m]", &c.length_scale,
       "the largest diameter in the frame"},
      {"clusters.x_margin", "--x-margin", "region beyond the blade's front and rear faces, in L", &c.x_margin},
      {"clusters.z_margin", "--z-margin", "region above the blade's bottom face and below the base top, in L",
       &c.z_margin},
      {"clusters.blade_id", "--blade-wall-id", "wall id of the blade in /contacts/pair", &c.blade_id},
      {"clusters.base_id", "--base-wall-id", "wall id of the base in /contacts/pair", &c.base_id},
      {"clusters.min_jaccard", "--min-jaccard",
       "same jam across frames: Jaccard index of the particle ids at least this", &c.min_jaccard},
      {"clusters.persistent_fraction", "--persistent-fraction",
       "persistent: jammed in at least this fraction of the event's frames", &c.persistent_fraction},
      {"clusters.min_persistent_frames", "--min-persistent-frames",
       "persistent needs an event of at least this many contact frames", &c.min_persistent_frames},
      {"layer.x_min", "--layer-x-min", "start of the layer region along x [m]", &l.x_min,
       "/parameters layer_x_min"},
      {"layer.x_max", "--layer-x-max", "end of the layer region along x [m]", &l.x_max, "/parameters layer_x_max"},
      {"layer.height_cut", "--height-cut", "layer particles: lowest point below base top + this [m]",
       &l.height_cut, "the gap height"},
      {"layer.pixel_size", "--pixel-size", "pixel of the coverage image [m]", &l.pixel_size,
       "D10 of the layer / 25"},
      {"layer.profile_bin", "--profile-bin", "x bins of layer_profile.csv [m]", &l.profile_bin,
       "D90 of the heap"},
      {"layer.measure_pixel", "--measure-pixel", "sampling pixel of the packing field and the surface map [m]",
       &l.measure_pixel, "D10 of the layer / 16"},
      {"layer.packing_cell", "--packing-cell", "side of a cell of the packing-fraction field [m]", &l.packing_cell,
       "2 x D90 of the heap"},
      {"layer.packing_height", "--packing-height", "the packing field counts volume up to this above the base top [m]",
       &l.packing_height, "the layer's height cut"},
      {"layer.frame", "--layer-frame", "particle frame judged as the layer (-1: the last)", &l.frame},
      {"correlation.window_mode", "--window-mode",
       "layer held responsible for a jam: footprint ([x_front(t_start) - th, x_front(t_end)]) or after_peak "
       "([x_layer, x_layer + --jam-window])",
       &r.mode},
      {"correlation.window", "--jam-window",
       "after_peak: least layer length after each jam's x_layer tested for emptiness [m]", &r.window,
       "2 D90 of the heap"},
      {"correlation.permutations", "--permutations", "random placements of the jam windows for the p-value",
       &r.permutations},
      {"correlation.seed", "--correlation-seed", "seed of those placements", &r.seed},
  };
}

// The words of each choice type, in the order the help lists them.
template <class T>
std::vector<std::string> words() {
  if constexpr (std::is_same_v<T, signal::NoiseEstimate>) {
    return {"residual_mad", "difference_mad"};
  } else if constexpr (std::is_same_v<T, jamming::Signal>) {
    return {"base_force_z", "blade_force_x"};
  } else if constexpr (std::is_same_v<T, jam_layer::WindowMode>) {
    return {"footprint", "after_peak"};
  } else {
    return {};
  }
}

std::string word_of(signal::NoiseEstimate n) {
  return n == signal::NoiseEstimate::difference_mad ? "difference_mad" : "residual_mad";
}
std::string word_of(jamming::Signal s) { return std::string(jamming::to_string(s)); }
std::string word_of(jam_layer::WindowMode m) { return std::string(jam_layer::to_string(m)); }

template <class T>
constexpr bool is_choice = std::is_same_v<T, signal::NoiseEstimate> || std::is_same_v<T, jamming::Signal> ||
                           std::is_same_v<T, jam_layer::WindowMode>;

json value_of(const Target& t) {
  return std::visit(
      [](auto* v) -> json {
        using T = std::remove_pointer_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::optional<double>>) {
          return *v ? json(**v) : json(nullptr);
        } else if constexpr (is_choice<T>) {
          return word_of(*v);
        } else {
          return json(*v);
        }
      },
      t);
}

std::string json_type(const json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number_integer()) return "an integer";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  return "a table";
}

std::string quoted_list(const std::vector<std::string>& w) {
  std::string out;
  for (std::size_t i = 0; i < w.size(); ++i)
    out += (i == 0 ? "" : i + 1 == w.size() ? " or " : ", ") + ("\"" + w[i] + "\"");
  return out;
}

// Sets one field from v, or returns what was expected.
std::optional<std::string> assign(const Target& t, const json& v) {
  return std::visit(
      [&](auto* f) -> std::optional<std::string> {
        using T = std::remove_pointer_t<decltype(f)>;
        if constexpr (std::is_same_v<T, double>) {
          if (!v.is_number()) return "a number";
          *f = v.get<double>();
        } else if constexpr (std::is_same_v<T, std::optional<double>>) {
          if (v.is_null()) {
            f->reset();
          } else {
            if (!v.is_number()) return "a number (or null for the data-derived default)";
            *f = v.get<double>();
          }
        } else if constexpr (std::is_same_v<T, bool>) {
          if (!v.is_boolean()) return "a boolean";
          *f = v.get<bool>();
        } else if constexpr (std::is_same_v<T, std::size_t>) {
          if (!v.is_number_integer() || v.get<std::int64_t>() < 0) return "an integer >= 0";
          *f = static_cast<std::size_t>(v.get<std::int64_t>());
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          if (!v.is_number_integer()) return "an integer";
          *f = v.get<std::int64_t>();
        } else {
          const std::string s = v.is_string() ? v.get<std::string>() : "";
          bool found = false;
          for (const std::string& w : words<T>()) found = found || w == s;
          if (!found) return quoted_list(words<T>());
          if constexpr (std::is_same_v<T, signal::NoiseEstimate>) {
            *f = s == "difference_mad" ? signal::NoiseEstimate::difference_mad : signal::NoiseEstimate::residual_mad;
          } else if constexpr (std::is_same_v<T, jamming::Signal>) {
            *f = jamming::parse_signal(s);
          } else {
            *f = jam_layer::parse_window_mode(s);
          }
        }
        return std::nullopt;
      },
      t);
}

ParamSpec spec_of(const Field& f) {
  ParamSpec s;
  s.key = f.key;
  s.flag = f.flag;
  s.help = f.help;
  s.derived = f.derived ? f.derived : "";
  s.default_value = value_of(f.target);
  std::visit(
      [&](auto* v) {
        using T = std::remove_pointer_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) {
          s.kind = ParamKind::number;
        } else if constexpr (std::is_same_v<T, std::optional<double>>) {
          s.kind = ParamKind::number;
          s.optional = true;
        } else if constexpr (std::is_same_v<T, bool>) {
          s.kind = ParamKind::boolean;
        } else if constexpr (std::is_same_v<T, std::size_t> || std::is_same_v<T, std::int64_t>) {
          s.kind = ParamKind::integer;
        } else {
          s.kind = ParamKind::choice;
          s.choices = words<T>();
        }
      },
      f.target);
  return s;
}

void apply_object(std::vector<Field>& table, const json& j, const std::string& prefix, const std::string& source) {
  for (const auto& [name, v] : j.items()) {
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    if (v.is_object()) {
      bool section = false;
      for (const Field& f : table) section = section || std::string(f.key).rfind(key + ".", 0) == 0;
      if (!section) {
        throw ConfigError(source, key, "unknown table; expected [events], [clusters], [layer] or [correlation]");
      }
      apply_object(table, v, key, source);
      continue;
    }
    const auto it = std::find_if(table.begin(), table.end(), [&](const Field& f) { return key == f.key; });
    if (it == table.end()) {
      std::string known;
      for (const Field& f : table) {
        const std::string k = f.key;
        if (k.rfind(prefix.empty() ? "" : prefix + ".", 0) == 0) known += (known.empty() ? "" : ", ") + k;
      }
      throw ConfigError(source, key, "unknown key; expected one of " + known);
    }
    if (const auto expected = assign(it->target, v)) {
      throw ConfigError(source, key,
                        "expected " + *expected + ", got " + json_type(v) + (v.is_primitive() ? " (" + v.dump() + ")" : ""));
    }
  }
}

}  // namespace

const std::vector<ParamSpec>& parameter_specs() {
  static const std::vector<ParamSpec> specs = [] {
    AnalysisParams defaults;
    std::vector<ParamSpec> out;
    for (const Field& f : fields(defaults)) out.push_back(spec_of(f));
    return out;
  }();
  return specs;
}

json parameter_value(const ParamSpec& spec, const std::string& text) {
  const char* b = text.data();
  const char* e = text.data() + text.size();
  auto bad = [&](const std::string& what) -> json {
    throw std::invalid_argument("expected " + what + ", got '" + text + "'");
  };
  switch (spec.kind) {
    case ParamKind::number: {
      double v = 0.0;
      const auto r = std::from_chars(b, e, v);
      if (r.ec != std::errc() || r.ptr != e) return bad("a number");
      return v;
    }
    case ParamKind::integer: {
      std::int64_t v = 0;
      const auto r = std::from_chars(b, e, v);
      if (r.ec != std::errc() || r.ptr != e) return bad("an integer");
      return v;
    }
    case ParamKind::boolean:
      if (text == "true" || text == "1" || text == "on" || text == "yes") return true;
      if (text == "false" || text == "0" || text == "off" || text == "no") return false;
      return bad("true or false");
    case ParamKind::choice:
      break;
  }
  return text;  // the word itself: apply_parameters names the accepted ones
}

json parameters_json(const AnalysisParams& params) {
  AnalysisParams copy = params;
  json j = json::object();
  for (const Field& f : fields(copy)) at_path(j, f.key) = value_of(f.target);
  return j;
}

void apply_parameters(AnalysisParams& params, const json& j, const std::string& source) {
  if (j.is_null()) return;
  if (!j.is_object()) throw ConfigError(source, "(top level)", "expected a table of parameters");
  AnalysisParams next = params;
  std::vector<Field> table = fields(next);
  apply_object(table, j, "", source);
  if (const auto problems = check_params(next); !problems.empty()) {
    const std::string& p = problems.front();
    const std::size_t colon = p.find(": ");
    throw ConfigError(source, p.substr(0, colon), p.substr(colon + 2));
  }
  const bool required = params.require_signal;
  params = next;
  params.require_signal = required;
}

std::vector<std::string> check_params(const AnalysisParams& params) {
  std::vector<std::string> problems = jamming::check_params(params);
  auto need = [&](bool ok, const char* key, const char* rule) {
    if (!ok) problems.push_back(std::string(key) + ": " + rule);
  };
  auto positive = [&](double v, const char* key) {
    need(std::isfinite(v) && v > 0.0, key, "must be a finite number > 0");
  };
  const layer::LayerParams& l = params.layer;
  if (l.x_min) need(std::isfinite(*l.x_min), "layer.x_min", "must be a finite number");
  if (l.x_max) need(std::isfinite(*l.x_max), "layer.x_max", "must be a finite number");
  if (l.x_min && l.x_max) need(*l.x_min < *l.x_max, "layer.x_max", "must be above layer.x_min");
  if (l.height_cut) positive(*l.height_cut, "layer.height_cut");
  if (l.pixel_size) positive(*l.pixel_size, "layer.pixel_size");
  if (l.profile_bin) positive(*l.profile_bin, "layer.profile_bin");
  if (l.measure_pixel) positive(*l.measure_pixel, "layer.measure_pixel");
  if (l.packing_cell) positive(*l.packing_cell, "layer.packing_cell");
  if (l.packing_height) positive(*l.packing_height, "layer.packing_height");
  need(l.frame >= -1, "layer.frame", "must be a frame index >= 0, or -1 for the last");
  if (params.correlation.window) positive(*params.correlation.window, "correlation.window");
  need(params.correlation.permutations <= 10'000'000, "correlation.permutations", "must be <= 1e7");
  return problems;
}

json& at_path(json& j, const std::string& key) {
  json* cur = &j;
  std::size_t from = 0;
  while (true) {
    const std::size_t dot = key.find('.', from);
    cur = &(*cur)[key.substr(from, dot == std::string::npos ? std::string::npos : dot - from)];
    if (dot == std::string::npos) return *cur;
    from = dot + 1;
  }
}

const json* find_path(const json& j, const std::string& key) {
  const json* cur = &j;
  std::size_t from = 0;
  while (true) {
    const std::size_t dot = key.find('.', from);
    const std::string part = key.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
    if (!cur->is_object() || !cur->contains(part)) return nullptr;
    cur = &(*cur)[part];
    if (dot == std::string::npos) return cur;
    from = dot + 1;
  }
}

}  // namespace jam::pipeline
