#include "analysis/pool/pool_inputs.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "analysis/formats/case_record.hpp"
#include "analysis/signal/constant_speed.hpp"
#include "analysis/formats/numeric_csv.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::pool {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using schema::kNaN;
constexpr const char* summary_schema = "jamscope.summary/1";

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw IoError(p.string() + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Typed access to summary.json, every miss named "<file>: <key>: expected ...".
struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& key, const std::string& expected, const json& got) const {
    throw IoError(file + ": " + key + ": expected " + expected + ", got " +
                  (got.is_null() ? std::string("null") : got.dump().substr(0, 60)));
  }
  const json& at(const json& j, const std::string& key, const std::string& path) const {
    if (!j.is_object() || !j.contains(key)) throw IoError(file + ": " + path + ": missing");
    return j[key];
  }
  const json& object(const json& j, const std::string& key, const std::string& path) const {
    const json& v = at(j, key, path);
    if (!v.is_object()) fail(path, "a table", v);
    return v;
  }
  double number(const json& j, const std::string& key, const std::string& path) const {
    const json& v = at(j, key, path);
    if (!v.is_number() || !std::isfinite(v.get<double>())) fail(path, "a finite number", v);
    return v.get<double>();
  }
  std::optional<double> number_or_null(const json& j, const std::string& key, const std::string& path) const {
    if (!j.is_object() || !j.contains(key) || j[key].is_null()) return std::nullopt;
    return number(j, key, path);
  }
  std::size_t count(const json& j, const std::string& key, const std::string& path) const {
    const json& v = at(j, key, path);
    if (!v.is_number_integer() || v.get<std::int64_t>() < 0) fail(path, "an integer >= 0", v);
    return static_cast<std::size_t>(v.get<std::int64_t>());
  }
};

// layer.measures and layer.patch_statistics, where the summary has them (from issue 31 on).
LayerQuality read_quality(const Reader& rd, const json& layer) {
  LayerQuality q;
  if (layer.contains("measures") && layer["measures"].is_object()) {
    const json& m = layer["measures"];
    if (m.contains("packing") && m["packing"].is_object()) {
      q.packing_mean = rd.number_or_null(m["packing"], "mean", "layer.measures.packing.mean");
      q.packing_cv = rd.number_or_null(m["packing"], "cv", "layer.measures.packing.cv");
    }
    if (m.contains("surface") && m["surface"].is_object()) {
      q.sa = rd.number_or_null(m["surface"], "sa", "layer.measures.surface.sa");
      q.sq = rd.number_or_null(m["surface"], "sq", "layer.measures.surface.sq");
    }
    if (m.contains("laguerre") && m["laguerre"].is_object())
      q.laguerre_mean = rd.number_or_null(m["laguerre"], "mean", "layer.measures.laguerre.mean");
  }
  if (layer.contains("patch_statistics") && layer["patch_statistics"].is_object()) {
    const json& p = layer["patch_statistics"];
    if (rd.count(p, "count", "layer.patch_statistics.count") > 0)
      q.patch_mean_length = rd.number_or_null(p, "mean_length", "layer.patch_statistics.mean_length");
    if (p.contains("at_least") && p["at_least"].is_array())
      for (const json& a : p["at_least"])
        if (a.is_object() && a.contains("threshold") && a["threshold"] == "D50 disc")
          q.patch_probability_d50 =
              rd.number(a, "probability_per_mm", "layer.patch_statistics.at_least[D50 disc].probability_per_mm");
  }
  return q;
}

void read_columns(PoolCase& c) {
  const fs::path p = c.dir / "layer_columns.csv";
  const formats::NumericTable t = formats::read_numeric_csv(p);
  const std::vector<double>& x = t.column("x", p);
  const std::vector<double>& e = t.column("empty_fraction", p);
  if (t.rows() < 2) throw IoError(p.string() + ": expected at least 2 columns of the layer image");
  c.column_first_x = x[0];
  c.column_dx = x[1] - x[0];
  if (!(c.column_dx > 0.0)) throw IoError(p.string() + ": x: expected increasing column centres");
  for (const double v : e) {
    if (!(v >= 0.0 && v <= 1.0)) throw IoError(p.string() + ": empty_fraction: expected values in [0, 1]");
    c.column_empty.push_back(v);
  }
}

