#include "apps/calibration_sweep.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "analysis/formats/staged_files.hpp"
#include "analysis/repose/calibration_map.hpp"
#include "apps/case_settings.hpp"
#include "apps/child_jobs.hpp"
#include "apps/funnel_runner.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/output_folder.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::app {

namespace fs = std::filesystem;

namespace {


std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (true) {
    const std::size_t b = s.find(sep, a);
    out.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return out;
}

// A folder name from a point's settings: "default", or key-value pairs ("key-value")
// joined by "__"; characters a shell or a file system may mind become '+'.
std::string point_name(const std::vector<std::string>& sets) {
  if (sets.empty()) return "default";
  std::string n;
  for (const auto& s : sets) {
    if (!n.empty()) n += "__";
    for (char c : s) {
      const bool plain = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_';
      n += plain ? c : (c == '=' ? '-' : '+');
    }
  }
  return n;
}

struct Test {
  std::size_t point;
  std::int64_t seed;
  std::vector<std::string> sets;  // as the child gets them, in order
  fs::path dir;
};

std::optional<nlohmann::json> record_of(const fs::path& dir) {
  std::ifstream in(dir / "funnel_run.json");
  if (!in) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object()) return std::nullopt;
  return j;
}

}  // namespace

std::pair<std::string, std::vector<std::string>> parse_vary(const std::string& text) {
  const auto [key, spec] = split_setting(text, "rolling_friction=0.4:1.2:5");
  if (spec.empty()) throw ConfigError("--vary", key, "expected values, e.g. 0.4:1.2:5 or net,offset");
  std::vector<std::string> values;
  if (spec.find(':') != std::string::npos) {
    const std::vector<std::string> parts = split(spec, ':');
    if (parts.size() != 2 && parts.size() != 3)
      throw ConfigError("--vary", key, "expected lo:hi or lo:hi:n, got '" + spec + "'");
    const double lo = setting_number(key, parts[0]), hi = setting_number(key, parts[1]);
    const std::int64_t n = parts.size() == 3 ? setting_integer(key, parts[2]) : 3;
    if (n < 2 || n > 50) throw ConfigError("--vary", key, "expected from 2 to 50 values, got " + std::to_string(n));
    if (!(hi > lo)) throw ConfigError("--vary", key, "expected lo < hi, got '" + spec + "'");
    for (std::int64_t i = 0; i < n; ++i) values.push_back(schema::general(lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1)));
  } else {
    values = split(spec, ',');
    for (const auto& v : values)
      if (v.empty()) throw ConfigError("--vary", key, "expected a comma-separated list without empty values, got '" + spec + "'");
  }
  return {key, values};
}

std::vector<std::string> parse_point(const std::string& text) {
  if (text == "default") return {};
  std::vector<std::string> sets = split(text, ',');
  for (const auto& s : sets) split_setting(s, "rolling_limit=offset");
  return sets;
}

