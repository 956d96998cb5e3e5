// LIGGGHTS / LAMMPS text output -> dump schema v1. Two passes over the particle file:
// the first checks every snapshot and builds the slot table (ids, radius, type), the
// second streams the frames into the dump, merged by step with the contact files so the
// particle snapshot of a step is at hand when a contact of that step needs its geometry.
// Wall signals are small and read whole. The dump goes to "<out>.import-tmp", is checked
// against the schema, and only then renamed to <out>.
//
// Conventions (docs/import.md, verified against LIGGGHTS-PUBLIC's sources):
//  - pair/gran/local's force is the force on particle 1 (its i) from particle 2: the pair
//    style adds it to f[i] and subtracts it from f[j]; force_normal is its projection on
//    the unit vector from particle 1 to particle 2, force_tangential the rest; delta is
//    r1 + r2 - |x1 - x2|. That is the schema's "force on the first of the pair".
//  - wall/gran/local's force is the force of the wall on the particle (the fix adds it to
//    the particle's force); its pos columns are the contact point on the wall, then the
//    particle's centre; its id columns are mesh id, triangle id, particle id; delta is
//    r - |contact point - centre|. The schema's pair is (particle, wall): the same force.
//  - the wall signals are forces of the particles on the walls (fix mesh/surface/stress
//    reports the force on the mesh); "-name" columns hold the opposite.
#include "analysis/io_import/import_dump.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <span>
#include <unordered_map>
#include <utility>

#include "analysis/io_import/liggghts_text.hpp"
#include "sim/schema/dump_layout.hpp"
#include "sim/schema/h5_file.hpp"
#include "sim/schema/schema.hpp"
#include "sim/schema/schema_check.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::io_import {

using schema::number_text;

namespace fs = std::filesystem;
namespace sc = jam::schema;

namespace {

using schema::kNaN;
using sc::kSmallRowChunk;

using V3 = std::array<double, 3>;

using sc::step_of;
using sc::time_of;
using sc::value_of;

double time_at(std::int64_t step, double dt) { return static_cast<double>(step) * dt; }

// ------------------------------------------------------------------ pass 1: particles

struct SlotTable {
  std::vector<std::int64_t> ids;  // by slot, ascending
  std::unordered_map<std::int64_t, std::size_t> slot_of;
  std::vector<double> radius;
  std::vector<std::int32_t> species;
  std::size_t frames = 0;
  std::size_t sometimes_empty = 0;
  BoxBounds first_box;
  std::array<const char*, 3> boundary{};
  bool has_omega = true;
};

// The steps of a file must increase; a snapshot repeating the previous step (LAMMPS writes
// one at the start of each run) is skipped. Returns false for a repeat.
bool keep_step(const std::string& file, std::size_t line, std::int64_t step,
               std::optional<std::int64_t>& last, std::size_t& repeats) {
  if (last && step == *last) {
    ++repeats;
    return false;
  }
  if (last && step < *last) {
    fail_at(file, line,
            "ITEM: TIMESTEP: expected a step above " + std::to_string(*last) +
                " (snapshots in time order), got " + std::to_string(step));
  }
  last = step;
  return true;
}

void check_time_item(const std::string& file, const SnapshotHeader& h, double dt) {
  if (!h.time) return;
  const double t = time_at(h.step, dt);
  if (std::abs(*h.time - t) > 0.5 * dt + 1e-9 * std::abs(t)) {
    fail_at(file, h.time_line,
            "ITEM: TIME = " + number_text(*h.time) + " s: expected step x --time-step = " +
                std::to_string(h.step) + " x " + number_text(dt) + " = " + schema::general(t, 10) +
                " s (is --time-step right?)");
  }
}

std::vector<std::string> particle_files(const ImportOptions& o) {
  std::vector<std::string> files{o.particles};
  files.insert(files.end(), o.more_particles.begin(), o.more_particles.end());
  return files;
}

SlotTable scan_particles(const ImportOptions& o, double dt, std::vector<std::string>& notes) {
  const std::string& path = o.particles;
  const bool drop_incomplete_last = o.drop_incomplete_last;
  AtomDumpReader in(particle_files(o));
  if (in.files().size() > 1) {
    notes.push_back(std::to_string(in.files().size()) + " particle files read in the order of their first step: " +
                    in.files().front() + " ... " + in.files().back());
  }
  in.drop_incomplete_last(drop_incomplete_last);
  AtomSnapshot s;
  struct Seen {
    double radius;
    std::int64_t type;
    std::size_t line;
    std::size_t frames;
  };
  std::map<std::int64_t, Seen> seen;  // ordered: slots are ids in ascending order
  std::optional<std::int64_t> last;
  std::size_t repeats = 0;
  SlotTable t;
  bool origin_moves = false;
  while (in.next(s)) {
    const SnapshotHeader& h = s.header;
    if (!keep_step(in.path(), h.line, h.step, last, repeats)) continue;
    check_time_item(in.path(), h, dt);
    if (t.frames == 0) {
      t.first_box = h.box;
    } else {
      if (h.box.periodic != t.first_box.periodic) {
        fail_at(in.path(), h.line + 4,
                "ITEM: BOX BOUNDS: expected the boundary flags of the first snapshot (" +
                    t.first_box.flags + "), got " + h.box.flags);
      }
      if (h.box.lo != t.first_box.lo) origin_moves = true;
    }
    ++t.frames;
    for (std::size_t a = 0; a < s.size(); ++a) {
      const std::int64_t id = s.id[a];
      if (id < 0) fail_at(in.path(), s.line[a], "id: expected >= 0, got " + std::to_string(id));
      if (s.type[a] < std::numeric_limits<std::int32_t>::min() ||
          s.type[a] > std::numeric_limits<std::int32_t>::max()) {
        fail_at(in.path(), s.line[a], "type: expected a 32-bit integer, got " + std::to_string(s.type[a]));
      }
      const auto [it, fresh] = seen.emplace(id, Seen{s.radius[a], s.type[a], s.line[a], 0});
      Seen& e = it->second;
      ++e.frames;
      if (fresh) continue;
      if (s.radius[a] != e.radius) {
        fail_at(in.path(), s.line[a],
                "id " + std::to_string(id) + ": radius " + number_text(s.radius[a]) +
                    " differs from " + number_text(e.radius) + " at line " + std::to_string(e.line) +
                    " (the schema keeps one radius per particle)");
      }
      if (s.type[a] != e.type) {
        fail_at(in.path(), s.line[a],
                "id " + std::to_string(id) + ": type " + std::to_string(s.type[a]) +
                    " differs from " + std::to_string(e.type) + " at line " +
                    std::to_string(e.line) + " (the schema keeps one species per particle)");
      }
    }
  }
  if (t.frames == 0) fail_at(path, 0, "expected at least one snapshot (ITEM: TIMESTEP), got none");
  for (const auto& [id, e] : seen) {
    t.slot_of.emplace(id, t.ids.size());
    t.ids.push_back(id);
    t.radius.push_back(e.radius);
    t.species.push_back(static_cast<std::int32_t>(e.type));
    if (e.frames < t.frames) ++t.sometimes_empty;
  }
  for (std::size_t c = 0; c < 3; ++c)
    t.boundary[c] = t.first_box.periodic[c] ? sc::boundary_periodic : sc::boundary_none;

  if (repeats > 0) {
    notes.push_back(path + ": " + std::to_string(repeats) +
                    " snapshot(s) repeating the previous step (written at the start of a run) "
                    "skipped");
  }
  if (!t.first_box.flags_given) {
    notes.push_back(path +
                    ": BOX BOUNDS has no boundary flags: the box is taken periodic in y only (the "
                    "schema's convention)");
  } else if (!t.first_box.periodic[1] || t.first_box.periodic[0] || t.first_box.periodic[2]) {
    notes.push_back(path + ": boundary flags " + t.first_box.flags +
                    ": the schema's convention is periodic in y only; the box boundary is written "
                    "as the flags say");
  }
  if (origin_moves) {
    notes.push_back(path +
                    ": the box's lower bounds change between snapshots (shrink-wrapped axes): "
                    "box/origin is the first snapshot's, box/edges each snapshot's hi - lo");
  }
  t.has_omega = in.has_angular_velocity();
  if (!in.has_angular_velocity()) {
    notes.push_back(path +
                    ": no omegax omegay omegaz columns: /particles/grains/angular_velocity is "
                    "zero-filled");
  }
  if (in.radius_from_diameter()) notes.push_back(path + ": radius = diameter / 2");
  if (in.position_kind() == PositionKind::scaled || in.position_kind() == PositionKind::scaled_unwrapped)
    notes.push_back(path + ": scaled positions (xs ys zs) converted with each snapshot's box");
  if (in.position_kind() == PositionKind::unwrapped || in.position_kind() == PositionKind::scaled_unwrapped)
    notes.push_back(path + ": unwrapped positions wrapped into the box along periodic axes");
  if (in.position_digits() > 0 && in.position_digits() <= 6) {
    notes.push_back(path + ": positions are written with at most " +
                    std::to_string(in.position_digits()) +
                    " significant digits (LAMMPS' default %g): positions, and overlaps or contact "
                    "points computed from them, are that coarse; write more digits with "
                    "dump_modify format");
  }
  if (t.sometimes_empty > 0) {
    notes.push_back(path + ": " + std::to_string(t.sometimes_empty) +
                    " particle(s) absent from some snapshots (removed or inserted): their slots are "
                    "empty there (id -1, NaN state)");
  }
  return t;
}

// ------------------------------------------------------------------ contact sources

// Field order shared by pair and wall files; "" never names a column.
enum Field : std::size_t {
  f_ida, f_idb, f_mesh,
  f_xa0, f_xa1, f_xa2, f_xb0, f_xb1, f_xb2,
  f_f0, f_f1, f_f2, f_fn0, f_fn1, f_fn2, f_ft0, f_ft1, f_ft2,
  f_delta, f_cp0, f_cp1, f_cp2,
  f_contact,  // LAMMPS' per-atom wall contacts: 1 in contact, 0 not
  f_count
};
const std::vector<std::string> k_pair_fields = {
    "id1", "id2", "",    "x1",  "y1",  "z1",  "x2",  "y2",  "z2",  "fx",  "fy",
    "fz",  "fnx", "fny", "fnz", "ftx", "fty", "ftz", "delta", "cpx", "cpy", "cpz", ""};
const std::vector<std::string> k_wall_fields = {
    "id", "",    "mesh", "x",   "y",   "z",   "",    "",    "",    "fx",  "fy",
    "fz", "fnx", "fny",  "fnz", "ftx", "fty", "ftz", "delta", "cpx", "cpy", "cpz", "contact"};

struct Source {
  bool wall = false;
  std::string label;  // "pair contacts (pair.dump)"
  std::string path;
  std::optional<std::int64_t> wall_id;  // a named wall file
  std::unique_ptr<LocalDumpReader> reader;
  LocalSnapshot head;
  bool has_head = false;
  std::optional<std::int64_t> last;
  std::size_t repeats = 0;
  std::size_t missing_frames = 0;
  std::optional<std::int64_t> first_missing_step;
  // Rows of pairs that do not touch (negative overlap, no force), as compute pair/local
  // writes every pair of the neighbour list unless given `cutoff radius`.
  std::size_t separated = 0;
  std::size_t not_in_contact = 0;  // per-atom rows whose contact flag is 0
  // Rows that overlap but carry exactly no force: LAMMPS 2021's pair granular single()
  // (behind compute pair/local) returns zeros for JKR contacts shallower than the pull-off distance.
  std::size_t unloaded = 0;
  std::size_t base_rows = 0;       // pair rows with a sphere of the base: base contacts
  std::size_t base_base = 0;       // pair rows of two base spheres: skipped
  // Per wall id: the sum of its contact points' z and their count (walls named the wrong
  // way round show as a base above the blade).
  std::map<std::int64_t, std::pair<double, std::size_t>> point_z;
  // What the columns give; what is computed.
  bool xa = false, xb = false, f = false, fn = false, ft = false, delta = false, cp = false;
  bool need_geometry = false;  // normal, overlap or point from positions
  bool positions_from_snapshot = false;