void read_profile(PoolCase& c) {
  const fs::path p = c.dir / "layer_profile.csv";
  const formats::NumericTable t = formats::read_numeric_csv(p);
  c.bin_lo = t.column("x_lo", p);
  c.bin_hi = t.column("x_hi", p);
  c.bin_volume = t.column("volume_per_area", p);
}

void read_signal(PoolCase& c) {
  const fs::path p = c.dir / "signal.csv";
  const formats::NumericTable t = formats::read_numeric_csv(p);
  const std::vector<double>& time = t.column("time", p);
  const std::vector<double>& force = t.column("force", p);
  const std::vector<double>& baseline = t.column("baseline", p);
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (!std::isfinite(time[r]) || !std::isfinite(force[r]) || !std::isfinite(baseline[r]))
      throw IoError(p.string() + ": expected finite time, force and baseline in every row");
  }
  c.time = time;
  c.force = force;
  c.baseline = baseline;
  c.front_x = t.has("blade_front_x") ? t.column("blade_front_x", p) : std::vector<double>(t.rows(), kNaN);
}

PrimaryChain read_chain(const Reader& rd, const json& c, const std::string& cp);

PoolEvent read_event(const Reader& rd, const json& e, const std::string& path) {
  if (!e.is_object()) rd.fail(path, "a table", e);
  PoolEvent ev;
  const json& cls = rd.at(e, "class", path + ".class");
  if (!cls.is_string() || (cls.get<std::string>() != "short" && cls.get<std::string>() != "long"))
    rd.fail(path + ".class", "\"short\" or \"long\"", cls);
  ev.jam_class = cls.get<std::string>();
  ev.t_start = rd.number(e, "t_start", path + ".t_start");
  ev.t_peak = rd.number(e, "t_peak", path + ".t_peak");
  ev.t_end = rd.number(e, "t_end", path + ".t_end");
  ev.duration = rd.number(e, "duration", path + ".duration");
  ev.peak_force = rd.number(e, "peak_force", path + ".peak_force");
  ev.x_layer = rd.number_or_null(e, "x_layer", path + ".x_layer");
  if (e.contains("before_constant_speed")) {
    const json& b = e["before_constant_speed"];
    if (!b.is_boolean()) rd.fail(path + ".before_constant_speed", "true or false", b);
    ev.before_constant_speed = b.get<bool>();
  }
  if (e.contains("footprint") && !e["footprint"].is_null()) {
    const json& f = rd.object(e, "footprint", path + ".footprint");
    ev.footprint = std::make_pair(rd.number(f, "x_start", path + ".footprint.x_start"),
                                  rd.number(f, "x_end", path + ".footprint.x_end"));
  }
  const json& clusters = rd.at(e, "clusters", path + ".clusters");
  if (clusters.is_null()) return ev;
  if (!clusters.is_array()) rd.fail(path + ".clusters", "an array or null", clusters);
  ev.clusters_known = true;
  ev.chains = clusters.size();
  if (clusters.empty()) return ev;
  // The primary chain by its own keys (largest bottleneck, fewest particles,
  // smaller ids), so a summary written before clusters[0] was the primary
  // one (min_contact_force, first-sighting order) gives the same chain.
  std::optional<PrimaryChain> best;
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    PrimaryChain pc = read_chain(rd, clusters[k], path + ".clusters[" + std::to_string(k) + "]");
    if (!best || pc.bottleneck_force > best->bottleneck_force ||
        (pc.bottleneck_force == best->bottleneck_force &&
         (pc.ids.size() < best->ids.size() || (pc.ids.size() == best->ids.size() && pc.ids < best->ids))))
      best = std::move(pc);
  }
  ev.primary = std::move(best);
  if (e.contains("peak_chain") && !e["peak_chain"].is_null()) {
    const std::size_t k = rd.count(e, "peak_chain", path + ".peak_chain");
    if (k >= clusters.size())
      rd.fail(path + ".peak_chain", "an index into clusters (< " + std::to_string(clusters.size()) + ")", e["peak_chain"]);
    ev.primary = read_chain(rd, clusters[k], path + ".clusters[" + std::to_string(k) + "]");
    ev.primary_at_peak = true;
  }
  return ev;
}