CalibrationOutcome run_calibration(const CalibrationPlan& plan, const fs::path& dir, const std::string& self) {
  if (plan.vary.empty() == plan.points.empty())
    throw ConfigError("calibrate", "--vary", "give either --vary (a grid of one or two inputs) or --point (a list)");
  if (plan.vary.size() > 2) throw ConfigError("calibrate", "--vary", "expected one or two varied inputs");
  if (plan.seeds.empty()) throw ConfigError("calibrate", "--seeds", "expected at least one seed");
  if (plan.jobs < 1) throw ConfigError("calibrate", "--jobs", "expected >= 1");

  // The points and the keys that vary over them.
  repose::CalibrationMap map;
  map.target_angle = plan.target_angle;
  std::vector<std::vector<std::string>> point_sets;
  if (!plan.vary.empty()) {
    for (const auto& [k, v] : plan.vary) map.keys.push_back(k);
    const auto& a = plan.vary[0].second;
    const std::vector<std::string> b = plan.vary.size() == 2 ? plan.vary[1].second : std::vector<std::string>{""};
    for (const auto& va : a)
      for (const auto& vb : b) {
        std::vector<std::string> s{plan.vary[0].first + "=" + va};
        if (plan.vary.size() == 2) s.push_back(plan.vary[1].first + "=" + vb);
        point_sets.push_back(s);
      }
  } else {
    point_sets = plan.points;
    map.keys.push_back("point");
  }
  for (const auto& ps : point_sets) {
    repose::CalibrationPoint p;
    p.name = point_name(ps);
    if (plan.vary.empty()) {
      p.values.push_back({"point", p.name});
    } else {
      for (const auto& s : ps) {
        const auto kv = split_setting(s, "");
        p.values.push_back(kv);
      }
    }
    map.points.push_back(p);
  }

  // Every test checked before any runs: a typo must not wait for hours of simulation.
  std::vector<Test> tests;
  for (std::size_t i = 0; i < point_sets.size(); ++i)
    for (const auto seed : plan.seeds) {
      Test t{i, seed, plan.sets, dir / "points" / map.points[i].name / ("seed-" + std::to_string(seed))};
      t.sets.insert(t.sets.end(), point_sets[i].begin(), point_sets[i].end());
      t.sets.push_back("seed=" + std::to_string(seed));
      funnel_case_from(plan.preset, t.sets);
      for (const Test& o : tests)
        if (o.dir == t.dir) throw ConfigError("calibrate", "--point", "point " + map.points[i].name + " appears twice");
      tests.push_back(t);
    }
  schema::require_output_folder(dir, "write the calibration");
  const nlohmann::json no_inputs;
  std::vector<ChildJob> jobs;
  std::vector<std::size_t> queue;
  for (const Test& t : tests) {
    const nlohmann::json inputs = {{"preset", plan.preset}, {"sets", t.sets}};
    const auto rec = record_of(t.dir);
    if (rec && rec->value("inputs", no_inputs) != inputs)
      throw IoError((t.dir / "funnel_run.json").string() + ": holds another funnel test than this calibration asks "
                    "for; choose another --out or remove the folder");
    ChildJob j;
    j.name = map.points[t.point].name + " seed " + std::to_string(t.seed);
    j.args = {"jamscope", "repose", "--preset", plan.preset};
    for (const auto& s : t.sets) j.args.insert(j.args.end(), {"--set", s});
    j.args.insert(j.args.end(), {"--threads", std::to_string(plan.threads), "--quiet", "--out", t.dir.string()});
    j.dir = t.dir;
    j.done = rec && rec->value("state", "") == "done";
    if (!j.done) queue.push_back(jobs.size());
    jobs.push_back(j);
  }
  std::printf("jamscope calibrate: %zu points x %zu seeds = %zu funnel tests (%zu done before, %zu to run, %d at a "
              "time, %d thread%s each) in %s\n",
              map.points.size(), plan.seeds.size(), tests.size(), tests.size() - queue.size(), queue.size(), plan.jobs,
              plan.threads, plan.threads == 1 ? "" : "s", dir.string().c_str());
  std::fflush(stdout);

  ChildJobHooks hooks;
  hooks.succeeded = [&](const ChildJob& j, bool) {
    const auto rec = record_of(j.dir);
    return rec && rec->value("state", "") == "done";
  };
  hooks.done_note = [&](const ChildJob& j) -> std::string {
    const auto rec = record_of(j.dir);
    if (!rec || !(*rec)["repose"]["angle_deg"].is_number()) return "";
    char b[96];
    std::snprintf(b, sizeof b, ", %.1f deg (%s)", (*rec)["repose"]["angle_deg"].get<double>(),
                  rec->value("end", "").c_str());
    return b;
  };
  hooks.record_failure = [&](const ChildJob& j, const std::string& why) {
    const auto rec = record_of(j.dir);
    return rec && rec->contains("error") ? (*rec)["error"].get<std::string>() : why;
  };
  CalibrationOutcome out;
  out.tests = tests.size();
  out.interrupted = run_child_jobs(jobs, queue, self, plan.jobs, plan.retries, hooks);

  for (std::size_t k = 0; k < tests.size(); ++k) {
    const Test& t = tests[k];
    repose::CalibrationRun r;
    r.seed = t.seed;
    const auto rec = record_of(t.dir);
    r.done = rec && rec->value("state", "") == "done";
    out.done += r.done ? 1u : 0u;
    out.failed += jobs[k].failed ? 1u : 0u;
    if (rec) {
      const nlohmann::json& rp = (*rec)["repose"];
      const auto num = [&](const char* key) -> std::optional<double> {
        if (rp.is_object() && rp.contains(key) && rp[key].is_number()) return rp[key].get<double>();
        return std::nullopt;
      };
      r.angle_deg = num("angle_deg");
      r.spread_deg = num("spread_deg");
      r.bulk_density = num("bulk_density");
      r.end = rec->value("end", "");
      r.retained_in_funnel = rec->value("retained_in_funnel", 0);
      r.particles = (*rec)["layout"].value("particles", 0);
      r.simulate_seconds = rec->value("simulate_seconds", 0.0);
      r.particle_steps_per_second = rec->value("particle_steps_per_second", 0.0);
      r.error = rec->value("error", "");
    }
    map.points[t.point].runs.push_back(r);
  }
  repose::summarise_calibration(map);
  const std::string json = repose::calibration_json(map).dump(2) + "\n";
  const std::string csv = repose::calibration_runs_csv(map);
  const std::vector<std::uint8_t> png = repose::calibration_png(map);
  formats::StagedFiles staged(dir);
  staged.add("calibration_runs.csv", csv);
  staged.add("calibration.png", png.data(), png.size());
  staged.add("calibration.json", json);
  staged.commit();
  out.json = dir / "calibration.json";

  std::printf("\n%-44s %3s %8s %18s %22s %s\n", "point", "n", "left out", "angle [deg]", "bulk density [kg/m3]",
              "target in 95 % CI (own / pooled SD)");
  for (const auto& p : map.points) {
    char a[64], d[64];
    std::snprintf(a, sizeof a, "%.1f +/- %.1f", p.angle_mean, p.angle_sd);
    std::snprintf(d, sizeof d, "%.0f +/- %.0f", p.density_mean, p.density_sd);
    std::printf("%-44s %3zu %8zu %18s %22s %s / %s\n", p.name.c_str(), p.n, p.clogged, a, d,
                p.reproduces ? (*p.reproduces ? "yes" : "no") : "-",
                p.reproduces_pooled ? (*p.reproduces_pooled ? "yes" : "no") : "-");
  }
  if (map.pooled_df > 0)
    std::printf("  seed SD pooled over the points: %.2f deg (%zu degrees of freedom)%s\n", map.pooled_sd, map.pooled_df,
                map.iso_bars_pooled ? "; the iso-target bars use it" : "");
  for (const auto& t : map.iso) {
    std::printf("  iso-target %.1f deg: %s = %.4g (%s .. %s)%s\n", map.target_angle, map.keys[t.along].c_str(), t.value,
                t.low ? schema::general(*t.low).c_str() : "beyond the grid", t.high ? schema::general(*t.high).c_str() : "beyond the grid",
                t.level ? (" at " + map.keys[1 - t.along] + " = " + schema::general(*t.level)).c_str() : "");
  }
  for (const auto& n : map.notes) std::printf("  note: %s\n", n.c_str());
  std::printf("  wrote %s/{calibration.json, calibration_runs.csv, calibration.png}\n", dir.string().c_str());
  return out;
}

}  // namespace jam::app
