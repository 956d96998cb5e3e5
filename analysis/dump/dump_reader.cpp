// The analysis side of the dump schema. Structure is checked once, up front, by
// schema::check_dump; this file only reads what the check has vouched for and checks the
// values themselves (finite numbers, sensible ids) as it reads them, so one bad frame is
// reported with its dataset, row and time rather than surfacing as a NaN in a result.
#include "analysis/dump/dump_reader.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_set>
#include <utility>

#include "sim/schema/h5_file.hpp"
#include "sim/schema/io_message.hpp"
#include "sim/schema/schema.hpp"
#include "sim/schema/schema_check.hpp"

namespace jam::dump {

namespace sc = jam::schema;

namespace {

constexpr std::size_t none = std::numeric_limits<std::size_t>::max();

std::string child(const char* group, const char* leaf) { return std::string(group) + "/" + leaf; }

// Index of the time nearest t in a strictly increasing, non-empty list (earlier on a tie).
std::size_t nearest_index(const std::vector<double>& times, double t) {
  const auto it = std::lower_bound(times.begin(), times.end(), t);
  if (it == times.begin()) return 0;
  if (it == times.end()) return times.size() - 1;
  const auto hi = static_cast<std::size_t>(it - times.begin());
  const std::size_t lo = hi - 1;
  return (t - times[lo] <= times[hi] - t) ? lo : hi;
}

Vec3 row3(const std::vector<double>& v, std::size_t r) {
  return {v[3 * r], v[3 * r + 1], v[3 * r + 2]};
}

const char* axis(std::size_t c) { return c == 0 ? "x" : c == 1 ? "y" : "z"; }

std::vector<Vec3> to_vec3(const std::vector<double>& v) {
  std::vector<Vec3> out(v.size() / 3);
  for (std::size_t r = 0; r < out.size(); ++r) out[r] = row3(v, r);
  return out;
}

// Text for a missing-group note: what is ruled out without it.
const char* ruled_out(const char* group) {
  const std::string g = group;
  if (g == sc::contacts) {
    return "no /contacts group: contact networks are unavailable, so jammed clusters and "
           "force chains (jamming.events[].clusters) are skipped";
  }
  if (g == sc::timeseries) {
    return "no /timeseries group: no base/blade force signal, so jamming events (jamming.*) "
           "and the force-vs-layer mapping are skipped";
  }
  return "no /parameters group: the case values (gap_height, blade_speed, blade_thickness, "
         "base_type, d90) are null, and the layer region (layer_x_min/max), x_layer "
         "(motion_start_time, blade_start_x, blade_thickness, blade_speed) and largest_to_gap "
         "(gap_height) cannot be computed";
}

}  // namespace

struct Dump::Impl {
  h5::File file;
  sc::SchemaReport report;
  Presence has;
  std::vector<std::string> notes;
  Parameters parameters;

  std::vector<double> particle_times;
  std::vector<std::int64_t> particle_steps;
  std::vector<double> radius;
  std::vector<std::int64_t> species;

  std::array<bool, 3> periodic{};
  std::vector<double> edges;        // [T_box, 3]
  std::vector<double> edges_times;  // [T_box]; empty for a fixed box
  Vec3 origin{};

  std::vector<double> contact_times;
  std::vector<std::int64_t> contact_steps;
  std::vector<std::int64_t> offsets;
  std::vector<std::size_t> contact_particle_frame;  // per contact frame; none without frames

  // The particle table of the last particle frame a contact frame needed: consecutive
  // contact frames usually share it, and it costs a read of N positions and ids.
  mutable std::size_t cached_frame = none;
  mutable std::vector<network::Particle> cached_particles;

  explicit Impl(h5::File f) : file(std::move(f)) {}

  const std::string& path() const { return file.path(); }

  [[noreturn]] void fail(const std::string& object, const std::string& expected,
                         const std::string& got) const {
    sc::throw_io_error(path(), object, expected, got);
  }

  Vec3 edges_at(double t) const {
    if (edges_times.empty()) return row3(edges, 0);
    return row3(edges, nearest_index(edges_times, t));
  }

  Vec3 period_at(double t) const {
    const Vec3 e = edges_at(t);
    Vec3 p{};
    for (std::size_t c = 0; c < 3; ++c) p[c] = periodic[c] ? e[c] : 0.0;
    return p;
  }

  // ---- loading at open (index arrays and small per-slot data)

