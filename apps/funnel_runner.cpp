#include "apps/funnel_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <system_error>

#include "analysis/dump/dump_reader.hpp"
#include "analysis/formats/html.hpp"
#include "apps/case_settings.hpp"
#include "apps/run_scene.hpp"
#include "sim/core/energy.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/output_folder.hpp"
#include "sim/schema/atomic_file.hpp"

namespace jam::app {

namespace fs = std::filesystem;

namespace {

const SettingTable<FunnelCase>& table() {
  static const SettingTable<FunnelCase> t = [] {
    SettingTable<FunnelCase> s("rolling_friction=0.6");
    for (const auto& [key, field] : std::initializer_list<std::pair<const char*, double FunnelCase::*>>{
             {"outlet_diameter", &FunnelCase::outlet_diameter},
             {"wall_angle_deg", &FunnelCase::wall_angle_deg},
             {"particle_density", &FunnelCase::particle_density},
             {"outlet_height", &FunnelCase::outlet_height},
             {"fill_margin", &FunnelCase::fill_margin},
             {"cap_radius", &FunnelCase::cap_radius},
             {"cap_spacing", &FunnelCase::cap_spacing},
             {"fill_time", &FunnelCase::fill_time},
             {"gate_speed", &FunnelCase::gate_speed},
             {"lift_speed", &FunnelCase::lift_speed},
             {"max_time", &FunnelCase::max_time},
             {"rest_speed", &FunnelCase::rest_speed},
             {"rest_quantile", &FunnelCase::rest_quantile},
             {"frame_interval", &FunnelCase::frame_interval},
             {"wall_youngs_modulus", &FunnelCase::wall_youngs_modulus},
             {"wall_poisson_ratio", &FunnelCase::wall_poisson_ratio},
             {"wall_density", &FunnelCase::wall_density},
             {"friction", &FunnelCase::friction},
             {"wall_friction", &FunnelCase::wall_friction},
             {"restitution", &FunnelCase::restitution},
             {"rolling_friction", &FunnelCase::rolling_friction},
             {"rolling_damping", &FunnelCase::rolling_damping},
             {"surface_energy", &FunnelCase::surface_energy}})
      s.real(key, field);
    s.count("particles", &FunnelCase::particles);
    s.seed("seed", &FunnelCase::seed);
    s.base("base", &FunnelCase::base);
    s.contact_model(&FunnelCase::contact);
    s.add("method", [](FunnelCase& c, const std::string& k, const std::string& v) {
      const auto m = parse_funnel_method(v);
      if (!m) throw ConfigError("--set", k, "expected gate or lift, got '" + v + "'");
      c.method = *m;
    });
    return s;
  }();
  return t;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const char* kRecord = "funnel_run.json";

std::optional<nlohmann::json> read_record(const fs::path& dir) {
  std::ifstream in(dir / kRecord);
  if (!in) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || j.value("format", "") != "jamscope.funnel_run/1")
    throw IoError((dir / kRecord).string() + ": expected a jamscope.funnel_run/1 record; pass --overwrite to replace it");
  return j;
}

void write_record(const fs::path& dir, const nlohmann::json& j) {
  schema::write_file_atomically(dir / kRecord, j.dump(2) + "\n");
}

// What the rest test looks at, from the particles in index order: the same state gives
// the same decision at any thread count.
struct Motion {
  double kinetic_energy = 0.0;  // translational, per particle [J]
  double speed_quantile = 0.0;  // [m s-1]
  double max_speed = 0.0;       // [m s-1]
};

// Whether particle i touches wall k (the rough base's caps count as its wall).
bool touches_wall(const World& world, std::size_t k, std::size_t i) {
  if (!world.rough.empty() && static_cast<std::size_t>(world.rough.wall) == k) {
    for (std::uint32_t e = world.caps.start[i]; e < world.caps.start[i + 1]; ++e)
      if (world.caps.active[e]) return true;
    return false;
  }
  return world.wall_contacts.active[k * world.p.size() + i] != 0;
}

// The particles the rest test follows: the heap, which reaches the base (wall 0) through
// a chain of contacts as analysis/repose takes it, and the grains in flight, which touch
// nothing. Grains that hang on in the funnel (wall 1), coating its wall or swinging from
// its rim for long, are not the heap and are left out.
std::vector<char> followed(const World& world) {
  const std::size_t n = world.p.size();
  std::vector<std::uint32_t> parent(n);
  for (std::size_t i = 0; i < n; ++i) parent[i] = static_cast<std::uint32_t>(i);
  const auto root = [&](std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = world.nl.start[i]; k < world.nl.start[i + 1]; ++k)
      if (world.nl.active[k]) parent[root(static_cast<std::uint32_t>(i))] = root(world.nl.j[k]);
  std::vector<char> base(n, 0), funnel(n, 0), out(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t r = root(static_cast<std::uint32_t>(i));
    base[r] = base[r] || touches_wall(world, 0, i);
    funnel[r] = funnel[r] || touches_wall(world, 1, i);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t r = root(static_cast<std::uint32_t>(i));
    out[i] = base[r] || !funnel[r];
  }
  return out;
}

Motion motion_of(const World& world, double quantile) {
  Motion m;
  std::vector<double> speed;
  speed.reserve(world.p.size());
  const std::vector<char> follow = followed(world);
  for (std::size_t i = 0; i < world.p.size(); ++i) {
    if (!follow[i]) continue;
    const double v2 = world.p.v[i].squaredNorm();
    m.kinetic_energy += 0.5 * world.p.mass[i] * v2;
    speed.push_back(std::sqrt(v2));
  }
  const std::size_t n = speed.size();
  if (n == 0) return m;
  m.kinetic_energy /= static_cast<double>(n);
  const std::size_t k = std::min(n - 1, static_cast<std::size_t>(std::ceil(quantile * static_cast<double>(n))) - 1);
  std::nth_element(speed.begin(), speed.begin() + static_cast<std::ptrdiff_t>(k), speed.end());
  m.speed_quantile = speed[k];
  m.max_speed = *std::max_element(speed.begin(), speed.end());
  return m;
}

// Particles of the last frame inside the funnel (above its outlet, within its rim):
// a cohesive fill that arches or coats the walls stays there.
std::int64_t particles_in_funnel(const std::string& path, const FunnelLayout& l) {
  const dump::Dump d = dump::open_dump(path);
  const dump::ParticleFrame f = d.read_particle_frame(d.particle_frame_count() - 1);
  std::int64_t n = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const auto& x = f.position[i];
    if (x[2] >= l.outlet_height && std::hypot(x[0] - l.centre_x, x[1] - l.centre_y) <= l.upper_radius) ++n;
  }
  return n;
}

}  // namespace