  bool advance(double dt) {
    while (reader->next(head)) {
      if (!keep_step(path, head.header.line, head.header.step, last, repeats)) continue;
      check_time_item(path, head.header, dt);
      has_head = true;
      return true;
    }
    has_head = false;
    return false;
  }
};

// A group of three columns (x y z of one vector): complete, absent, or partial (its
// missing names listed).
enum class Group { complete, absent, partial };
Group group_of(const LocalDumpReader& r, std::size_t first, std::vector<std::string>& missing,
               const std::vector<std::string>& names) {
  const bool all = r.has(first) && r.has(first + 1) && r.has(first + 2);
  const bool any = r.has(first) || r.has(first + 1) || r.has(first + 2);
  if (all) return Group::complete;
  if (!any) return Group::absent;
  for (std::size_t k = 0; k < 3; ++k)
    if (!r.has(first + k)) missing.push_back(names[first + k]);
  return Group::partial;
}

// Checks the columns of a source (after its first snapshot) and decides what to compute.
void plan(Source& s, std::vector<std::string>& notes) {
  const LocalDumpReader& r = *s.reader;
  const auto& names = s.wall ? k_wall_fields : k_pair_fields;
  if (r.per_atom() && !s.wall) {
    fail_at(s.path, r.columns_line(),
            "expected pair contacts as dump local entries (NUMBER OF ENTRIES, e.g. of compute pair/local), got a "
            "per-atom dump (NUMBER OF ATOMS)");
  }
  std::vector<std::string> missing;
  if (!r.has(f_ida)) missing.push_back(names[f_ida]);
  if (!s.wall && !r.has(f_idb)) missing.push_back(names[f_idb]);
  if (s.wall && !s.wall_id && !r.has(f_mesh))
    missing.emplace_back("mesh (or name the wall: --wall-contacts NAME=FILE)");
  s.xa = group_of(r, f_xa0, missing, names) == Group::complete;
  if (!s.wall) s.xb = group_of(r, f_xb0, missing, names) == Group::complete;
  const Group f = group_of(r, f_f0, missing, names);
  const Group fn = group_of(r, f_fn0, missing, names);
  const Group ft = group_of(r, f_ft0, missing, names);
  const Group cp = group_of(r, f_cp0, missing, names);
  s.f = f == Group::complete;
  s.fn = fn == Group::complete;
  s.ft = ft == Group::complete;
  s.cp = cp == Group::complete;
  s.delta = r.has(f_delta);
  if (fn == Group::absent && f == Group::absent) missing.emplace_back("fnx, fny, fnz (or fx, fy, fz)");
  if (ft == Group::absent && f == Group::absent) missing.emplace_back("ftx, fty, ftz (or fx, fy, fz)");
  if (s.wall && cp == Group::absent)
    missing.emplace_back("cpx, cpy, cpz (the contact point: the first three values of wall/gran/local's pos)");
  if (r.per_atom() && !r.has(f_contact))
    missing.emplace_back("contact (a per-atom file: the first value of fix wall/gran's contacts array, 1 in contact)");

  if (!missing.empty()) {
    const std::string by =
        r.names_option().empty() ? (r.per_atom() ? "the ATOMS header" : "the ENTRIES header") : r.names_option();
    fail_at(s.path, r.columns_line(), "the columns (" + by + ") lack " + join(missing, ", "));
  }
  const bool split = !(s.fn && s.ft) && !(s.f && (s.fn || s.ft));
  s.need_geometry = split || !s.delta || !s.cp;
  const bool own_positions = s.wall ? s.xa : (s.xa && s.xb);
  s.positions_from_snapshot = s.need_geometry && !own_positions;
  const std::string where = s.positions_from_snapshot
                                ? "the particle snapshot of the same step"
                                : (s.wall ? "the x y z columns" : "the x1 ... z2 columns");
  if (split) {
    notes.push_back(s.label + ": normal and tangential forces split from fx fy fz along " +
                    std::string(s.wall ? "the particle-to-contact-point line" : "the line of centres") +
                    " (positions from " + where + "), as LIGGGHTS' force_normal does");
  } else if (!(s.fn && s.ft)) {
    notes.push_back(s.label + ": " + (s.fn ? "tangential = total - normal force" : "normal = total - tangential force"));
  }
  if (!s.delta) {
    notes.push_back(s.label + ": overlap computed as " +
                    std::string(s.wall ? "r - |contact point - centre|" : "r1 + r2 - |x2 - x1|") +
                    " from the radii and " + where);
  }
  if (!s.cp) {
    notes.push_back(s.label + ": contact points computed as x1 + (r1 - overlap/2) n, n the unit "
                              "vector from particle 1 to 2, from the radii and " + where);
  }
}

// Spheres that form the base (ImportOptions::base_particles), by id.
struct BaseSphere {
  V3 x{};
  double radius = 0.0;
};
using BaseSpheres = std::map<std::int64_t, BaseSphere>;

BaseSpheres read_base_spheres(const std::string& path, const SlotTable& slots) {
  BaseSpheres out;
  if (path.empty()) return out;
  AtomDumpReader r(path);
  AtomSnapshot snap;
  if (!r.next(snap)) throw IoError(path + ": expected one snapshot of the base's spheres, got none");
  for (std::size_t a = 0; a < snap.size(); ++a) {
    if (slots.slot_of.count(snap.id[a]) > 0) {
      fail_at(path, snap.line[a],
              "id " + std::to_string(snap.id[a]) + ": expected a sphere of the base, got the id of a particle");
    }
    out[snap.id[a]] = {{snap.position[3 * a], snap.position[3 * a + 1], snap.position[3 * a + 2]}, snap.radius[a]};
  }
  return out;
}

// The particle frame of the step being written (positions by slot).
struct Frame {
  bool valid = false;
  std::int64_t step = 0;
  std::size_t line = 0;
  std::vector<double> position;   // 3N, NaN for empty slots
  std::vector<std::int64_t> id;   // N, -1 for empty slots
};

struct Row {
  std::int64_t a = 0, b = 0;
  V3 fn{}, ft{}, point{};
  double overlap = 0.0;
};

V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
// x + k n, wrapped into the box along its periodic axes.
V3 contact_point(const V3& x, double k, const V3& n, const BoxBounds& box) {
  V3 out{};
  for (std::size_t c = 0; c < 3; ++c) {
    double p = x[c] + k * n[c];
    if (box.periodic[c]) {
      const double len = box.hi[c] - box.lo[c];
      double q = std::fmod(p - box.lo[c], len);
      if (q < 0.0) q += len;
      p = box.lo[c] + q;
    }
    out[c] = p;
  }
  return out;
}
// Exactly zero force: no contact a solver computed (any overlap or neck gives some force).
bool no_force(const Row& r) { return dot(r.fn, r.fn) == 0.0 && dot(r.ft, r.ft) == 0.0; }

class Converter {
 public:
  Converter(const SlotTable& slots, const std::string& particles,
            const std::map<std::int64_t, std::int64_t>& mesh_wall, const BaseSpheres& base)
      : slots_(slots), particles_(particles), mesh_wall_(mesh_wall), base_(base) {}

