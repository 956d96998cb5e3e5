// jamscope analyse: jamming events, their classes and the jammed particles of
// one dump (the pipeline is analysis/pipeline; this file maps the command line
// and the TOML config onto its parameters and reports).
//
// Precedence: library defaults < config file < command line. Both sources go
// through pipeline::apply_parameters with the keys of summary.json's
// "parameters" section, so a key means the same everywhere and every problem
// is reported with the source that set it.
#include <toml++/toml.h>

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

#include "analysis/pipeline/analysis_outputs.hpp"
#include "analysis/pipeline/analysis_params.hpp"
#include "apps/commands.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::app {

namespace {

using nlohmann::json;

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

using schema::fixed;

void report(const pipeline::AnalyseRun& run, const std::string& dump) {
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
  for (const auto* f : {&run.files.patches, &run.files.layer_profile, &run.files.layer_columns, &run.files.size_classes,
                        &run.files.layer_mask, &run.files.packing, &run.files.surface_profile, &run.files.depth_spectrum,
                        &run.files.segregation, &run.files.class_ratio, &run.files.laguerre, &run.files.layer_plot,
                        &run.files.patches_plot, &run.files.quality_plot, &run.files.layer_render, &run.files.strip_plot,
                        &run.files.cluster_plot})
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

  // One option per entry of the parameter registry (analysis/pipeline/analysis_params.hpp).
  const std::vector<pipeline::ParamSpec>& specs = pipeline::parameter_specs();
  auto values = std::make_shared<std::vector<std::string>>(specs.size());
  std::vector<CLI::Option*> options;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const pipeline::ParamSpec& f = specs[i];
    const std::string def = f.default_value.is_null() ? (f.derived.empty() ? "from the data" : f.derived)
                                                      : f.default_value.dump();
    auto* o = cmd->add_option(f.flag, (*values)[i], f.help + " (default: " + def + "; config: " + f.key + ")");
    o->type_name(f.kind == pipeline::ParamKind::number    ? "NUMBER"
                 : f.kind == pipeline::ParamKind::integer ? "INT"
                 : f.kind == pipeline::ParamKind::boolean ? "BOOL"
                                                          : "TEXT");
    options.push_back(o);
  }

  cmd->callback([=] {
    pipeline::AnalysisParams params;
    json invocation = {{"dump", *dump}, {"out", *out}, {"config", nullptr}, {"command_line", json::object()}};
    if (!config->empty()) {
      const json from_file = load_config(*config);
      pipeline::apply_parameters(params, from_file, *config);
      if (from_file.contains("signal")) params.require_signal = true;
      invocation["config"] = *config;
      invocation["config_values"] = from_file;
    }
    json from_cli = json::object();
    for (std::size_t i = 0; i < options.size(); ++i) {
      if (options[i]->count() == 0) continue;
      const pipeline::ParamSpec& f = pipeline::parameter_specs()[i];
      json v;
      try {
        v = pipeline::parameter_value(f, (*values)[i]);
      } catch (const std::invalid_argument& e) {
        throw ConfigError("command line", f.flag, e.what());
      }
      pipeline::at_path(from_cli, f.key) = v;
      invocation["command_line"][f.flag] = v;
    }
    try {
      pipeline::apply_parameters(params, from_cli, "command line");
    } catch (const ConfigError& e) {
      // Name the option the user typed, not only its config key.
      const std::string prefix = e.file() + ": " + e.key() + ": ";
      const std::string problem = std::string(e.what()).substr(prefix.size());
      for (const pipeline::ParamSpec& f : pipeline::parameter_specs()) {
        if (e.key() == f.key) throw ConfigError(e.file(), f.flag + " (" + f.key + ")", problem);
      }
      throw;
    }
    if (from_cli.contains("signal")) params.require_signal = true;

    pipeline::OutputOptions opt;
    opt.invocation = invocation;
    const pipeline::AnalyseRun run = pipeline::analyse_to_directory(*dump, *out, params, opt);
    if (!*quiet) report(run, *dump);
  });
}

}  // namespace jam::app
