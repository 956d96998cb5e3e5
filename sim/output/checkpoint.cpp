#include "sim/output/checkpoint.hpp"

#include "sim/core/neighbor_update.hpp"

#include <cstdio>
#include <filesystem>
#include <span>
#include <system_error>
#include <vector>

#include "sim/schema/errors.hpp"
#include "sim/schema/h5_file.hpp"
#include "sim/schema/atomic_file.hpp"

namespace jam {

namespace {

constexpr const char* kFormat = "jamscope-checkpoint";
constexpr std::int64_t kVersion = 2;  // 2: the deepest-overlap record
constexpr const char* kCounters = "/counters";
constexpr const char* kOutputState = "/output_state";

// ------------------------------------------------------------------ writing

void put(h5::File& f, const std::string& path, const std::vector<Vec3>& v) {
  std::vector<double> flat;
  flat.reserve(3 * v.size());
  for (const Vec3& x : v) flat.insert(flat.end(), {x.x(), x.y(), x.z()});
  f.write_dataset(path, {v.size(), 3}, std::span<const double>(flat));
}
void put(h5::File& f, const std::string& path, const std::vector<double>& v) {
  f.write_dataset(path, {v.size()}, std::span<const double>(v));
}
void put(h5::File& f, const std::string& path, const std::vector<std::int64_t>& v) {
  f.write_dataset(path, {v.size()}, std::span<const std::int64_t>(v));
}
// The h5 layer stores 64- and 32-bit integers; narrower and unsigned ones widen.
void put(h5::File& f, const std::string& path, const std::vector<std::uint32_t>& v) {
  put(f, path, std::vector<std::int64_t>(v.begin(), v.end()));
}
void put(h5::File& f, const std::string& path, const std::vector<std::uint8_t>& v) {
  const std::vector<std::int32_t> wide(v.begin(), v.end());
  f.write_dataset(path, {v.size()}, std::span<const std::int32_t>(wide));
}
void put(h5::File& f, const std::string& path, const std::vector<int>& v) {
  const std::vector<std::int32_t> wide(v.begin(), v.end());
  f.write_dataset(path, {v.size()}, std::span<const std::int32_t>(wide));
}
void put(h5::File& f, const std::string& group, const std::vector<ContactHistory>& h) {
  std::vector<Vec3> xi, m;
  std::vector<double> a;
  xi.reserve(h.size());
  m.reserve(h.size());
  a.reserve(h.size());
  for (const auto& c : h) {
    xi.push_back(c.xi);
    m.push_back(c.m_roll);
    a.push_back(c.sqrt_a);
  }
  put(f, group + "/hist_xi", xi);
  put(f, group + "/hist_m_roll", m);
  put(f, group + "/hist_sqrt_a", a);
}

// ------------------------------------------------------------------ reading

struct Reader {
  const h5::File& f;
  const std::string& path;

  [[noreturn]] void fail(const std::string& what) const { throw IoError(path + ": " + what); }

  std::size_t rows(const std::string& ds, std::size_t columns) const {
    const h5::Shape s = f.shape(ds);
    const bool ok = columns == 0 ? s.size() == 1 : (s.size() == 2 && s[1] == columns);
    if (!ok) fail(ds + ": expected " + (columns == 0 ? "[n]" : "[n, " + std::to_string(columns) + "]") +
                  ", got " + h5::shape_text(s));
    return s[0];
  }
  void want(const std::string& ds, std::size_t got, std::size_t expected) const {
    if (got != expected)
      fail(ds + ": expected " + std::to_string(expected) + " rows, got " + std::to_string(got));
  }

