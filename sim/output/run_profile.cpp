#include "sim/output/run_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sim/schema/atomic_file.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/number_text.hpp"

namespace jam {

namespace {

constexpr const char* kTag = "profile";
constexpr std::size_t kColumns = 14;

std::vector<double> flat(const ProfileSample& s) {
  return {static_cast<double>(s.step), s.time, s.wall, s.particles, s.removed, s.contacts, s.wall_contacts,
          s.entries, s.rebuilds, s.neighbor, s.pairs, s.walls, s.integrate, s.particle_steps};
}

ProfileSample unflat(const double* v) {
  ProfileSample s;
  s.step = static_cast<std::int64_t>(std::llround(v[0]));
  s.time = v[1], s.wall = v[2], s.particles = v[3], s.removed = v[4], s.contacts = v[5], s.wall_contacts = v[6];
  s.entries = v[7], s.rebuilds = v[8], s.neighbor = v[9], s.pairs = v[10], s.walls = v[11], s.integrate = v[12];
  s.particle_steps = v[13];
  return s;
}

std::size_t count_set(const std::vector<std::uint8_t>& v) {
  return static_cast<std::size_t>(std::count_if(v.begin(), v.end(), [](std::uint8_t a) { return a != 0; }));
}

// The last sample at or before time t (the first one when t precedes them all). Boundaries
// are given as their step's time (spreading_phases), which equals the sample's bit for bit.
std::size_t at_or_before(const std::vector<ProfileSample>& s, double t) {
  std::size_t k = 0;
  while (k + 1 < s.size() && s[k + 1].time <= t) ++k;
  return k;
}

std::int64_t step_of(double t, double dt) { return static_cast<std::int64_t>(std::llround(t / dt)); }
double step_time(double t, double dt) { return static_cast<double>(step_of(t, dt)) * dt; }

double share(double part, double whole) { return whole > 0.0 ? part / whole : 0.0; }

}  // namespace

ProfileSample profile_sample(const World& world, double wall, double particle_steps) {
  ProfileSample s;
  s.step = world.step;
  s.time = world.time;
  s.wall = wall;
  s.particles = static_cast<double>(world.p.size());
  s.removed = static_cast<double>(world.removed);
  s.contacts = static_cast<double>(count_set(world.nl.active));
  s.wall_contacts = static_cast<double>(count_set(world.caps.active) + count_set(world.wall_contacts.active));
  s.entries = static_cast<double>(world.nl.j.size());
  s.rebuilds = static_cast<double>(world.timers.rebuilds);
  s.neighbor = world.timers.neighbor;
  s.pairs = world.timers.pairs;
  s.walls = world.timers.force - world.timers.pairs;
  s.integrate = world.timers.integrate;
  s.particle_steps = particle_steps;
  return s;
}

RunProfile::RunProfile(std::int64_t every, std::vector<std::int64_t> extra)
    : every_(std::max<std::int64_t>(1, every)), extra_(std::move(extra)) {
  std::sort(extra_.begin(), extra_.end());
}

void RunProfile::start(double wall_now) {
  session_start_ = wall_now;
  wall_offset_ = samples_.empty() ? 0.0 : samples_.back().wall;
}

void RunProfile::after_step(const World& world, double wall_now) {
  particle_steps_ += static_cast<double>(world.p.size());
  if (world.step % every_ == 0 || std::binary_search(extra_.begin(), extra_.end(), world.step))
    sample(world, wall_now);
}

void RunProfile::sample(const World& world, double wall_now) {
  if (!samples_.empty() && samples_.back().step == world.step) return;
  samples_.push_back(profile_sample(world, wall_offset_ + (wall_now - session_start_), particle_steps_));
}

void RunProfile::finish(const World& world, double wall_now) {
  if (!samples_.empty() && samples_.back().step == world.step) samples_.pop_back();
  sample(world, wall_now);
}

void RunProfile::save(CheckpointTags& tags) const {
  std::vector<double> v;
  v.reserve(samples_.size() * kColumns);
  for (const auto& s : samples_) {
    const auto row = flat(s);
    v.insert(v.end(), row.begin(), row.end());
  }
  tags.reals[kTag] = std::move(v);
}

void RunProfile::restore(const CheckpointTags& tags, const std::string& file) {
  samples_.clear();
  particle_steps_ = 0.0;
  const auto it = tags.reals.find(kTag);
  if (it == tags.reals.end()) return;  // a checkpoint of a run from before profiles: they start here
  const auto& v = it->second;
  if (v.size() % kColumns != 0)
    throw IoError(file + ": /output_state/reals_profile: expected a multiple of " + std::to_string(kColumns) +
                  " values, got " + std::to_string(v.size()));
  for (std::size_t k = 0; k < v.size(); k += kColumns) {
    ProfileSample s = unflat(v.data() + k);
    if (!samples_.empty() && (s.step <= samples_.back().step || !(s.wall >= samples_.back().wall)))
      throw IoError(file + ": /output_state/reals_profile: expected samples in order of step and wall time");
    samples_.push_back(s);
  }
  if (!samples_.empty()) particle_steps_ = samples_.back().particle_steps;
}

double time_removed_reached(const std::vector<ProfileSample>& samples, double t0, double count) {
  if (samples.empty()) return std::numeric_limits<double>::infinity();
  const double before = samples[at_or_before(samples, t0)].removed;
  for (const auto& s : samples)
    if (s.time >= t0 && s.removed - before >= count) return s.time;
  return std::numeric_limits<double>::infinity();
}

std::vector<ProfilePhase> spreading_phases(const SpreadingLayout& l, const std::vector<ProfileSample>& s,
                                           double end_time, double dt) {
  const double lift = step_time(l.lift_start_time, dt), motion = step_time(l.motion_start_time, dt),
               steady = step_time(l.constant_speed_time, dt);
  const double start_count = s.empty() ? 0.0 : s.front().particles + s.front().removed;
  const double end_start = std::min(end_time, time_removed_reached(s, steady, 0.01 * start_count));
  std::vector<ProfilePhase> p{
      {"settle", 0.0, lift}, {"lift", lift, motion}, {"accelerate", motion, steady}, {"spread", steady, end_start}};
  if (end_start < end_time) p.push_back({"end", end_start, end_time});
  return p;
}

std::vector<std::int64_t> spreading_phase_steps(const SpreadingLayout& l, double dt) {
  return {step_of(l.lift_start_time, dt), step_of(l.motion_start_time, dt), step_of(l.constant_speed_time, dt)};
}

std::vector<PhaseCost> phase_costs(const std::vector<ProfileSample>& s, const std::vector<ProfilePhase>& phases) {
  std::vector<PhaseCost> out;
  if (s.empty()) return out;
  for (const auto& ph : phases) {
    PhaseCost c;
    c.name = ph.name;
    const std::size_t a = at_or_before(s, ph.t0), b = at_or_before(s, ph.t1);
    c.t0 = s[a].time, c.t1 = s[b].time;
    c.steps = s[b].step - s[a].step;
    c.wall = s[b].wall - s[a].wall;
    c.particle_steps = s[b].particle_steps - s[a].particle_steps;
    c.speed = c.wall > 0.0 ? c.particle_steps / c.wall : 0.0;
    c.rebuilds = s[b].rebuilds - s[a].rebuilds;
    c.steps_per_rebuild = c.rebuilds > 0.0 ? static_cast<double>(c.steps) / c.rebuilds : 0.0;
    // Means over the stretch: the counts at the end of each interval between samples, weighted
    // by its steps.
    double w = 0.0, np = 0.0, nc = 0.0, nwc = 0.0, ne = 0.0;
    for (std::size_t k = a; k < b; ++k) {
      const double n = static_cast<double>(s[k + 1].step - s[k].step);
      const ProfileSample& m = s[k + 1];
      w += n, np += n * m.particles, nc += n * m.contacts, nwc += n * m.wall_contacts, ne += n * m.entries;
    }
    if (w > 0.0) {
      c.mean_particles = np / w;
      c.contacts_per_particle = share(nc, np);
      c.wall_contacts_per_particle = share(nwc, np);
      c.entries_per_particle = share(ne, np);
    }
    c.neighbor = share(s[b].neighbor - s[a].neighbor, c.wall);
    c.pairs = share(s[b].pairs - s[a].pairs, c.wall);
    c.walls = share(s[b].walls - s[a].walls, c.wall);
    c.integrate = share(s[b].integrate - s[a].integrate, c.wall);
    c.other = c.wall > 0.0 ? std::max(0.0, 1.0 - c.neighbor - c.pairs - c.walls - c.integrate) : 0.0;
    out.push_back(c);
  }
  return out;
}

void write_profile_csv(const std::string& path, const std::vector<ProfileSample>& samples) {
  std::ostringstream t;
  t << "step,time_s,wall_s,particles,removed,contacts,wall_contacts,list_entries,rebuilds,neighbor_s,pairs_s,walls_s,"
       "integrate_s,particle_steps\n";
  // Shortest round-trip text: a reader can find the boundary samples by their exact times.
  const auto n = [](double v) { return schema::number_text(v); };
  for (const auto& s : samples)
    t << s.step << ',' << n(s.time) << ',' << n(s.wall) << ',' << n(s.particles) << ',' << n(s.removed) << ','
      << n(s.contacts) << ',' << n(s.wall_contacts) << ',' << n(s.entries) << ',' << n(s.rebuilds) << ','
      << n(s.neighbor) << ',' << n(s.pairs) << ',' << n(s.walls) << ',' << n(s.integrate) << ','
      << n(s.particle_steps) << '\n';
  schema::write_file_atomically(path, t.str(), "run profile");
}

void write_profile_json(const std::string& path, const std::vector<PhaseCost>& phases,
                        const std::vector<ProfileSample>& samples) {
  nlohmann::json j;
  j["schema"] = "jamscope.profile/1";
  j["units"] = "SI; shares are fractions of each phase's wall time; speed in particle-steps per wall second";
  j["samples"] = samples.size();
  j["first_step"] = samples.empty() ? 0 : samples.front().step;  // > 0: resumed from a checkpoint without a profile
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& c : phases)
    arr.push_back({{"name", c.name},
                   {"t0", c.t0},
                   {"t1", c.t1},
                   {"steps", c.steps},
                   {"wall_s", c.wall},
                   {"particle_steps", c.particle_steps},
                   {"speed", c.speed},
                   {"mean_particles", c.mean_particles},
                   {"contacts_per_particle", c.contacts_per_particle},
                   {"wall_contacts_per_particle", c.wall_contacts_per_particle},
                   {"list_entries_per_particle", c.entries_per_particle},
                   {"rebuilds", c.rebuilds},
                   {"steps_per_rebuild", c.steps_per_rebuild},
                   {"share", {{"neighbor", c.neighbor}, {"pairs", c.pairs}, {"walls_and_sums", c.walls},
                              {"integrate", c.integrate}, {"other", c.other}}}});
  j["phases"] = arr;
  schema::write_file_atomically(path, j.dump(2) + "\n", "run profile");
}