  void load_particles() {
    particle_times = file.read_doubles(child(sc::position, sc::time));
    particle_steps = file.read_ints(child(sc::position, sc::step));
    radius = file.read_doubles(sc::radius);
    species = file.read_ints(sc::species);
    for (std::size_t s = 0; s < radius.size(); ++s) {
      if (!std::isfinite(radius[s]) || radius[s] < 0.0) {
        fail(sc::radius, "finite radii >= 0 [m]",
             sc::number_text(radius[s]) + " at slot " + std::to_string(s));
      }
    }
    for (const char* element : {sc::velocity, sc::angular_velocity}) {
      const std::string v = child(element, sc::value);
      if (file.dataset_type(v) == h5::Type::float32) {
        notes.push_back(v + " is stored as float32 (read as float64, about 7 significant digits)");
      }
    }
    if (particle_times.empty()) {
      notes.emplace_back(
          "no particle frames: the layer analysis (layer.*) has nothing to judge "
          "and contact frames have no particle table");
    }
  }

  void load_box() {
    const auto boundary = file.read_strings_attribute(sc::box, sc::boundary_attr);
    for (std::size_t c = 0; c < 3; ++c) periodic[c] = boundary[c] == sc::boundary_periodic;
    if (file.is_dataset(sc::box_edges)) {
      edges = file.read_doubles(sc::box_edges);
    } else {
      edges = file.read_doubles(child(sc::box_edges, sc::value));
      edges_times = file.read_doubles(child(sc::box_edges, sc::time));
    }
    const std::string edges_name =
        edges_times.empty() ? std::string(sc::box_edges) : child(sc::box_edges, sc::value);
    for (std::size_t i = 0; i < edges.size(); ++i) {
      const std::size_t c = i % 3;
      if (!std::isfinite(edges[i]) || (periodic[c] && !(edges[i] > 0.0))) {
        fail(edges_name,
             std::string("finite box lengths, > 0 along the periodic ") + axis(c) + " axis",
             sc::number_text(edges[i]) + " at row " + std::to_string(i / 3) + ", " + axis(c));
      }
    }
    const auto o = file.read_doubles(sc::box_origin);
    origin = row3(o, 0);
  }

  void load_contacts() {
    contact_times = file.read_doubles(sc::contacts_time);
    contact_steps = file.read_ints(sc::contacts_step);
    offsets = file.read_ints(sc::contacts_offset);
    contact_particle_frame.assign(contact_times.size(), none);
    if (particle_times.empty()) return;
    double worst = 0.0;
    for (std::size_t k = 0; k < contact_times.size(); ++k) {
      const std::size_t p = nearest_index(particle_times, contact_times[k]);
      contact_particle_frame[k] = p;
      worst = std::max(worst, std::abs(particle_times[p] - contact_times[k]));
    }
    if (worst > 0.0) {
      notes.push_back(
          "contact frames are not all at particle-frame times: each takes its "
          "particle table from the particle frame nearest in time (at most " +
          sc::number_text(worst) + " s apart)");
    }
  }

  void load_parameters() {
    Parameters& p = parameters;
    p.walls = {{sc::base_wall_id, sc::base_wall_name}, {sc::blade_wall_id, sc::blade_wall_name}};
    if (!has.parameters) return;
    namespace pm = sc::param;
    using Number = std::optional<double> Parameters::*;
    using Text = std::optional<std::string> Parameters::*;
    const std::pair<const char*, Number> numbers[] = {
        {pm::gap_height, &Parameters::gap_height},
        {pm::blade_speed, &Parameters::blade_speed},
        {pm::blade_thickness, &Parameters::blade_thickness},
        {pm::lift_start_time, &Parameters::lift_start_time},
        {pm::motion_start_time, &Parameters::motion_start_time},
        {pm::blade_start_x, &Parameters::blade_start_x},
        {pm::base_top_z, &Parameters::base_top_z},
        {pm::base_roughness_ra, &Parameters::base_roughness_ra},
        {pm::layer_x_min, &Parameters::layer_x_min},
        {pm::layer_x_max, &Parameters::layer_x_max},
        {pm::d90, &Parameters::d90},
        {pm::surface_energy, &Parameters::surface_energy},
        {pm::time_step, &Parameters::time_step}};
    const std::pair<const char*, Text> texts[] = {
        {pm::base_type, &Parameters::base_type},
        {pm::surface_energy_convention, &Parameters::surface_energy_convention},
        {pm::config, &Parameters::config}};
    for (const auto& [name, member] : numbers) {
      if (!file.has_attribute(sc::parameters, name)) continue;
      const double v = file.read_double_attribute(sc::parameters, name);
      if (!std::isfinite(v)) {
        fail(std::string(sc::parameters) + " attr " + name, "a finite number (SI)",
             sc::number_text(v));
      }
      p.*member = v;
    }
    for (const auto& [name, member] : texts) {
      if (file.has_attribute(sc::parameters, name))
        p.*member = file.read_string_attribute(sc::parameters, name);
    }
    if (file.has_attribute(sc::parameters, pm::seed))
      p.seed = file.read_int_attribute(sc::parameters, pm::seed);
    if (file.exists(sc::parameters_walls)) {
      for (const auto& name : file.attribute_names(sc::parameters_walls)) {
        p.walls[std::stoll(name)] = file.read_string_attribute(sc::parameters_walls, name);
      }
    }
    if (!report.missing_parameters.empty()) {
      std::string list;
      for (const auto& m : report.missing_parameters) list += (list.empty() ? "" : ", ") + m;
      notes.push_back("/parameters lacks " + list + ": results that need them are null");
    }
  }