  // Rows of the head snapshot of `s` (at step `step`), appended to out.
  void convert(Source& s, const Frame& frame, std::vector<Row>& out) const {
    const LocalSnapshot& snap = s.head;
    const std::size_t nf = f_count;
    const auto& names = s.wall ? k_wall_fields : k_pair_fields;
    const BoxBounds& box = snap.header.box;
    const std::int64_t step = snap.header.step;
    const bool frame_here = frame.valid && frame.step == step;
    for (std::size_t r = 0; r < snap.rows; ++r) {
      const std::size_t ln = snap.line[r];
      auto v = [&](std::size_t f) { return snap.at(r, f, nf); };
      auto v3 = [&](std::size_t f) { return V3{v(f), v(f + 1), v(f + 2)}; };
      if (s.wall && s.reader->per_atom() && v(f_contact) == 0.0) {
        ++s.not_in_contact;  // an atom the wall does not touch
        continue;
      }
      if (!s.wall && !base_.empty()) {
        const auto ca = base_.find(integral(s, ln, names[f_ida], v(f_ida)));
        const auto cb = base_.find(integral(s, ln, names[f_idb], v(f_idb)));
        if (ca != base_.end() && cb != base_.end()) {
          ++s.base_base;  // two spheres of the base: no contact of the particles
          continue;
        }
        if (ca != base_.end() || cb != base_.end()) {
          base_row(s, r, frame_here ? &frame : nullptr, ca != base_.end() ? ca->second : cb->second,
                   /*particle_first=*/cb != base_.end(), out);
          continue;
        }
      }
      Row row;
      std::size_t slot_a = 0, slot_b = 0;
      row.a = particle(s, ln, names[f_ida], v(f_ida), step, frame_here ? &frame : nullptr, slot_a);
      if (s.wall) {
        if (s.wall_id) {
          row.b = *s.wall_id;
        } else {
          const std::int64_t mesh = integral(s, ln, "mesh", v(f_mesh));
          const auto it = mesh_wall_.find(mesh);
          if (it == mesh_wall_.end()) {
            fail_at(s.path, ln,
                    "mesh = " + std::to_string(mesh) +
                        ": expected a mesh id that --mesh-walls names, got one it does not");
          }
          row.b = it->second;
        }
      } else {
        row.b = particle(s, ln, names[f_idb], v(f_idb), step, frame_here ? &frame : nullptr, slot_b);
        if (row.b == row.a) {
          fail_at(s.path, ln, "id1 = id2 = " + std::to_string(row.a) + ": expected two particles");
        }
      }
      const double ra = slots_.radius[slot_a];
      const double rb = s.wall ? 0.0 : slots_.radius[slot_b];

      V3 n{};
      double dist = 0.0;
      if (s.need_geometry) {
        V3 xa{}, xb{};
        if (s.positions_from_snapshot) {
          if (!frame_here) {
            fail_at(s.path, ln,
                    "expected a particle snapshot at step " + std::to_string(step) + " in " +
                        particles_ +
                        " to compute the contact geometry from, got none (give the position "
                        "columns, or dump the particles at the steps of the contacts)");
          }
          xa = {frame.position[3 * slot_a], frame.position[3 * slot_a + 1], frame.position[3 * slot_a + 2]};
          if (!s.wall)
            xb = {frame.position[3 * slot_b], frame.position[3 * slot_b + 1], frame.position[3 * slot_b + 2]};
        } else {
          xa = v3(f_xa0);
          if (!s.wall) xb = v3(f_xb0);
        }
        if (s.wall) xb = v3(f_cp0);
        V3 d = sub(xb, xa);
        for (std::size_t c = 0; c < 3; ++c) {
          if (!box.periodic[c]) continue;
          const double len = box.hi[c] - box.lo[c];
          d[c] -= len * std::round(d[c] / len);
        }
        dist = std::sqrt(dot(d, d));
        if (!(dist > 0.0)) {
          fail_at(s.path, ln,
                  std::string("expected ") +
                      (s.wall ? "a particle centre apart from its contact point"
                              : "two particles at different positions") +
                      " (to find the contact normal), got them at the same point");
        }
        n = {d[0] / dist, d[1] / dist, d[2] / dist};
      }

      split_forces(s, v3, n, row);
      row.overlap = s.delta ? v(f_delta) : (s.wall ? ra - dist : ra + rb - dist);
      if (no_force(row)) {
        ++(row.overlap < 0.0 ? s.separated : s.unloaded);  // a stretched JKR neck still carries a force
        continue;
      }
      if (s.cp) {
        row.point = v3(f_cp0);
      } else {
        const V3 xa = s.positions_from_snapshot
                          ? V3{frame.position[3 * slot_a], frame.position[3 * slot_a + 1],
                               frame.position[3 * slot_a + 2]}
                          : v3(f_xa0);
        row.point = contact_point(xa, ra - 0.5 * row.overlap, n, box);
      }
      if (s.wall) {
        auto& [sum, count] = s.point_z[row.b];
        sum += row.point[2];
        ++count;
      }
      out.push_back(row);
    }
  }

