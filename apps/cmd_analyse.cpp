// jamscope analyse: jamming events, their classes and the jammed particles of
// one dump (the pipeline is analysis/jamming; this file maps the command line
// and the TOML config onto its parameters and reports).
//
// Precedence: library defaults < config file < command line. Both sources go
// through jamming::apply_parameters with the keys of summary.json's
// "parameters" section, so a key means the same everywhere and every problem
// is reported with the source that set it.
#include <toml++/toml.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/jamming/analysis_outputs.hpp"
#include "apps/commands.hpp"
#include "sim/schema/errors.hpp"

namespace jam::app {

namespace {

using nlohmann::json;

enum class Kind { number, integer, boolean, text };

struct Flag {
  const char* flag;
  const char* key;  // in summary.json "parameters" and the config
  Kind kind;
  const char* help;
  const char* derived = nullptr;  // what the default is when the data decide it
};

// Every parameter of the pipeline, with its option and its config key.
constexpr Flag k_flags[] = {
    {"--signal", "signal", Kind::text,
     "force signal: base_force_z (-F_z, the push on the base) or blade_force_x (-F_x, the push "
     "on the blade)"},
    {"--signal-sign", "signal_sign", Kind::integer,
     "1: the dump stores the force of the particles on the wall (the schema); -1: the wall's force on the "
     "particles"},
    {"--baseline-span", "events.baseline_span", Kind::number, "rolling-median baseline window [s]"},
    {"--refine-baseline", "events.refine_baseline", Kind::boolean,
     "second pass with the events left out of baseline and noise (true/false)"},
    {"--noise-estimate", "events.noise_estimate", Kind::text,
     "noise sigma from residual_mad (MAD of force - baseline) or difference_mad (MAD of "
     "differences / sqrt 2)"},
    {"--noise", "events.noise", Kind::number, "noise sigma [N], replaces the estimate", "the estimate (--noise-estimate)"},
    {"--height-sigma", "events.height_sigmas", Kind::number,
     "minimum peak height above the baseline, in noise sigmas"},
    {"--min-height", "events.min_height", Kind::number,
     "minimum peak height above the baseline [N], replaces --height-sigma",
     "height_sigmas x noise"},
    {"--prominence-sigma", "events.prominence_sigmas", Kind::number,
     "minimum peak prominence, in noise sigmas"},
    {"--min-prominence", "events.min_prominence", Kind::number,
     "minimum peak prominence [N], replaces --prominence-sigma",
     "prominence_sigmas x noise"},
    {"--edge-sigma", "events.edge_sigmas", Kind::number,
     "event edges: where force - baseline crosses this many noise sigmas"},
    {"--edge-threshold", "events.edge_threshold", Kind::number,
     "event edges at this force above the baseline [N], replaces --edge-sigma",
     "edge_sigmas x noise"},
    {"--merge-gap", "events.merge_gap", Kind::number,
     "spans closer than this are one event [s]",
     "max(1 ms, 3 samples)"},
    {"--short-long-boundary", "events.short_long_boundary", Kind::number,
     "events at least this long are long jams [s]"},
    {"--strong-factor", "clusters.strong_factor", Kind::number,
     "strong contact: |f| above this times the frame's mean particle-particle |f|"},
    {"--strong-force", "clusters.strong_force", Kind::number,
     "strong contact: |f| above this [N], replaces --strong-factor",
     "strong_factor x mean |f|"},
    {"--length-scale", "clusters.length_scale", Kind::number,
     "L of the region under the blade edge [m]",
     "the largest diameter in the frame"},
    {"--x-margin", "clusters.x_margin", Kind::number,
     "region beyond the blade's front and rear faces, in L"},
    {"--z-margin", "clusters.z_margin", Kind::number,
     "region above the blade's bottom face and below the base top, in L"},
    {"--blade-wall-id", "clusters.blade_id", Kind::integer, "wall id of the blade in /contacts/pair"},
    {"--base-wall-id", "clusters.base_id", Kind::integer, "wall id of the base in /contacts/pair"},
    {"--min-jaccard", "clusters.min_jaccard", Kind::number,
     "same jam across frames: Jaccard index of the particle ids at least this"},
    {"--persistent-fraction", "clusters.persistent_fraction", Kind::number,
     "persistent: jammed in at least this fraction of the event's frames"},
    {"--min-persistent-frames", "clusters.min_persistent_frames", Kind::integer,
     "persistent needs an event of at least this many contact frames"},
    {"--layer-x-min", "layer.x_min", Kind::number, "start of the layer region along x [m]",
     "/parameters layer_x_min"},
    {"--layer-x-max", "layer.x_max", Kind::number, "end of the layer region along x [m]",
     "/parameters layer_x_max"},
    {"--height-cut", "layer.height_cut", Kind::number,
     "layer particles: lowest point below base top + this [m]", "the gap height"},
    {"--pixel-size", "layer.pixel_size", Kind::number, "pixel of the coverage image [m]",
     "D10 of the layer / 25"},
    {"--profile-bin", "layer.profile_bin", Kind::number, "x bins of layer_profile.csv [m]",
     "D90 of the heap"},
    {"--layer-frame", "layer.frame", Kind::integer, "particle frame judged as the layer (-1: the last)"},
    {"--window-mode", "correlation.window_mode", Kind::text,
     "layer held responsible for a jam: footprint ([x_front(t_start) - th, x_front(t_end)]) or "
     "after_peak ([x_layer, x_layer + --jam-window])"},
    {"--jam-window", "correlation.window", Kind::number,
     "after_peak: least layer length after each jam's x_layer tested for emptiness [m]", "2 D90 of the heap"},
    {"--permutations", "correlation.permutations", Kind::integer,
     "random placements of the jam windows for the p-value"},
    {"--correlation-seed", "correlation.seed", Kind::integer, "seed of those placements"},
};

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

// A command-line value as JSON of its kind; ConfigError naming the option otherwise.
json flag_value(const Flag& f, const std::string& text) {
  const char* b = text.data();
  const char* e = text.data() + text.size();
  auto bad = [&](const char* what) -> json {
    throw ConfigError("command line", f.flag, std::string("expected ") + what + ", got '" + text + "'");
  };
  switch (f.kind) {
    case Kind::number: {
      double v = 0.0;
      const auto r = std::from_chars(b, e, v);
      if (r.ec != std::errc() || r.ptr != e) return bad("a number");
      return v;
    }
    case Kind::integer: {
      std::int64_t v = 0;
      const auto r = std::from_chars(b, e, v);
      if (r.ec != std::errc() || r.ptr != e) return bad("an integer");
      return v;
    }
    case Kind::boolean:
      if (text == "true" || text == "1" || text == "on" || text == "yes") return true;
      if (text == "false" || text == "0" || text == "off" || text == "no") return false;
      return bad("true or false");
    case Kind::text:
      break;
  }
  return text;
}

// TOML -> JSON, keeping types: the parameters reader sees one format.
json toml_to_json(const toml::node& n, const std::string& file, const std::string& key) {
  if (const auto* t = n.as_table()) {
    json out = json::object();
    for (const auto& [k, v] : *t) {
      const std::string sub = key.empty() ? std::string(k.str()) : key + "." + std::string(k.str());
      out[std::string(k.str())] = toml_to_json(v, file, sub);
    }
    return out;
  }
  if (const auto* a = n.as_array()) {
    json out = json::array();
    for (std::size_t i = 0; i < a->size(); ++i)
      out.push_back(toml_to_json(*a->get(i), file, key + "[" + std::to_string(i) + "]"));
    return out;
  }
  if (const auto* s = n.as_string()) return s->get();
  if (const auto* i = n.as_integer()) return i->get();
  if (const auto* f = n.as_floating_point()) {
    if (!std::isfinite(f->get())) throw ConfigError(file, key, "expected a finite number");
    return f->get();
  }
  if (const auto* bo = n.as_boolean()) return bo->get();
  throw ConfigError(file, key, "expected a number, boolean or string, got a date or time");
}

json load_config(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path)) throw IoError(path + ": cannot open the config file");
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return toml_to_json(toml::parse(text.str(), path), path, "");
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw ConfigError(path, "line " + std::to_string(where.line) + ", column " + std::to_string(where.column),
                      std::string(e.description()));
  }
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void report(const jamming::AnalyseRun& run, const std::string& dump) {
  const jamming::JammingAnalysis& a = run.analysis;
  std::cout << "jamscope analyse: " << dump << ": ";
  if (!a.signal_available) {
    std::cout << "no force signal, no events\n";
  } else {
    std::cout << a.events.size() << " events on " << jamming::to_string(a.params.signal) << " ("
              << a.count(signal::JamClass::short_jam) << " short, "
              << a.count(signal::JamClass::long_jam) << " long), noise sigma "
              << fixed(a.settings.noise * 1e3, 3) << " mN\n";
    if (!a.events.empty()) {
      std::printf("  %5s  %-5s  %10s  %13s  %9s  %12s  %s\n", "event", "class", "t_peak [s]",
                  "duration [ms]", "peak [mN]", "x_layer [mm]", "jammed particles (ids)");
    }
    for (std::size_t i = 0; i < a.events.size(); ++i) {
      const auto& ev = a.events[i];
      std::string clusters = "not computed";
      if (ev.clusters) {
        clusters = ev.clusters->empty() ? "none" : "";
        for (const auto& c : *ev.clusters) {
          std::string ids;
          for (auto id : c.particle_ids) {
            if (!ids.empty()) ids += ' ';
            ids += std::to_string(id);
          }
          if (!clusters.empty()) clusters += "; ";
          clusters += ids;
          if (c.persistent) clusters += " (persistent)";
        }
      }
      std::printf("  %5zu  %-5s  %10.5f  %13.2f  %9.3f  %12s  %s\n", i,
                  std::string(signal::to_string(ev.event.jam_class)).c_str(), ev.event.t_peak,
                  ev.event.duration * 1e3, ev.event.peak_force * 1e3,
                  ev.x_layer ? fixed(*ev.x_layer * 1e3, 4).c_str() : "-", clusters.c_str());
    }
  }
  if (const auto& l = run.layer.layer) {
    std::printf("  layer x = [%.3f, %.3f] mm x %.3f mm: %zu particles, empty %.2f %% (image, %d x %d px of %.2f um) "
                "%.2f %% (exact), %zu patches, phi %.1f um\n",
                l->region.x_min * 1e3, l->region.x_max * 1e3, l->region.width * 1e3, l->particle_count,
                100.0 * l->patches.empty_fraction, l->raster.nx, l->raster.ny, l->raster.dx * 1e6,
                100.0 * l->exact.empty_fraction, l->patches.patches.size(), l->phi * 1e6);
    auto um = [](const std::optional<double>& v) { return v ? fixed(*v * 1e6, 1) : std::string("-"); };
    std::printf("  sizes  layer D10/D50/D90/max %s/%s/%s/%s um, heap D50/D90 %s/%s um\n", um(l->d10).c_str(),
                um(l->d50).c_str(), um(l->d90).c_str(), um(l->d_max).c_str(), um(l->heap_d50).c_str(),
                um(l->heap_d90).c_str());
  }
  if (const auto& c = run.layer.correlation) {
    std::printf("  jams vs layer: %zu jams on the layer; empty %.1f %% after them vs %.1f %% elsewhere, p = %.4f\n",
                c->windows, 100.0 * c->empty_inside, 100.0 * c->empty_outside, c->p_value);
  }
  for (const auto& n : a.notes) std::cout << "  note: " << n << "\n";
  for (const auto& n : run.layer.notes) std::cout << "  note: layer: " << n << "\n";
  std::cout << "wrote " << run.files.summary.string() << ", " << run.files.events.filename().string()
            << ", " << run.files.clusters.filename().string();
  if (!run.files.signal_table.empty()) std::cout << ", " << run.files.signal_table.filename().string();
  if (!run.files.signal_plot.empty()) std::cout << ", " << run.files.signal_plot.filename().string();
  for (const auto* f : {&run.files.patches, &run.files.layer_profile, &run.files.layer_columns, &run.files.size_classes, &run.files.layer_mask, &run.files.layer_plot,
                        &run.files.patches_plot, &run.files.strip_plot, &run.files.cluster_plot})
    if (!f->empty()) std::cout << ", " << f->filename().string();
  std::cout << " (read and analysed in " << fixed(run.read_and_analyse_seconds, 2) << " s, written in "
            << fixed(run.write_seconds, 2) << " s)\n";
}

}  // namespace