  // ---- frames

  // Occupied slots of particle frame k; velocities only when asked (contact frames need
  // positions alone).
  ParticleFrame read_frame(std::size_t k, bool with_velocities) const {
    if (k >= particle_times.size()) {
      throw std::out_of_range(path() + ": particle frame " + std::to_string(k) + " of " +
                              std::to_string(particle_times.size()));
    }
    const std::string pos_name = child(sc::position, sc::value);
    const std::string id_name = child(sc::id, sc::value);
    const std::string vel_name = child(sc::velocity, sc::value);
    const std::string ang_name = child(sc::angular_velocity, sc::value);
    const auto ids = file.read_ints(id_name, k, 1);
    const auto pos = file.read_doubles(pos_name, k, 1);
    std::vector<double> vel, ang;
    if (with_velocities) {
      vel = file.read_doubles(vel_name, k, 1);
      ang = file.read_doubles(ang_name, k, 1);
    }
    ParticleFrame f;
    f.index = k;
    f.step = particle_steps[k];
    f.time = particle_times[k];
    f.box_edges = edges_at(f.time);
    f.box_origin = origin;
    f.period = period_at(f.time);
    const std::string where =
        " at frame " + std::to_string(k) + " (t = " + sc::number_text(f.time) + " s)";
    std::unordered_set<std::int64_t> seen;
    seen.reserve(ids.size());
    auto finite_row = [&](const std::vector<double>& v, std::size_t s, const std::string& name,
                          std::int64_t pid) {
      for (std::size_t c = 0; c < 3; ++c) {
        if (!std::isfinite(v[3 * s + c])) {
          fail(name, "finite values in occupied slots",
               sc::number_text(v[3 * s + c]) + where + ", slot " + std::to_string(s) + " (id " +
                   std::to_string(pid) + "), " + axis(c));
        }
      }
    };
    for (std::size_t s = 0; s < ids.size(); ++s) {
      const std::int64_t pid = ids[s];
      if (pid == sc::empty_slot_id) continue;
      if (pid < 0) {
        fail(id_name, "ids >= 0, or -1 for an empty slot",
             std::to_string(pid) + where + ", slot " + std::to_string(s));
      }
      if (!seen.insert(pid).second) {
        fail(id_name, "unique ids in a frame", "id " + std::to_string(pid) + " twice" + where);
      }
      if (!(radius[s] > 0.0)) {
        fail(sc::radius, "a positive radius for every occupied slot",
             sc::number_text(radius[s]) + " at slot " + std::to_string(s) + " (id " +
                 std::to_string(pid) + ")" + where);
      }
      finite_row(pos, s, pos_name, pid);
      f.slot.push_back(s);
      f.id.push_back(pid);
      f.position.push_back(row3(pos, s));
      f.radius.push_back(radius[s]);
      f.species.push_back(species[s]);
      if (with_velocities) {
        finite_row(vel, s, vel_name, pid);
        finite_row(ang, s, ang_name, pid);
        f.velocity.push_back(row3(vel, s));
        f.angular_velocity.push_back(row3(ang, s));
      }
    }
    return f;
  }