  // fn and ft of a row on the first of its pair, from what the columns give; f alone is
  // split along the unit normal n.
  template <class V3Of>
  static void split_forces(const Source& s, const V3Of& v3, const V3& n, Row& row) {
    if (s.fn && s.ft) {
      row.fn = v3(f_fn0);
      row.ft = v3(f_ft0);
    } else if (s.f && s.fn) {
      row.fn = v3(f_fn0);
      row.ft = sub(v3(f_f0), row.fn);
    } else if (s.f && s.ft) {
      row.ft = v3(f_ft0);
      row.fn = sub(v3(f_f0), row.ft);
    } else {
      const V3 f = v3(f_f0);
      const double fnn = dot(f, n);
      row.fn = {fnn * n[0], fnn * n[1], fnn * n[2]};
      row.ft = sub(f, row.fn);
    }
  }

  // A pair row between a particle and a sphere of the base (a frozen cap): a contact with
  // the base (wall id -1), forces on the particle, geometry from the sphere's centre.
  void base_row(Source& s, std::size_t r, const Frame* frame, const BaseSphere& cap, bool particle_first,
                std::vector<Row>& out) const {
    const LocalSnapshot& snap = s.head;
    const std::size_t nf = f_count;
    const std::size_t ln = snap.line[r];
    const std::int64_t step = snap.header.step;
    const BoxBounds& box = snap.header.box;
    auto v = [&](std::size_t f) { return snap.at(r, f, nf); };
    auto v3 = [&](std::size_t f) { return V3{v(f), v(f + 1), v(f + 2)}; };
    const std::size_t id_field = particle_first ? f_ida : f_idb;
    Row row;
    std::size_t slot = 0;
    row.a = particle(s, ln, k_pair_fields[id_field], v(id_field), step, frame, slot);
    row.b = sc::base_wall_id;
    V3 xa{};
    if (!(particle_first ? s.xa : s.xb)) {  // no position columns of the particle: its snapshot
      if (frame == nullptr) {
        fail_at(s.path, ln,
                "expected a particle snapshot at step " + std::to_string(step) + " in " + particles_ +
                    " to place this contact with the base from, got none (dump the particles at the steps of the "
                    "contacts)");
      }
      xa = {frame->position[3 * slot], frame->position[3 * slot + 1], frame->position[3 * slot + 2]};
    } else {
      xa = v3(particle_first ? f_xa0 : f_xb0);
    }
    V3 d = sub(cap.x, xa);
    for (std::size_t c = 0; c < 3; ++c) {
      if (!box.periodic[c]) continue;
      const double len = box.hi[c] - box.lo[c];
      d[c] -= len * std::round(d[c] / len);
    }
    const double dist = std::sqrt(dot(d, d));
    if (!(dist > 0.0)) fail_at(s.path, ln, "expected a particle apart from the base sphere's centre, got them at one point");
    const V3 n{d[0] / dist, d[1] / dist, d[2] / dist};
    split_forces(s, v3, n, row);
    if (!particle_first) {  // the row's forces are on the base sphere
      for (std::size_t c = 0; c < 3; ++c) {
        row.fn[c] = -row.fn[c];
        row.ft[c] = -row.ft[c];
      }
    }
    const double ra = slots_.radius[slot];
    row.overlap = s.delta ? v(f_delta) : ra + cap.radius - dist;
    if (no_force(row)) {
      ++(row.overlap < 0.0 ? s.separated : s.unloaded);
      return;
    }
    if (s.cp) {
      row.point = v3(f_cp0);
    } else {
      row.point = contact_point(xa, ra - 0.5 * row.overlap, n, box);
    }
    auto& [sum, count] = s.point_z[row.b];
    sum += row.point[2];
    ++count;
    ++s.base_rows;
    out.push_back(row);
  }