std::string phase_table(const std::vector<PhaseCost>& phases) {
  std::ostringstream t;
  char line[320];
  std::snprintf(line, sizeof line, "  %-11s %9s %9s %8s %7s %10s %8s %6s %6s %7s   %s\n", "phase", "sim [ms]", "steps",
                "wall [s]", "share", "p-steps/s", "parts", "c/p", "e/p", "st/reb",
                "neighbour / pairs / walls+sums / integrate / other");
  t << line;
  double total = 0.0;
  for (const auto& c : phases) total += c.wall;
  for (const auto& c : phases) {
    std::snprintf(line, sizeof line,
                  "  %-11s %9.2f %9lld %8.1f %6.1f%% %10.3g %8.0f %6.2f %6.2f %7.1f   %4.1f / %4.1f / %4.1f / %4.1f / %4.1f %%\n",
                  c.name.c_str(), 1e3 * (c.t1 - c.t0), static_cast<long long>(c.steps), c.wall,
                  100.0 * share(c.wall, total), c.speed, c.mean_particles, c.contacts_per_particle,
                  c.entries_per_particle, c.steps_per_rebuild, 100.0 * c.neighbor, 100.0 * c.pairs,
                  100.0 * c.walls, 100.0 * c.integrate, 100.0 * c.other);
    t << line;
  }
  return t.str();
}

}  // namespace jam