PrimaryChain read_chain(const Reader& rd, const json& c, const std::string& cp) {
  if (!c.is_object()) rd.fail(cp, "a table", c);
  PrimaryChain pc;
  const json& ids = rd.at(c, "particle_ids", cp + ".particle_ids");
  const json& d = rd.at(c, "diameters", cp + ".diameters");
  if (!ids.is_array() || !d.is_array() || ids.size() != d.size() || d.empty())
    rd.fail(cp + ".diameters", "as many diameters as particle_ids (at least one)", d);
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (!ids[k].is_number_integer()) rd.fail(cp + ".particle_ids", "integers", ids);
    if (!d[k].is_number() || !(d[k].get<double>() > 0.0)) rd.fail(cp + ".diameters", "numbers > 0", d);
    pc.ids.push_back(ids[k].get<std::int64_t>());
    pc.diameters.push_back(d[k].get<double>());
  }
  pc.size_ratio = rd.number(c, "size_ratio", cp + ".size_ratio");
  pc.largest_to_gap = rd.number(c, "largest_to_gap", cp + ".largest_to_gap");
  // Summaries written before the primary-chain ordering name it min_contact_force.
  pc.bottleneck_force = c.contains("bottleneck_force") ? rd.number(c, "bottleneck_force", cp + ".bottleneck_force")
                                                       : rd.number(c, "min_contact_force", cp + ".min_contact_force");
  const json& persistent = rd.at(c, "persistent", cp + ".persistent");
  pc.persistent = persistent.is_boolean() && persistent.get<bool>();
  if (c.contains("base_point") && !c["base_point"].is_null()) {
    const json& b = c["base_point"];
    if (!b.is_array() || b.size() != 3 || !b[1].is_number() || !std::isfinite(b[1].get<double>()))
      rd.fail(cp + ".base_point", "3 finite numbers [m]", b);
    pc.base_y = b[1].get<double>();
  }
  return pc;
}

// A summary from before constant_speed_time: the cruise read from
// signal.csv's blade path, by the rule `analyse` uses.
void mark_events_before_cruise(PoolCase& c) {
  std::vector<double> t, x;
  for (std::size_t i = 0; i < c.time.size(); ++i)
    if (std::isfinite(c.front_x[i])) {
      t.push_back(c.time[i]);
      x.push_back(c.front_x[i]);
    }
  std::optional<signal::CruiseStart> cruise;
  try {
    cruise = signal::cruise_start(t, x);
  } catch (const std::invalid_argument& e) {
    c.table_notes.push_back(std::string("signal.csv: blade_front_x: ") + e.what() +
                            ": no event is judged to come before constant speed");
    return;
  }
  if (!cruise) return;
  c.constant_speed_time = cruise->time;
  for (PoolEvent& e : c.events) e.before_constant_speed = e.t_start < cruise->time;
}

// The case folder's name, from its case.json when it has one.
std::string name_of(const fs::path& analysis_dir, std::optional<std::int64_t>& seed) {
  // CASE/analysis, or another analysis of the same case beside it (CASE/analysis_study_scale).
  const std::string leaf = analysis_dir.filename().string();
  const bool of_a_case = leaf == "analysis" || leaf.rfind("analysis_", 0) == 0;
  const fs::path parent = of_a_case ? analysis_dir.parent_path() : fs::path();
  if (!parent.empty()) {
    try {
      if (const auto r = formats::read_case_record(parent)) {
        seed = r->spec.seed;
        return formats::case_name(r->spec);
      }
    } catch (const std::exception&) {
      // A damaged case.json costs the name only; the folder's name serves.
    }
    return parent.filename().string();
  }
  const fs::path abs = fs::absolute(analysis_dir).lexically_normal();
  return (abs.has_filename() ? abs.filename() : abs.parent_path().filename()).string();
}

}  // namespace