 private:
  const SlotTable& slots_;
  const std::string& particles_;
  const std::map<std::int64_t, std::int64_t>& mesh_wall_;
  const BaseSpheres& base_;

  static std::int64_t integral(const Source& s, std::size_t ln, const std::string& what, double v) {
    constexpr double limit = 9007199254740992.0;
    if (v != std::trunc(v) || std::abs(v) > limit) {
      fail_at(s.path, ln, what + ": expected an integer, got " + number_text(v));
    }
    return static_cast<std::int64_t>(v);
  }

  std::int64_t particle(const Source& s, std::size_t ln, const std::string& what, double v,
                        std::int64_t step, const Frame* frame, std::size_t& slot) const {
    const std::int64_t id = integral(s, ln, what, v);
    const auto it = slots_.slot_of.find(id);
    if (it == slots_.slot_of.end()) {
      fail_at(s.path, ln,
              what + " = " + std::to_string(id) + ": expected a particle of " + particles_ +
                  ", got an id absent from every snapshot");
    }
    slot = it->second;
    if (frame != nullptr && frame->id[slot] != id) {
      fail_at(s.path, ln,
              what + " = " + std::to_string(id) + ": expected a particle of the snapshot at step " +
                  std::to_string(step) + " (" + particles_ + " line " + std::to_string(frame->line) +
                  "), got an id absent from it");
    }
    return id;
  }
};

// ------------------------------------------------------------------ wall signals

enum SignalField : std::size_t {
  s_step, s_time, s_base0, s_base1, s_base2, s_blade0, s_blade1, s_blade2, s_blade_x, s_blade_z,
  s_count
};
const std::vector<std::string> k_signal_fields = {"step",     "time",     "base_fx",  "base_fy",
                                                  "base_fz",  "blade_fx", "blade_fy", "blade_fz",
                                                  "blade_x",  "blade_z"};

struct Signals {
  std::string position_note;  // non-empty: blade_position was computed, not read
  std::vector<std::int64_t> step;
  std::vector<double> time, base, blade, position;  // [S], [S*3] ...
};

Signals read_signals(const ImportOptions& o, std::vector<std::string>& notes) {
  const std::string& path = o.signals;
  const double dt = o.time_step;
  std::string by;
  auto check_columns = [&](const Table& t) {
    by = t.header_line == 0 ? std::string("--signal-columns")
                            : "the header (line " + std::to_string(t.header_line) +
                                  "; name the columns with --signal-columns)";
    std::vector<std::string> missing;
    if (!t.has(s_step) && !t.has(s_time)) missing.emplace_back("step (or time)");
    for (std::size_t f = s_base0; f <= s_blade2; ++f)
      if (!t.has(f)) missing.push_back(k_signal_fields[f]);
    if (!missing.empty()) fail_at(path, t.header_line, by + " lacks " + join(missing, ", "));
  };
  const Table t =
      read_table(path, k_signal_fields, parse_column_names(o.signal_columns), "--signal-columns", check_columns);
  notes.insert(notes.end(), t.notes.begin(), t.notes.end());

  const CaseParameters& p = o.parameters;
  const bool have_x = t.has(s_blade_x), have_z = t.has(s_blade_z);
  std::vector<std::string> need;
  if (!have_x) {
    if (!p.blade_start_x) need.emplace_back("--blade-start-x");
    if (!p.blade_speed) need.emplace_back("--blade-speed");
    if (!p.motion_start_time) need.emplace_back("--motion-start-time");
  }
  if (!have_z) {
    if (!p.base_top_z) need.emplace_back("--base-top-z");
    if (!p.gap_height) need.emplace_back("--gap-height");
  }
  if (!need.empty()) {
    fail_at(path, t.header_line,
            by + " lacks " + (have_x ? "blade_z" : have_z ? "blade_x" : "blade_x, blade_z") +
                ", and the blade position cannot be computed from the parameters without " +
                join(need, ", ") + " (the schema requires /timeseries/blade_position)");
  }
  Signals s;
  if (!have_x || !have_z) {
    std::string how;
    if (!have_x) how += "x = blade_start_x + blade_speed * max(0, t - motion_start_time)";
    if (!have_z) how += std::string(how.empty() ? "" : ", ") + "z = base_top_z + gap_height";
    notes.push_back(path + ": no " + (have_x ? "blade_z" : have_z ? "blade_x" : "blade_x, blade_z") +
                    " column: /timeseries/blade_position computed from the parameters at constant "
                    "speed (" + how + "), as the analysis would place the blade; it ignores the "
                    "acceleration after motion_start_time");
    s.position_note = "computed from /parameters, not recorded: " + how;
  }
  for (std::size_t f = 0; f < s_count; ++f) {
    if (t.has(f) && t.sign[f] < 0.0)
      notes.push_back(path + ": column -" + k_signal_fields[f] + " negated into " + k_signal_fields[f]);
  }

  std::optional<std::int64_t> last;
  std::size_t repeats = 0;
  constexpr double limit = 9007199254740992.0;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const std::size_t ln = t.line[r];
    std::int64_t step = 0;
    if (t.has(s_step)) {
      const double v = t.at(r, s_step);
      if (v != std::trunc(v) || std::abs(v) > limit)
        fail_at(path, ln, "step: expected an integer, got " + number_text(v));
      step = static_cast<std::int64_t>(v);
      if (t.has(s_time)) {
        const double want = time_at(step, dt), got = t.at(r, s_time);
        if (std::abs(got - want) > std::max(0.5 * dt, 5e-6 * std::abs(want))) {
          fail_at(path, ln,
                  "time = " + number_text(got) + " s: expected step x --time-step = " +
                      std::to_string(step) + " x " + number_text(dt) + " = " + schema::general(want, 10) +
                      " s (is --time-step right?)");
        }
      }
    } else {
      const double q = t.at(r, s_time) / dt;
      if (std::abs(q) > limit) fail_at(path, ln, "time: expected a time of at most 2^53 steps");
      step = std::llround(q);
    }
    if (last && step == *last) {
      ++repeats;
      continue;
    }
    if (last && step < *last) {
      fail_at(path, ln,
              "expected a step above " + std::to_string(*last) + " (rows in time order), got " +
                  std::to_string(step));
    }
    last = step;
    const double time = time_at(step, dt);
    s.step.push_back(step);
    s.time.push_back(time);
    for (std::size_t c = 0; c < 3; ++c) {
      s.base.push_back(t.at(r, s_base0 + c));
      s.blade.push_back(t.at(r, s_blade0 + c));
    }
    s.position.push_back(have_x ? t.at(r, s_blade_x)
                                : *p.blade_start_x + *p.blade_speed * std::max(0.0, time - *p.motion_start_time));
    s.position.push_back(0.0);
    s.position.push_back(have_z ? t.at(r, s_blade_z) : *p.base_top_z + *p.gap_height);
  }
  if (!t.has(s_step)) notes.push_back(path + ": no step column: step = round(time / --time-step)");
  if (repeats > 0) {
    notes.push_back(path + ": " + std::to_string(repeats) +
                    " row(s) repeating the previous step (the first row of a run) skipped");
  }
  return s;
}