std::vector<std::string> funnel_setting_keys() { return table().keys(); }

FunnelCase funnel_case_from(const std::string& preset, const std::vector<std::string>& sets) {
  FunnelCase c = funnel_preset(preset);
  for (const auto& s : sets) table().apply(c, s);
  check_funnel_case(c);
  return c;
}

FunnelOutcome run_funnel(const std::string& preset, const std::vector<std::string>& sets, const fs::path& dir,
                         const FunnelRunOptions& o,
                         const std::function<nlohmann::json(const std::string&, const std::string&)>& measure) {
  // Inputs first: a bad test fails before the folder is touched.
  const FunnelCase c = funnel_case_from(preset, sets);
  Scene scene = build_funnel_scene(c);
  if (o.threads > 0) scene.run.threads = o.threads;
  const FunnelLayout layout = funnel_layout(c);
  const nlohmann::json inputs = {{"preset", preset}, {"sets", sets}};

  schema::require_output_folder(dir, "write the funnel test");
  std::error_code ec;
  if (o.overwrite)
    for (const char* f : {"run.h5", "run.xdmf", "run.xdmf2", "run.h5.checkpoint", kRecord, "repose.json",
                          "repose.html", "repose_profile.csv", "repose_profile.png"})
      fs::remove(dir / f, ec);
  nlohmann::json rec;
  if (auto old = read_record(dir)) {
    if ((*old)["inputs"] != inputs)
      throw IoError((dir / kRecord).string() + ": the folder holds another funnel test (" + (*old)["inputs"].dump() +
                    "); pass --overwrite to replace it, or choose another --out");
    rec = *old;
  } else if (fs::exists(dir / "run.h5", ec)) {
    throw IoError((dir / "run.h5").string() + ": exists without " + kRecord + "; pass --overwrite to replace it");
  } else {
    rec = {{"format", "jamscope.funnel_run/1"}, {"inputs", inputs}, {"state", "new"}, {"attempts", 0},
           {"simulate_seconds", 0.0}, {"particle_steps", 0.0}, {"steps", 0}};
  }
  rec["command"] = o.command;
  rec["failed"] = false;
  rec.erase("error");
  rec["attempts"] = rec.value("attempts", 0) + 1;
  rec["layout"] = {{"particles", c.particles},
                   {"d50", layout.d50},
                   {"outlet_diameter", c.outlet_diameter},
                   {"wall_angle_deg", c.wall_angle_deg},
                   {"outlet_height", layout.outlet_height},
                   {"funnel_height", layout.funnel_height},
                   {"funnel_upper_radius", layout.upper_radius},
                   {"box_width", layout.box_width},
                   {"release_time", layout.gate_open_time},
                   {"release_end_time", layout.release_end_time},
                   {"method", funnel_method_name(c.method)},
                   {"base", c.base == BaseType::rough ? "rough" : "smooth"}};
  write_record(dir, rec);

  FunnelOutcome out;
  const fs::path dump = dir / "run.h5";
  try {
    const std::string state = rec["state"];
    if (state != "simulated" && state != "done") {
      const double v_rest = funnel_rest_speed(c);
      const double test_from = layout.release_end_time + 2.0 * c.frame_interval;
      char rule[256];
      std::snprintf(rule, sizeof rule,
                    "at rest: %.3g %% of the heap's and the falling particles slower than %.3g m/s (%.3g sqrt(g D50)) at "
                    "a particle frame from t = %.4g s",
                    100.0 * c.rest_quantile, v_rest, c.rest_speed, test_from);
      Motion last;
      bool at_rest = false;
      // A dump with a checkpoint is continued, and its rest history with it.
      const bool resume = fs::exists(dump, ec) && fs::exists(dir / "run.h5.checkpoint", ec);
      nlohmann::json history = resume ? rec.value("rest_history", nlohmann::json::array()) : nlohmann::json::array();
      DumpRunRequest rq;
      rq.out = dump.string();
      rq.progress = o.progress;
      rq.resume_command = o.command;
      rq.finished_rule = rule;
      rq.finished_when = [&](const World& world) {
        if (world.time < test_from - 0.5 * world.dt) return false;
        last = motion_of(world, c.rest_quantile);
        history.push_back({world.time, last.kinetic_energy, last.speed_quantile, last.max_speed});
        at_rest = last.speed_quantile < v_rest;
        return at_rest;
      };
      RunStats stats;
      rq.stats = &stats;
      rq.resume = resume;
      rq.overwrite = !resume;
      if (!rq.resume) rec["simulate_seconds"] = 0.0, rec["particle_steps"] = 0.0, rec["steps"] = 0;
      const auto t0 = std::chrono::steady_clock::now();
      const bool finished = run_scene_to_dump(scene, rq);
      rec["simulate_seconds"] = rec["simulate_seconds"].get<double>() + seconds_since(t0);
      rec["particle_steps"] = rec["particle_steps"].get<double>() + stats.particle_steps;
      rec["steps"] = rec["steps"].get<std::int64_t>() + stats.steps;
      const double sim_s = rec["simulate_seconds"].get<double>();
      rec["particle_steps_per_second"] = sim_s > 0.0 ? rec["particle_steps"].get<double>() / sim_s : 0.0;
      rec["rest_history_columns"] = {"time", "kinetic_energy_per_particle", "speed_quantile", "max_speed"};
      rec["rest_history"] = history;
      if (!finished) {
        write_record(dir, rec);
        out.record = rec;
        out.interrupted = true;
        return out;
      }
      rec["end"] = at_rest ? "at_rest" : "max_time";
      rec["rest_rule"] = rule;
      rec["rest_speed"] = v_rest;
      rec["final_speed_quantile"] = last.speed_quantile;
      rec["state"] = "simulated";
      write_record(dir, rec);
    }
    if (rec["state"] == "simulated") {
      const nlohmann::json r = measure(dump.string(), dir.string());
      rec["repose"] = {{"angle_deg", r.value("angle_deg", nlohmann::json())},
                       {"spread_deg", r.value("spread_deg", nlohmann::json())},
                       {"bulk_density", r.value("bulk_density", nlohmann::json())},
                       {"particle_count", r.value("particle_count", nlohmann::json())},
                       {"particles_not_connected", r.value("particles_not_connected", nlohmann::json())},
                       {"time", r.contains("input") ? r["input"].value("time", nlohmann::json()) : nlohmann::json()}};
      rec["retained_in_funnel"] = particles_in_funnel(dump.string(), layout);
      rec["state"] = "done";
      write_record(dir, rec);
    }
  } catch (const std::exception& e) {
    rec["failed"] = true;
    rec["error"] = e.what();
    write_record(dir, rec);
    throw;
  }
  out.record = rec;
  return out;
}

}  // namespace jam::app