  const std::vector<network::Particle>& particles_of(std::size_t k) const {
    if (k != cached_frame) {
      const ParticleFrame f = read_frame(k, false);
      cached_particles.clear();
      cached_particles.reserve(f.size());
      for (std::size_t i = 0; i < f.size(); ++i) {
        cached_particles.push_back({f.id[i], f.position[i], f.radius[i]});
      }
      cached_frame = k;
    }
    return cached_particles;
  }

  std::vector<network::ContactFrame> read_contacts(std::size_t first, std::size_t count) const {
    const std::size_t c_frames = contact_times.size();
    if (first > c_frames || count > c_frames - first) {
      throw std::out_of_range(path() + ": contact frames " + std::to_string(first) + ".." +
                              std::to_string(first + count) + " of " + std::to_string(c_frames));
    }
    if (count == 0) return {};
    const auto r0 = static_cast<std::size_t>(offsets[first]);
    const auto n = static_cast<std::size_t>(offsets[first + count]) - r0;
    const auto pair = file.read_ints(sc::contacts_pair, r0, n);
    const auto fn = file.read_doubles(sc::contacts_normal_force, r0, n);
    const auto ft = file.read_doubles(sc::contacts_tangential_force, r0, n);
    const auto pt = file.read_doubles(sc::contacts_point, r0, n);
    const auto ov = file.read_doubles(sc::contacts_overlap, r0, n);

    // Row -> frame for messages (rare path: only on a bad value).
    auto frame_of = [&](std::size_t row) {
      const auto it =
          std::upper_bound(offsets.begin(), offsets.end(), static_cast<std::int64_t>(row));
      return static_cast<std::size_t>(it - offsets.begin()) - 1;
    };
    auto bad = [&](const char* name, std::size_t row, double v, const char* comp) {
      const std::size_t k = frame_of(row);
      fail(name, "finite values",
           sc::number_text(v) + " at row " + std::to_string(row) + " (contact frame " +
               std::to_string(k) + ", t = " + sc::number_text(contact_times[k]) + " s)" + comp);
    };
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t row = r0 + i;
      for (std::size_t c = 0; c < 3; ++c) {
        const std::string comp = std::string(", ") + axis(c);
        if (!std::isfinite(fn[3 * i + c]))
          bad(sc::contacts_normal_force, row, fn[3 * i + c], comp.c_str());
        if (!std::isfinite(ft[3 * i + c]))
          bad(sc::contacts_tangential_force, row, ft[3 * i + c], comp.c_str());
        if (!std::isfinite(pt[3 * i + c]))
          bad(sc::contacts_point, row, pt[3 * i + c], comp.c_str());
      }
      if (!std::isfinite(ov[i])) bad(sc::contacts_overlap, row, ov[i], "");
      if (pair[2 * i] < 0) {
        fail(sc::contacts_pair, "a particle id >= 0 in the first column (walls only in the second)",
             std::to_string(pair[2 * i]) + " at row " + std::to_string(row));
      }
    }

    std::vector<network::ContactFrame> frames(count);
    for (std::size_t j = 0; j < count; ++j) {
      const std::size_t k = first + j;
      network::ContactFrame& f = frames[j];
      f.time = contact_times[k];
      f.period = period_at(f.time);
      const auto b = static_cast<std::size_t>(offsets[k]) - r0;
      const auto e = static_cast<std::size_t>(offsets[k + 1]) - r0;
      f.contacts.resize(e - b);
      for (std::size_t i = b; i < e; ++i) {
        network::Contact& c = f.contacts[i - b];
        c.id_a = pair[2 * i];
        c.id_b = pair[2 * i + 1];
        c.normal_force = row3(fn, i);
        c.tangential_force = row3(ft, i);
        c.point = row3(pt, i);
        c.overlap = ov[i];
      }
      if (contact_particle_frame[k] != none) f.particles = particles_of(contact_particle_frame[k]);
    }
    return frames;
  }