// ------------------------------------------------------------------ options

void check_options(const ImportOptions& o) {
  if (o.particles.empty()) throw ConfigError("command line", "particles", "expected a dump custom file");
  if (!(o.time_step > 0.0) || !std::isfinite(o.time_step)) {
    throw ConfigError("command line", "--time-step",
                      "expected a finite time step > 0 [s], got " + number_text(o.time_step));
  }
  if (o.output.empty()) throw ConfigError("command line", "--out", "expected the dump to write");
  const CaseParameters& p = o.parameters;
  const std::pair<const char*, const std::optional<double>*> numbers[] = {
      {"--gap-height", &p.gap_height},           {"--blade-speed", &p.blade_speed},
      {"--blade-thickness", &p.blade_thickness}, {"--lift-start-time", &p.lift_start_time},
      {"--motion-start-time", &p.motion_start_time}, {"--blade-start-x", &p.blade_start_x},
      {"--base-top-z", &p.base_top_z},           {"--base-roughness-ra", &p.base_roughness_ra},
      {"--layer-x-min", &p.layer_x_min},         {"--layer-x-max", &p.layer_x_max},
      {"--d90", &p.d90},                         {"--surface-energy", &p.surface_energy}};
  for (const auto& [flag, v] : numbers) {
    if (*v && !std::isfinite(**v))
      throw ConfigError("command line", flag, "expected a finite number, got " + number_text(**v));
  }
  if (p.base_type && *p.base_type != sc::base_type_rough && *p.base_type != sc::base_type_smooth)
    throw ConfigError("command line", "--base-type", "expected rough or smooth, got '" + *p.base_type + "'");
  if (p.surface_energy_convention && *p.surface_energy_convention != "edem" &&
      *p.surface_energy_convention != "work_of_adhesion") {
    throw ConfigError("command line", "--surface-energy-convention",
                      "expected edem or work_of_adhesion, got '" + *p.surface_energy_convention + "'");
  }
  if (p.layer_x_min && p.layer_x_max && !(*p.layer_x_max > *p.layer_x_min)) {
    throw ConfigError("command line", "--layer-x-max",
                      "expected more than --layer-x-min (" + number_text(*p.layer_x_min) + "), got " +
                          number_text(*p.layer_x_max));
  }
  for (const auto& w : o.wall_contacts) {
    if (w.path.empty()) throw ConfigError("command line", "--wall-contacts", "expected NAME=FILE or FILE, got an empty file name");
    if (w.name.empty() && o.mesh_walls.empty()) {
      throw ConfigError("command line", "--wall-contacts",
                        w.path + ": a file without a wall name needs --mesh-walls (mesh id = wall name)");
    }
  }
}

std::string config_text(const ImportOptions& o) {
  std::string c = "# jamscope import: LIGGGHTS/LAMMPS text output converted to dump schema v1\n";
  c += "command line: " + (o.command_line.empty() ? std::string("(library call)") : o.command_line) + "\n";
  c += "time step: " + number_text(o.time_step) + " s\n";
  c += "particles: " + o.particles + "\n";
  for (const std::string& more : o.more_particles) c += "particles: " + more + "\n";
  if (!o.pair_contacts.empty()) {
    c += "pair contacts: " + o.pair_contacts + "\n";
    c += "pair columns: " + (o.pair_columns.empty() ? std::string("(the ENTRIES header)") : o.pair_columns) + "\n";
  }
  if (!o.base_particles.empty()) c += "base particles: " + o.base_particles + "\n";
  for (const auto& w : o.wall_contacts)
    c += "wall contacts: " + (w.name.empty() ? std::string("(by mesh id)") : w.name) + " = " + w.path + "\n";
  if (!o.wall_contacts.empty())
    c += "wall columns: " + (o.wall_columns.empty() ? std::string("(the ENTRIES header)") : o.wall_columns) + "\n";
  if (!o.mesh_walls.empty()) {
    c += "mesh walls:";
    for (const auto& [m, n] : o.mesh_walls) c += " " + std::to_string(m) + "=" + n;
    c += "\n";
  }
  if (!o.signals.empty()) {
    c += "signals: " + o.signals + "\n";
    c += "signal columns: " + (o.signal_columns.empty() ? std::string("(the header)") : o.signal_columns) + "\n";
  }
  return c;
}

// The base lies below the blade: the blade touches the heap from its lower edge upwards,
// the base at its top. Contacts named base that lie on average above those named blade
// mean the names are the wrong way round (--mesh-walls "1=base 0=blade" for 0=base 1=blade).
void check_wall_names(const ImportOptions& o, const std::vector<Source>& sources) {
  std::map<std::int64_t, std::pair<double, std::size_t>> z;
  for (const Source& s : sources) {
    for (const auto& [wall, zs] : s.point_z) {
      z[wall].first += zs.first;
      z[wall].second += zs.second;
    }
  }
  const auto base = z.find(sc::base_wall_id), blade = z.find(sc::blade_wall_id);
  if (base == z.end() || blade == z.end() || base->second.second == 0 || blade->second.second == 0) return;
  const double zb = base->second.first / static_cast<double>(base->second.second);
  const double zk = blade->second.first / static_cast<double>(blade->second.second);
  if (zb <= zk) return;
  std::string named;
  for (const auto& [mesh, name] : o.mesh_walls) named += (named.empty() ? "" : " ") + std::to_string(mesh) + "=" + name;
  std::string files;
  for (const auto& w : o.wall_contacts)
    if (!w.name.empty()) files += (files.empty() ? "" : ", ") + w.name + "=" + w.path;
  throw ConfigError("command line", named.empty() ? "--wall-contacts" : "--mesh-walls",
                    "the contacts named base lie above those named blade (mean contact-point z " + schema::general(zb, 10) +
                        " m against " + schema::general(zk, 10) + " m, " + std::to_string(base->second.second) + " and " +
                        std::to_string(blade->second.second) + " contacts): the two are the wrong way round? (" +
                        (named.empty() ? files : "\"" + named + "\"") + ")");
}

// Removes a file when the import fails before it is renamed into place.
struct RemoveUnlessKept {
  std::string path;
  bool keep = false;
  ~RemoveUnlessKept() {
    if (keep) return;
    std::error_code ec;
    fs::remove(path, ec);
  }
};

void one(h5::File& f, const std::string& path, std::int64_t v) {
  f.append(path, std::span<const std::int64_t>(&v, 1));
}
void one(h5::File& f, const std::string& path, double v) {
  f.append(path, std::span<const double>(&v, 1));
}

}  // namespace

// ------------------------------------------------------------------ public

std::int64_t wall_id_for(const std::string& name, std::vector<std::string>& others) {
  if (name == sc::base_wall_name) return sc::base_wall_id;
  if (name == sc::blade_wall_name) return sc::blade_wall_id;
  const auto it = std::find(others.begin(), others.end(), name);
  const auto k = static_cast<std::int64_t>(it - others.begin());
  if (it == others.end()) others.push_back(name);
  return -3 - k;
}