PoolCase read_pool_case(const fs::path& dir, const std::string& name) {
  PoolCase c;
  c.name = name;
  c.dir = dir;
  const fs::path sp = dir / "summary.json";
  if (!fs::is_regular_file(sp)) throw IoError(dir.string() + ": no summary.json (not an analysis folder of jamscope analyse)");
  json s;
  try {
    s = json::parse(read_text(sp));
  } catch (const json::exception& e) {
    throw IoError(sp.string() + ": not JSON (" + e.what() + ")");
  }
  const Reader rd{sp.string()};
  const json& schema = rd.at(s, "schema", "schema");
  if (!schema.is_string() || schema.get<std::string>() != summary_schema)
    rd.fail("schema", std::string("\"") + summary_schema + "\"", schema);

  const json& cs = rd.object(s, "case", "case");
  if (cs.contains("base_type") && cs["base_type"].is_string()) c.base = cs["base_type"].get<std::string>();
  c.gap = rd.number_or_null(cs, "gap_height", "case.gap_height");
  c.d90 = rd.number_or_null(cs, "d90", "case.d90");
  c.blade_thickness = rd.number_or_null(cs, "blade_thickness", "case.blade_thickness");
  c.blade_speed = rd.number_or_null(cs, "blade_speed", "case.blade_speed");

  const json& l = rd.object(s, "layer", "layer");
  if (!l.contains("empty_area_fraction") || l["empty_area_fraction"].is_null())
    throw IoError(sp.string() + ": layer.empty_area_fraction: null, the case has no layer (no particle frame or region)");
  c.empty_fraction = rd.number(l, "empty_area_fraction", "layer.empty_area_fraction");
  c.x_min = rd.number(l, "x_min", "layer.x_min");
  c.x_max = rd.number(l, "x_max", "layer.x_max");
  c.width = rd.number(l, "width", "layer.width");
  if (!(c.x_max > c.x_min)) throw IoError(sp.string() + ": layer.x_max: expected > layer.x_min");
  c.particle_count = rd.count(l, "particle_count", "layer.particle_count");
  if (l.contains("y_min") && !l["y_min"].is_null()) c.y_min = rd.number(l, "y_min", "layer.y_min");
  if (l.contains("periodic_y") && l["periodic_y"].is_boolean()) c.periodic_y = l["periodic_y"].get<bool>();
  if (l.contains("mask") && l["mask"].is_object() && fs::is_regular_file(dir / "layer_mask.png")) {
    const json& m = l["mask"];
    const json& size = rd.at(m, "size", "layer.mask.size");
    if (!size.is_array() || size.size() != 2 || !size[0].is_number_integer() || !size[1].is_number_integer() ||
        size[0].get<std::int64_t>() < 1 || size[1].get<std::int64_t>() < 1 ||
        size[0].get<std::int64_t>() * size[1].get<std::int64_t>() > 400'000'000)
      rd.fail("layer.mask.size", "[nx, ny], two integers >= 1 (at most 4e8 pixels)", size);
    c.mask_nx = static_cast<int>(size[0].get<std::int64_t>());
    c.mask_ny = static_cast<int>(size[1].get<std::int64_t>());
    c.mask_dx = rd.number(m, "dx", "layer.mask.dx");
    c.mask_dy = rd.number(m, "dy", "layer.mask.dy");
    if (!(c.mask_dx > 0.0) || !(c.mask_dy > 0.0)) rd.fail("layer.mask.dx", "pixel sizes > 0 [m]", m["dx"]);
    c.mask_file = dir / "layer_mask.png";
  }
  c.heap_d50 = rd.number_or_null(l, "heap_d50", "layer.heap_d50");
  c.heap_d90 = rd.number_or_null(l, "heap_d90", "layer.heap_d90");
  if (!c.d90) c.d90 = c.heap_d90;
  if (l.contains("size_classes") && l["size_classes"].is_array()) {
    std::size_t k = 0;
    for (const json& sc : l["size_classes"]) {
      const std::string p = "layer.size_classes[" + std::to_string(k++) + "]";
      c.classes.push_back({rd.number(sc, "diameter", p + ".diameter"), rd.count(sc, "heap_count", p + ".heap_count"),
                           rd.count(sc, "layer_count", p + ".layer_count")});
    }
  }

  c.quality = read_quality(rd, l);

  const json& jm = rd.object(s, "jamming", "jamming");
  const json& events = rd.at(jm, "events", "jamming.events");
  if (!events.is_null()) {
    if (!events.is_array()) rd.fail("jamming.events", "an array or null", events);
    c.signal_available = true;
    for (std::size_t i = 0; i < events.size(); ++i)
      c.events.push_back(read_event(rd, events[i], "jamming.events[" + std::to_string(i) + "]"));
  }
  c.constant_speed_time = rd.number_or_null(jm, "constant_speed_time", "jamming.constant_speed_time");
  const bool flags_known = jm.contains("constant_speed_time");
  if (s.contains("parameters") && s["parameters"].is_object() && s["parameters"].contains("resolved") &&
      s["parameters"]["resolved"].is_object()) {
    const json& res = s["parameters"]["resolved"];
    c.noise = rd.number_or_null(res, "noise", "parameters.resolved.noise");
    if (res.contains("threshold_scale") && res["threshold_scale"].is_string()) c.threshold_scale = res["threshold_scale"];
  }

  read_profile(c);
  // A bad column or signal table costs only the tests that need it.
  if (fs::is_regular_file(dir / "layer_columns.csv")) {
    try {
      read_columns(c);
    } catch (const IoError& e) {
      c.column_empty.clear();
      c.table_notes.push_back(std::string(e.what()) + ": left out of the correlation and the lag scan");
    }
  }
  if (fs::is_regular_file(dir / "signal.csv")) {
    try {
      read_signal(c);
    } catch (const IoError& e) {
      c.time.clear();
      c.force.clear();
      c.baseline.clear();
      c.front_x.clear();
      c.table_notes.push_back(std::string(e.what()) + ": left out of the lag scan");
    }
  }
  if (!flags_known) mark_events_before_cruise(c);
  return c;
}