  Timeseries read_timeseries() const {
    if (!has.timeseries) {
      fail(sc::timeseries, "a /timeseries group", "none (the dump has no high-rate wall signals)");
    }
    Timeseries ts;
    ts.time = file.read_doubles(report.timeseries_time);
    const std::string own_step = child(sc::base_force, sc::step);
    ts.step = file.read_ints(file.exists(own_step) ? own_step : std::string(sc::timeseries_step));
    const std::pair<const char*, std::vector<Vec3> Timeseries::*> signals[] = {
        {sc::base_force, &Timeseries::base_force},
        {sc::blade_force, &Timeseries::blade_force},
        {sc::blade_position, &Timeseries::blade_position}};
    for (const auto& [element, member] : signals) {
      const std::string name = child(element, sc::value);
      const auto v = file.read_doubles(name);
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (!std::isfinite(v[i])) {
          fail(name, "finite values (NaN/Inf in a signal)",
               sc::number_text(v[i]) + " at row " + std::to_string(i / 3) +
                   " (t = " + sc::number_text(ts.time[i / 3]) + " s), " + axis(i % 3));
        }
      }
      ts.*member = to_vec3(v);
    }
    return ts;
  }
};

Dump::Dump(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Dump::Dump(Dump&&) noexcept = default;
Dump& Dump::operator=(Dump&&) noexcept = default;
Dump::~Dump() = default;

const std::string& Dump::path() const { return impl_->path(); }
const Presence& Dump::has() const { return impl_->has; }
const std::vector<std::string>& Dump::notes() const { return impl_->notes; }
const Parameters& Dump::parameters() const { return impl_->parameters; }

std::size_t Dump::slot_count() const { return impl_->radius.size(); }
std::size_t Dump::particle_frame_count() const { return impl_->particle_times.size(); }
const std::vector<double>& Dump::particle_times() const { return impl_->particle_times; }
const std::vector<std::int64_t>& Dump::particle_steps() const { return impl_->particle_steps; }
ParticleFrame Dump::read_particle_frame(std::size_t k) const { return impl_->read_frame(k, true); }

std::size_t Dump::nearest_particle_frame(double t) const {
  if (impl_->particle_times.empty()) {
    throw std::out_of_range(path() + ": no particle frames to choose from");
  }
  return nearest_index(impl_->particle_times, t);
}

std::size_t Dump::contact_frame_count() const { return impl_->contact_times.size(); }
const std::vector<double>& Dump::contact_times() const { return impl_->contact_times; }
const std::vector<std::int64_t>& Dump::contact_steps() const { return impl_->contact_steps; }

std::size_t Dump::contact_count(std::size_t k) const {
  if (k >= impl_->contact_times.size()) {
    throw std::out_of_range(path() + ": contact frame " + std::to_string(k) + " of " +
                            std::to_string(impl_->contact_times.size()));
  }
  return static_cast<std::size_t>(impl_->offsets[k + 1] - impl_->offsets[k]);
}

network::ContactFrame Dump::read_contact_frame(std::size_t k) const {
  if (k >= impl_->contact_times.size()) {
    throw std::out_of_range(path() + ": contact frame " + std::to_string(k) + " of " +
                            std::to_string(impl_->contact_times.size()));
  }
  return std::move(impl_->read_contacts(k, 1).front());
}

std::vector<network::ContactFrame> Dump::read_contact_frames(std::size_t first,
                                                             std::size_t count) const {
  return impl_->read_contacts(first, count);
}

std::size_t Dump::particle_frame_for_contact_frame(std::size_t k) const {
  if (k >= impl_->contact_times.size() || impl_->contact_particle_frame[k] == none) {
    throw std::out_of_range(path() + ": contact frame " + std::to_string(k) +
                            " has no particle frame");
  }
  return impl_->contact_particle_frame[k];
}

Timeseries Dump::read_timeseries() const { return impl_->read_timeseries(); }

Dump open_dump(const std::string& path) {
  h5::File file = h5::File::open(path);
  sc::SchemaReport report = sc::check_dump(file);
  sc::throw_if_invalid(report);
  auto impl = std::make_unique<Dump::Impl>(std::move(file));
  impl->has = {report.has_contacts, report.has_timeseries, report.has_parameters,
               report.has_observables};
  impl->report = std::move(report);
  for (const char* group : {sc::contacts, sc::timeseries, sc::parameters}) {
    const bool present = group == sc::contacts     ? impl->has.contacts
                         : group == sc::timeseries ? impl->has.timeseries
                                                   : impl->has.parameters;
    if (!present) impl->notes.emplace_back(ruled_out(group));
  }
  impl->load_particles();
  impl->load_box();
  if (impl->has.contacts) impl->load_contacts();
  impl->load_parameters();
  return Dump(std::move(impl));
}

}  // namespace jam::dump