std::vector<std::pair<std::int64_t, std::string>> parse_mesh_walls(const std::string& text,
                                                                   const std::string& option) {
  std::vector<std::pair<std::int64_t, std::string>> out;
  for (const auto w : split_words(text)) {
    const std::size_t eq = w.find('=');
    const std::string word(w);
    if (eq == std::string_view::npos || eq == 0 || eq + 1 == w.size()) {
      throw ConfigError("command line", option, "expected MESH_ID=NAME pairs (e.g. 0=base 1=blade), got '" + word + "'");
    }
    std::int64_t id = 0;
    try {
      id = parse_integer(w.substr(0, eq), "command line", 0, option);
    } catch (const IoError&) {
      throw ConfigError("command line", option, "expected an integer mesh id before '=', got '" + word + "'");
    }
    for (const auto& [m, n] : out)
      if (m == id) throw ConfigError("command line", option, "mesh id " + std::to_string(id) + " named twice");
    out.emplace_back(id, std::string(w.substr(eq + 1)));
  }
  return out;
}

ImportReport import_liggghts(const ImportOptions& o) {
  check_options(o);
  const double dt = o.time_step;
  std::error_code ec;
  if (fs::is_directory(o.output, ec)) throw IoError(o.output + ": is a directory (expected the dump file to write)");
  if (fs::exists(o.output, ec) && !o.overwrite)
    throw IoError(o.output + ": already exists (pass --overwrite to replace it)");

  ImportReport report;
  report.output = o.output;
  std::vector<std::string>& notes = report.notes;

  // Walls: names -> ids.
  std::vector<std::string> other_walls;
  std::map<std::int64_t, std::int64_t> mesh_wall;  // mesh id -> wall id
  std::vector<Source> sources;
  if (!o.pair_contacts.empty()) {
    Source s;
    s.path = o.pair_contacts;
    s.label = "pair contacts (" + s.path + ")";
    s.reader = std::make_unique<LocalDumpReader>(s.path, k_pair_fields, parse_column_names(o.pair_columns),
                                                 o.pair_columns.empty() ? "" : "--pair-columns");
    s.reader->drop_incomplete_last(o.drop_incomplete_last);
    sources.push_back(std::move(s));
  }
  for (const auto& w : o.wall_contacts) {
    Source s;
    s.wall = true;
    s.path = w.path;
    if (!w.name.empty()) s.wall_id = wall_id_for(w.name, other_walls);
    s.label = "wall contacts " + (w.name.empty() ? std::string() : w.name + " ") + "(" + s.path + ")";
    s.reader = std::make_unique<LocalDumpReader>(s.path, k_wall_fields, parse_column_names(o.wall_columns),
                                                 o.wall_columns.empty() ? "" : "--wall-columns");
    s.reader->drop_incomplete_last(o.drop_incomplete_last);
    sources.push_back(std::move(s));
  }
  for (const auto& [mesh, name] : o.mesh_walls) mesh_wall[mesh] = wall_id_for(name, other_walls);

  // Everything that can be checked before writing.
  const SlotTable slots = scan_particles(o, dt, notes);
  for (Source& s : sources) {
    if (s.advance(dt)) {
      plan(s, notes);
    } else {
      notes.push_back(s.label + ": no snapshots");
    }
  }
  std::optional<Signals> signals;
  if (!o.signals.empty()) signals = read_signals(o, notes);

  // The dump, under a temporary name.
  const std::string tmp = o.output + ".import-tmp";
  RemoveUnlessKept cleanup{tmp};
  h5::File f = h5::File::create(tmp);
  const std::size_t n = slots.ids.size();

  sc::write_h5md_header(f, o.author, "LIGGGHTS/LAMMPS text output (jamscope import)");

  // /particles/grains, one clock linked into every element.
  sc::create_grains(f, {slots.boundary, slots.first_box.lo, slots.radius, slots.species});
  if (!slots.has_omega) {
    f.write_string_attribute(value_of(sc::angular_velocity), "note",
                             "zero-filled: the particle dump had no omegax omegay omegaz columns");
  }

  const bool contacts = !sources.empty();
  if (contacts) sc::create_contacts(f);

  // Pass 2: particle frames and contact frames in step order.
  AtomDumpReader atoms(particle_files(o));
  atoms.drop_incomplete_last(o.drop_incomplete_last);
  AtomSnapshot snap;
  std::optional<std::int64_t> last_atoms;
  std::size_t atom_repeats = 0;
  auto next_atoms = [&] {
    while (atoms.next(snap)) {
      if (keep_step(atoms.path(), snap.header.line, snap.header.step, last_atoms, atom_repeats)) return true;
    }
    return false;
  };
  bool have_atoms = next_atoms();
  Frame frame;
  const BaseSpheres base_spheres = read_base_spheres(o.base_particles, slots);
  const Converter convert(slots, o.particles, mesh_wall, base_spheres);
  std::vector<Row> rows;
  std::int64_t offset = 0;
  while (true) {
    std::optional<std::int64_t> step;
    if (have_atoms) step = snap.header.step;
    for (const Source& s : sources)
      if (s.has_head && (!step || s.head.header.step < *step)) step = s.head.header.step;
    if (!step) break;
    const double time = time_at(*step, dt);

    if (have_atoms && snap.header.step == *step) {
      frame.valid = true;
      frame.step = *step;
      frame.line = snap.header.line;
      frame.position.assign(3 * n, kNaN);
      frame.id.assign(n, sc::empty_slot_id);
      std::vector<double> vel(3 * n, kNaN), ang(3 * n, kNaN);
      for (std::size_t a = 0; a < snap.size(); ++a) {
        const auto it = slots.slot_of.find(snap.id[a]);
        if (it == slots.slot_of.end()) {
          fail_at(atoms.path(), snap.line[a], "id " + std::to_string(snap.id[a]) + " was not there on the first reading (the file changed while importing)");
        }
        const std::size_t k = it->second;
        frame.id[k] = snap.id[a];
        for (std::size_t c = 0; c < 3; ++c) {
          frame.position[3 * k + c] = snap.position[3 * a + c];
          vel[3 * k + c] = snap.velocity[3 * a + c];
          ang[3 * k + c] = snap.angular_velocity[3 * a + c];
        }
      }
      const BoxBounds& b = snap.header.box;
      const double edges[3] = {b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]};
      one(f, step_of(sc::position), *step);
      one(f, time_of(sc::position), time);
      f.append(value_of(sc::position), std::span<const double>(frame.position));
      f.append(value_of(sc::velocity), std::span<const double>(vel));
      f.append(value_of(sc::angular_velocity), std::span<const double>(ang));
      f.append(value_of(sc::id), std::span<const std::int64_t>(frame.id));
      f.append(value_of(sc::box_edges), std::span<const double>(edges));
      ++report.particle_frames;
      have_atoms = next_atoms();
    }

    bool any = false;
    for (const Source& s : sources) any = any || (s.has_head && s.head.header.step == *step);
    if (!any) continue;
    rows.clear();
    for (Source& s : sources) {
      if (s.has_head && s.head.header.step == *step) {
        convert.convert(s, frame, rows);
        s.advance(dt);
      } else if (s.last || s.has_head) {
        ++s.missing_frames;
        if (!s.first_missing_step) s.first_missing_step = *step;
      }
    }
    one(f, sc::contacts_step, *step);
    one(f, sc::contacts_time, time);
    if (!rows.empty()) {
      std::vector<std::int64_t> pair;
      std::vector<double> fn, ft, pt, ov;
      pair.reserve(2 * rows.size());
      for (const Row& r : rows) {
        pair.insert(pair.end(), {r.a, r.b});
        fn.insert(fn.end(), r.fn.begin(), r.fn.end());
        ft.insert(ft.end(), r.ft.begin(), r.ft.end());
        pt.insert(pt.end(), r.point.begin(), r.point.end());
        ov.push_back(r.overlap);
      }
      f.append(sc::contacts_pair, std::span<const std::int64_t>(pair));
      f.append(sc::contacts_normal_force, std::span<const double>(fn));
      f.append(sc::contacts_tangential_force, std::span<const double>(ft));
      f.append(sc::contacts_point, std::span<const double>(pt));
      f.append(sc::contacts_overlap, std::span<const double>(ov));
    }
    offset += static_cast<std::int64_t>(rows.size());
    one(f, sc::contacts_offset, offset);
    ++report.contact_frames;
  }
  report.contact_rows = static_cast<std::size_t>(offset);
  check_wall_names(o, sources);
  if (atoms.dropped_line() > 0) {
    notes.push_back(o.particles + ": the last snapshot, cut short by the end of the file at line " +
                    std::to_string(atoms.dropped_line()) + ", dropped (--drop-incomplete-last)");
  }
  for (const Source& s : sources) {
    if (s.reader && s.reader->dropped_line() > 0) {
      notes.push_back(s.label + ": the last snapshot, cut short by the end of the file at line " +
                      std::to_string(s.reader->dropped_line()) + ", dropped (--drop-incomplete-last)");
    }
    if (s.repeats > 0) {
      notes.push_back(s.label + ": " + std::to_string(s.repeats) +
                      " snapshot(s) repeating the previous step skipped");
    }
    if (s.reader && s.reader->per_atom()) {
      notes.push_back(s.label + ": a per-atom contacts array (dump custom of fix wall/gran ... contacts): " +
                      std::to_string(s.not_in_contact) + " atom row(s) with the contact flag 0 skipped");
    }
    if (s.base_rows > 0 || s.base_base > 0) {
      notes.push_back(s.label + ": " + std::to_string(s.base_rows) + " row(s) with a sphere of the base (" +
                      o.base_particles + ") imported as base contacts, " + std::to_string(s.base_base) +
                      " row(s) of two base spheres skipped");
    }
    if (s.separated > 0) {
      notes.push_back(s.label + ": " + std::to_string(s.separated) +
                      " row(s) of pairs apart (negative overlap and no force: not contacts, as compute "
                      "pair/local writes every neighbour pair without `cutoff radius`) dropped");
    }
    if (s.unloaded > 0) {
      notes.push_back(s.label + ": " + std::to_string(s.unloaded) +
                      " row(s) overlapping but with exactly zero force dropped (LAMMPS 2021's compute pair/local "
                      "writes zeros for JKR contacts shallower than the pull-off distance)");
    }
    if (s.missing_frames > 0) {
      notes.push_back(s.label + ": no snapshot at " + std::to_string(s.missing_frames) + " of the " +
                      std::to_string(report.contact_frames) + " contact frames' steps (the first: step " +
                      std::to_string(*s.first_missing_step) + "): those frames hold none of its contacts");
    }
  }
  if (signals) {
    sc::create_timeseries(f);
    f.append(sc::timeseries_step, std::span<const std::int64_t>(signals->step));
    f.append(sc::timeseries_time, std::span<const double>(signals->time));
    f.append(value_of(sc::base_force), std::span<const double>(signals->base));
    f.append(value_of(sc::blade_force), std::span<const double>(signals->blade));
    f.append(value_of(sc::blade_position), std::span<const double>(signals->position));
    if (!signals->position_note.empty())
      f.write_string_attribute(value_of(sc::blade_position), "note", signals->position_note);
    report.samples = signals->step.size();
  }

  // /parameters: what the command line gave, the time step, the config and the walls.
  {
    const char* p = sc::parameters;
    namespace pm = sc::param;
    const CaseParameters& cp = o.parameters;
    f.create_group(p);
    const std::pair<const char*, const std::optional<double>*> numbers[] = {
        {pm::gap_height, &cp.gap_height},
        {pm::blade_speed, &cp.blade_speed},
        {pm::blade_thickness, &cp.blade_thickness},
        {pm::lift_start_time, &cp.lift_start_time},
        {pm::motion_start_time, &cp.motion_start_time},
        {pm::blade_start_x, &cp.blade_start_x},
        {pm::base_top_z, &cp.base_top_z},
        {pm::base_roughness_ra, &cp.base_roughness_ra},
        {pm::layer_x_min, &cp.layer_x_min},
        {pm::layer_x_max, &cp.layer_x_max},
        {pm::d90, &cp.d90},
        {pm::surface_energy, &cp.surface_energy}};
    for (const auto& [name, v] : numbers)
      if (*v) f.write_double_attribute(p, name, **v);
    f.write_double_attribute(p, pm::time_step, dt);
    if (cp.base_type) f.write_string_attribute(p, pm::base_type, *cp.base_type);
    if (cp.surface_energy_convention)
      f.write_string_attribute(p, pm::surface_energy_convention, *cp.surface_energy_convention);
    if (cp.seed) f.write_int_attribute(p, pm::seed, *cp.seed);
    f.write_string_attribute(p, pm::config, config_text(o));
    f.write_string_attribute(p, "import_notes", notes.empty() ? std::string("none") : join(notes, "\n"));
    f.create_group(sc::parameters_walls);
    f.write_string_attribute(sc::parameters_walls, std::to_string(sc::base_wall_id), sc::base_wall_name);
    f.write_string_attribute(sc::parameters_walls, std::to_string(sc::blade_wall_id), sc::blade_wall_name);
    for (std::size_t k = 0; k < other_walls.size(); ++k)
      f.write_string_attribute(sc::parameters_walls, std::to_string(-3 - static_cast<std::int64_t>(k)),
                               other_walls[k]);
  }
  f.close();

  const sc::SchemaReport check = sc::check_dump(tmp);
  if (!check.ok()) {
    throw IoError(o.output + ": the converted dump fails the schema check (a bug of jamscope import): " +
                  join(check.messages(), "; "));
  }
  fs::rename(tmp, o.output, ec);
  if (ec) throw IoError(o.output + ": cannot move the converted dump into place: " + ec.message());
  cleanup.keep = true;

  report.slots = n;
  report.slots_sometimes_empty = slots.sometimes_empty;
  return report;
}

}  // namespace jam::io_import