void add_analyse_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "analyse",
      "Find jamming events (force peaks), class them short or long, name the jammed particles, and judge the "
      "spread layer (empty patches, exact coverage, phi, sizes) and where the jams sit in it");
  const json defaults = jamming::parameters_json(jamming::AnalysisParams{});
  cmd->footer(
      "Examples:\n"
      "  jamscope analyse run1/dump.h5 --out run1/analysis\n"
      "  jamscope analyse run1/dump.h5 --out blade --signal blade_force_x --short-long-boundary 8e-3\n"
      "  jamscope analyse run1/dump.h5 --out strict --config analyse.toml --prominence-sigma 8\n"
      "  jamscope analyse run1/dump.h5 --out layer --layer-x-min 2e-3 --layer-x-max 6e-3 --pixel-size 2e-6\n"
      "Writes OUT/summary.json, events.csv, clusters.csv, patches.csv, layer_profile.csv, size_classes.csv,\n"
      "signal.png, layer.png, patches.png, layer_strip.png and layer_render.png (docs/analysis.md).\n"
      "Config (TOML) keys are those of summary.json \"parameters\": top-level signal, tables\n"
      "[events], [clusters], [layer] and [correlation], e.g.\n"
      "  signal = \"blade_force_x\"\n"
      "  [events]\n"
      "  short_long_boundary = 5e-3\n"
      "  prominence_sigmas = 6\n"
      "The command line wins over the config. All values SI (s, N, m); 'from the data' defaults\n"
      "scale with the measured noise sigma and sampling interval.");
  auto dump = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto config = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  cmd->add_option("dump", *dump, "the dump to analyse (HDF5, dump schema v1)")->required();
  cmd->add_option("--out", *out, "output folder (created when missing)")->required();
  cmd->add_option("--config", *config, "parameters file (TOML; keys as in summary.json \"parameters\")");
  cmd->add_flag("--quiet", *quiet, "no report on stdout");

  auto values = std::make_shared<std::vector<std::string>>(std::size(k_flags));
  std::vector<CLI::Option*> options;
  for (std::size_t i = 0; i < std::size(k_flags); ++i) {
    const Flag& f = k_flags[i];
    const json* d = find_path(defaults, f.key);
    const std::string def = (d == nullptr || d->is_null()) ? (f.derived ? f.derived : "from the data") : d->dump();
    auto* o = cmd->add_option(f.flag, (*values)[i], std::string(f.help) + " (default: " + def + "; config: " + f.key + ")");
    o->type_name(f.kind == Kind::number    ? "NUMBER"
                 : f.kind == Kind::integer ? "INT"
                 : f.kind == Kind::boolean ? "BOOL"
                                           : "TEXT");
    options.push_back(o);
  }

  cmd->callback([=] {
    jamming::AnalysisParams params;
    json invocation = {{"dump", *dump}, {"out", *out}, {"config", nullptr}, {"command_line", json::object()}};
    if (!config->empty()) {
      const json from_file = load_config(*config);
      jamming::apply_parameters(params, from_file, *config);
      if (from_file.contains("signal")) params.require_signal = true;
      invocation["config"] = *config;
      invocation["config_values"] = from_file;
    }
    json from_cli = json::object();
    for (std::size_t i = 0; i < options.size(); ++i) {
      if (options[i]->count() == 0) continue;
      const json v = flag_value(k_flags[i], (*values)[i]);
      at_path(from_cli, k_flags[i].key) = v;
      invocation["command_line"][k_flags[i].flag] = v;
    }
    try {
      jamming::apply_parameters(params, from_cli, "command line");
    } catch (const ConfigError& e) {
      // Name the option the user typed, not only its config key.
      const std::string prefix = e.file() + ": " + e.key() + ": ";
      const std::string problem = std::string(e.what()).substr(prefix.size());
      for (const Flag& f : k_flags) {
        if (e.key() == f.key) throw ConfigError(e.file(), std::string(f.flag) + " (" + f.key + ")", problem);
      }
      throw;
    }
    if (from_cli.contains("signal")) params.require_signal = true;

    jamming::OutputOptions opt;
    opt.invocation = invocation;
    const jamming::AnalyseRun run = jamming::analyse_to_directory(*dump, *out, params, opt);
    if (!*quiet) report(run, *dump);
  });
}

}  // namespace jam::app