  std::vector<Vec3> vec3(const std::string& ds, std::size_t n) const {
    want(ds, rows(ds, 3), n);
    const auto flat = f.read_doubles(ds);
    std::vector<Vec3> out(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
    return out;
  }
  std::vector<double> doubles(const std::string& ds, std::size_t n) const {
    want(ds, rows(ds, 0), n);
    return f.read_doubles(ds);
  }
  std::vector<std::int64_t> ints(const std::string& ds, std::size_t n) const {
    want(ds, rows(ds, 0), n);
    return f.read_ints(ds);
  }
  // Unsigned indices, each below `bound`.
  std::vector<std::uint32_t> indices(const std::string& ds, std::size_t n, std::size_t bound) const {
    const auto v = ints(ds, n);
    std::vector<std::uint32_t> out(v.size());
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (v[k] < 0 || static_cast<std::uint64_t>(v[k]) > bound)
        fail(ds + ": expected indices in 0.." + std::to_string(bound) + ", got " + std::to_string(v[k]) +
             " at row " + std::to_string(k));
      out[k] = static_cast<std::uint32_t>(v[k]);
    }
    return out;
  }
  std::vector<std::uint8_t> flags(const std::string& ds, std::size_t n) const {
    const auto v = ints(ds, n);
    return {v.begin(), v.end()};
  }
  std::vector<ContactHistory> hist(const std::string& group, std::size_t n) const {
    const auto xi = vec3(group + "/hist_xi", n), m = vec3(group + "/hist_m_roll", n);
    const auto a = doubles(group + "/hist_sqrt_a", n);
    std::vector<ContactHistory> out(n);
    for (std::size_t k = 0; k < n; ++k) out[k] = ContactHistory{xi[k], m[k], a[k]};
    return out;
  }
  // CSR row offsets: n + 1 of them, from 0, non-decreasing, ending at the entry count.
  std::vector<std::uint32_t> offsets(const std::string& ds, std::size_t n, std::size_t entries) const {
    const auto o = indices(ds, n + 1, entries);
    for (std::size_t k = 0; k + 1 < o.size(); ++k)
      if (o[k] > o[k + 1]) fail(ds + ": expected non-decreasing row offsets, got a decrease at row " + std::to_string(k));
    if (o.front() != 0 || o.back() != entries)
      fail(ds + ": expected offsets from 0 to " + std::to_string(entries) + ", got " + std::to_string(o.front()) +
           " to " + std::to_string(o.back()));
    return o;
  }
};

std::int64_t particles_at_start(const World& world) { return static_cast<std::int64_t>(world.p.size()) + world.removed; }

std::int64_t grid_cells(const World& world) {
  return static_cast<std::int64_t>(world.grid.nx) * world.grid.ny * world.grid.nz;
}

h5::File open_checkpoint(const std::string& path) {
  h5::File f = h5::File::open(path);
  if (!f.has_attribute("/", "format") || f.read_string_attribute("/", "format") != kFormat)
    throw IoError(path + ": expected a jamscope checkpoint (attr format = \"" + kFormat + "\"), got another HDF5 file");
  const std::int64_t v = f.read_int_attribute("/", "version");
  if (v != kVersion)
    throw IoError(path + ": expected checkpoint version " + std::to_string(kVersion) + ", got " + std::to_string(v));
  return f;
}

CheckpointTags read_tags(const h5::File& f) {
  CheckpointTags t;
  t.fingerprint = f.read_string_attribute("/", "fingerprint");
  for (const auto& name : f.attribute_names(kCounters)) t.counters[name] = f.read_int_attribute(kCounters, name);
  if (f.exists(kOutputState)) {
    // Each list is written only when it has a name in it (HDF5 holds no empty string list).
    if (f.has_attribute(kOutputState, "reals"))
      for (const auto& name : f.read_strings_attribute(kOutputState, "reals"))
        t.reals[name] = f.read_doubles(std::string(kOutputState) + "/reals_" + name);
    if (f.has_attribute(kOutputState, "ints"))
      for (const auto& name : f.read_strings_attribute(kOutputState, "ints"))
        t.ints[name] = f.read_ints(std::string(kOutputState) + "/ints_" + name);
  }
  return t;
}

void write_checkpoint_file(const std::string& tmp, const World& world, const CheckpointTags& tags) {
  {
    h5::File f = h5::File::create(tmp);
    f.write_string_attribute("/", "format", kFormat);
    f.write_int_attribute("/", "version", kVersion);
    f.write_int_attribute("/", "step", world.step);
    f.write_double_attribute("/", "time", world.time);
    f.write_double_attribute("/", "time_step", world.dt);
    f.write_int_attribute("/", "removed", world.removed);
    f.write_double_attribute("/", "overlap_deepest", world.overlap.deepest);
    f.write_int_attribute("/", "overlap_step", world.overlap.step);
    f.write_int_attribute("/", "overlap_id_i", world.overlap.id_i);
    f.write_int_attribute("/", "overlap_id_j", world.overlap.id_j);
    f.write_int_attribute("/", "overlap_deep_pair_steps", world.overlap.deep_pair_steps);
    f.write_int_attribute("/", "needs_rebuild", world.needs_rebuild ? 1 : 0);
    f.write_int_attribute("/", "rebuilds", world.timers.rebuilds);
    // Wall-clock timers only feed the summary's time split; kept so it covers the whole run.
    f.write_double_attribute("/", "timer_neighbor", world.timers.neighbor);
    f.write_double_attribute("/", "timer_force", world.timers.force);
    f.write_double_attribute("/", "timer_integrate", world.timers.integrate);
    f.write_double_attribute("/", "timer_pairs", world.timers.pairs);
    // What the World it loads into must agree on (it comes from the Scene, not from here).
    f.write_int_attribute("/", "particles_at_start", particles_at_start(world));
    f.write_int_attribute("/", "walls", static_cast<std::int64_t>(world.walls.size()));
    f.write_int_attribute("/", "rough_caps", static_cast<std::int64_t>(world.rough.centres.size()));
    f.write_int_attribute("/", "grid_cells", grid_cells(world));
    f.write_string_attribute("/", "fingerprint", tags.fingerprint);
    f.create_group(kCounters);
    for (const auto& [name, value] : tags.counters) f.write_int_attribute(kCounters, name, value);
    if (!tags.reals.empty() || !tags.ints.empty()) {
      f.create_group(kOutputState);
      std::vector<std::string> reals, ints;
      for (const auto& [name, v] : tags.reals) {
        reals.push_back(name);
        f.write_dataset(std::string(kOutputState) + "/reals_" + name, {v.size()}, std::span<const double>(v));
      }
      for (const auto& [name, v] : tags.ints) {
        ints.push_back(name);
        f.write_dataset(std::string(kOutputState) + "/ints_" + name, {v.size()}, std::span<const std::int64_t>(v));
      }
      if (!reals.empty()) f.write_strings_attribute(kOutputState, "reals", reals);
      if (!ints.empty()) f.write_strings_attribute(kOutputState, "ints", ints);
    }

    const Particles& p = world.p;
    put(f, "/particles/x", p.x);
    put(f, "/particles/v", p.v);
    put(f, "/particles/w", p.omega);
    put(f, "/particles/f", p.force);
    put(f, "/particles/t", p.torque);
    put(f, "/particles/radius", p.radius);
    put(f, "/particles/mass", p.mass);
    put(f, "/particles/inv_mass", p.inv_mass);
    put(f, "/particles/inertia", p.inertia);
    put(f, "/particles/inv_inertia", p.inv_inertia);
    put(f, "/particles/inv_radius", p.inv_radius);
    put(f, "/particles/inv_roll_mass", p.inv_roll_mass);
    put(f, "/particles/species", p.species);
    put(f, "/particles/id", p.id);
    put(f, "/x_at_build", world.x_at_build);
    put(f, "/removed_ids", world.removed_ids);

    put(f, "/pairs/start", world.nl.start);
    put(f, "/pairs/j", world.nl.j);
    put(f, "/pairs/rev_start", world.nl.rev_start);
    put(f, "/pairs/rev_entry", world.nl.rev_entry);
    put(f, "/pairs", world.nl.hist);
    put(f, "/pairs/active", world.nl.active);
    // In entry order, as the other per-entry arrays (the list holds them by reverse slot).
    {
      std::vector<Vec3> force(world.nl.j.size()), torque_j(world.nl.j.size());
      for (std::uint32_t k = 0; k < world.nl.j.size(); ++k) force[k] = world.nl.force_of(k), torque_j[k] = world.nl.torque_j_of(k);
      put(f, "/pairs/force", force);
      put(f, "/pairs/torque_j", torque_j);
    }

    put(f, "/caps/start", world.caps.start);
    put(f, "/caps/cap", world.caps.cap);
    put(f, "/caps", world.caps.hist);
    put(f, "/caps/active", world.caps.active);
    put(f, "/caps/force", world.caps.force);

    put(f, "/wall_contacts", world.wall_contacts.hist);
    put(f, "/wall_contacts/active", world.wall_contacts.active);
    put(f, "/wall_contacts/force", world.wall_contacts.force);

    std::vector<Vec3> force, offset, velocity;
    for (const Wall& wall : world.walls) {
      force.push_back(wall.force);
      offset.push_back(wall.offset);
      velocity.push_back(wall.velocity);
    }
    put(f, "/walls/force", force);
    put(f, "/walls/offset", offset);
    put(f, "/walls/velocity", velocity);
    f.close();
  }
}

}  // namespace

void save_checkpoint(const std::string& path, const World& world, const CheckpointTags& tags) {
  schema::write_through_temporary(path, "checkpoint",
                                  [&](const std::filesystem::path& tmp) { write_checkpoint_file(tmp.string(), world, tags); });
}

CheckpointInfo read_checkpoint_info(const std::string& path) {
  const h5::File f = open_checkpoint(path);
  CheckpointInfo info;
  info.step = f.read_int_attribute("/", "step");
  info.time = f.read_double_attribute("/", "time");
  info.time_step = f.read_double_attribute("/", "time_step");
  info.removed = f.read_int_attribute("/", "removed");
  info.particles = f.shape("/particles/id").at(0);
  info.tags = read_tags(f);
  return info;
}

CheckpointTags load_checkpoint(const std::string& path, World& world) {
  const h5::File f = open_checkpoint(path);
  const Reader r{f, path};
  // The World must be the one this state belongs to: built from the same Scene.
  const auto agree = [&](const char* what, std::int64_t stored, std::int64_t here) {
    if (stored != here)
      r.fail(std::string("expected a checkpoint of this scene, got one with ") + what + " " + std::to_string(stored) +
             " (this scene: " + std::to_string(here) + ")");
  };
  const double dt = f.read_double_attribute("/", "time_step");
  if (dt != world.dt) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "expected a checkpoint of this scene, got time step %.17g s (this scene: %.17g s)",
                  dt, world.dt);
    r.fail(buf);
  }
  agree("particles at the start", f.read_int_attribute("/", "particles_at_start"), particles_at_start(world));
  agree("walls", f.read_int_attribute("/", "walls"), static_cast<std::int64_t>(world.walls.size()));
  agree("rough-base caps", f.read_int_attribute("/", "rough_caps"), static_cast<std::int64_t>(world.rough.centres.size()));
  agree("grid cells", f.read_int_attribute("/", "grid_cells"), grid_cells(world));

  // Read everything first, then assign: a bad file leaves world untouched.
  World s;
  const std::size_t n = r.rows("/particles/id", 0);
  s.p.x = r.vec3("/particles/x", n);
  s.p.v = r.vec3("/particles/v", n);
  s.p.omega = r.vec3("/particles/w", n);
  s.p.force = r.vec3("/particles/f", n);
  s.p.torque = r.vec3("/particles/t", n);
  s.p.radius = r.doubles("/particles/radius", n);
  s.p.mass = r.doubles("/particles/mass", n);
  s.p.inv_mass = r.doubles("/particles/inv_mass", n);
  s.p.inertia = r.doubles("/particles/inertia", n);
  s.p.inv_inertia = r.doubles("/particles/inv_inertia", n);
  s.p.inv_radius = r.doubles("/particles/inv_radius", n);
  s.p.inv_roll_mass = r.doubles("/particles/inv_roll_mass", n);
  const auto species = r.ints("/particles/species", n);
  s.p.species.assign(species.begin(), species.end());
  for (int sp : s.p.species)
    if (sp < 0 || static_cast<std::size_t>(sp) >= world.pairs.n) r.fail("/particles/species: expected material indices of this scene");
  s.p.id = r.ints("/particles/id", n);
  s.x_at_build = r.vec3("/x_at_build", n);
  s.removed_ids = f.read_ints("/removed_ids");

  const std::size_t m = r.rows("/pairs/j", 0);
  s.nl.start = r.offsets("/pairs/start", n, m);
  s.nl.j = r.indices("/pairs/j", m, n == 0 ? 0 : n - 1);
  s.nl.rev_start = r.offsets("/pairs/rev_start", n, m);
  s.nl.rev_entry = r.indices("/pairs/rev_entry", m, m == 0 ? 0 : m - 1);
  s.nl.hist = r.hist("/pairs", m);
  s.nl.active = r.flags("/pairs/active", m);
  if (!index_reverse_slots(s.nl)) r.fail("/pairs/rev_entry: expected each entry of /pairs/j exactly once");
  {
    const std::vector<Vec3> force = r.vec3("/pairs/force", m), torque_j = r.vec3("/pairs/torque_j", m);
    for (std::uint32_t k = 0; k < m; ++k)
      if (s.nl.active[k]) s.nl.force[s.nl.rev_slot[k]] = force[k], s.nl.torque_j[s.nl.rev_slot[k]] = torque_j[k];
  }

  const std::size_t c = r.rows("/caps/cap", 0);
  // An empty cap list (no rough base) has no row offsets at all.
  s.caps.start = r.rows("/caps/start", 0) == 0 ? std::vector<std::uint32_t>{} : r.offsets("/caps/start", n, c);
  const std::size_t caps = world.rough.centres.size();
  s.caps.cap = r.indices("/caps/cap", c, caps == 0 ? 0 : caps - 1);
  s.caps.hist = r.hist("/caps", c);
  s.caps.active = r.flags("/caps/active", c);
  s.caps.force = r.vec3("/caps/force", c);

  const std::size_t nw = world.walls.size();
  s.wall_contacts.hist = r.hist("/wall_contacts", nw * n);
  s.wall_contacts.active = r.flags("/wall_contacts/active", nw * n);
  s.wall_contacts.force = r.vec3("/wall_contacts/force", nw * n);
  const auto wall_force = r.vec3("/walls/force", nw);
  const auto wall_offset = r.vec3("/walls/offset", nw);
  const auto wall_velocity = r.vec3("/walls/velocity", nw);

  world.p = std::move(s.p);
  world.x_at_build = std::move(s.x_at_build);
  world.removed_ids = std::move(s.removed_ids);
  world.nl = std::move(s.nl);
  world.caps = std::move(s.caps);
  world.wall_contacts = std::move(s.wall_contacts);
  for (std::size_t k = 0; k < nw; ++k) {
    world.walls[k].force = wall_force[k];
    world.walls[k].offset = wall_offset[k];
    world.walls[k].velocity = wall_velocity[k];
  }
  world.step = f.read_int_attribute("/", "step");
  world.time = f.read_double_attribute("/", "time");
  world.removed = f.read_int_attribute("/", "removed");
  world.overlap.deepest = f.read_double_attribute("/", "overlap_deepest");
  world.overlap.step = f.read_int_attribute("/", "overlap_step");
  world.overlap.id_i = f.read_int_attribute("/", "overlap_id_i");
  world.overlap.id_j = f.read_int_attribute("/", "overlap_id_j");
  world.overlap.deep_pair_steps = f.read_int_attribute("/", "overlap_deep_pair_steps");
  world.needs_rebuild = f.read_int_attribute("/", "needs_rebuild") != 0;
  world.timers.rebuilds = f.read_int_attribute("/", "rebuilds");
  world.timers.neighbor = f.read_double_attribute("/", "timer_neighbor");
  world.timers.force = f.read_double_attribute("/", "timer_force");
  world.timers.integrate = f.read_double_attribute("/", "timer_integrate");
  // Checkpoints from before the pair timer: the pairs' share then counts from the resume.
  world.timers.pairs = f.has_attribute("/", "timer_pairs") ? f.read_double_attribute("/", "timer_pairs") : 0.0;
  // Derived from the state at the last rebuild; any conservative mask gives the same bits.
  mark_walls_near(world);
  return read_tags(f);
}

}  // namespace jam