std::size_t PoolCase::events_before_constant_speed() const {
  return static_cast<std::size_t>(
      std::count_if(events.begin(), events.end(), [](const PoolEvent& e) { return e.before_constant_speed; }));
}

PoolInputs read_pool_inputs(const std::vector<fs::path>& dirs) {
  PoolInputs in;
  std::vector<fs::path> analysis_dirs;
  for (fs::path d : dirs) {
    d = d.lexically_normal();
    if (!d.has_filename() && d.has_parent_path()) d = d.parent_path();  // "run2/analysis/"
    if (!fs::is_directory(d)) throw IoError(d.string() + ": not a folder (expected an analysis, case or study folder)");
    if (fs::is_regular_file(d / "summary.json")) {
      analysis_dirs.push_back(d);
    } else if (fs::is_directory(d / "analysis") || fs::is_regular_file(d / "case.json")) {
      analysis_dirs.push_back(d / "analysis");
    } else if (fs::is_directory(d / "cases")) {
      std::vector<fs::path> cases;
      for (const auto& e : fs::directory_iterator(d / "cases"))
        if (e.is_directory()) cases.push_back(e.path());
      std::sort(cases.begin(), cases.end());
      for (const fs::path& c : cases) analysis_dirs.push_back(c / "analysis");
    } else {
      // A folder of case or analysis folders (what a user collects by hand).
      std::vector<fs::path> inner;
      for (const auto& e : fs::directory_iterator(d)) {
        if (!e.is_directory()) continue;
        if (fs::is_regular_file(e.path() / "summary.json")) {
          inner.push_back(e.path());
        } else if (fs::is_regular_file(e.path() / "analysis" / "summary.json")) {
          inner.push_back(e.path() / "analysis");
        }
      }
      std::sort(inner.begin(), inner.end());
      if (inner.empty()) {
        in.notes.push_back(d.string() + ": left out: no summary.json, analysis/ or cases/ (not an analysis, case or "
                                        "study folder)");
      }
      analysis_dirs.insert(analysis_dirs.end(), inner.begin(), inner.end());
    }
  }
  // A case reached twice (a study and one of its cases, a folder given twice) counts once.
  std::vector<fs::path> seen;
  for (const fs::path& a : analysis_dirs) {
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(a, ec);
    const fs::path key = ec ? fs::absolute(a).lexically_normal() : canonical;
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      in.notes.push_back(a.string() + ": given twice: counted once");
      continue;
    }
    seen.push_back(key);
    std::optional<std::int64_t> seed;
    const std::string name = name_of(a, seed);
    try {
      PoolCase c = read_pool_case(a, name);
      c.seed = seed;
      const std::string who = name + " (" + a.string() + ")";
      if (!c.signal_available) {
        in.notes.push_back(who + ": no force signal: left out of the correlation, the lag scan and the stability test");
      } else if (c.events.empty()) {
        in.notes.push_back(who + ": no jams: left out of the correlation, the lag scan and the stability test");
      }
      for (const std::string& n : c.table_notes) in.notes.push_back(who + ": " + n);
      if (c.column_empty.empty() && !fs::is_regular_file(a / "layer_columns.csv"))
        in.notes.push_back(who + ": no layer_columns.csv (analysed by an older jamscope; rerun jamscope analyse): "
                                 "left out of the correlation and the lag scan");
      if (c.signal_available && c.time.empty() && !fs::is_regular_file(a / "signal.csv"))
        in.notes.push_back(who + ": no signal.csv (analysed by an older jamscope; rerun jamscope analyse): left out "
                                 "of the lag scan");
      in.cases.push_back(std::move(c));
    } catch (const std::exception& e) {
      in.notes.push_back(name + ": left out: " + e.what());
    }
  }
  return in;
}

}  // namespace jam::pool
