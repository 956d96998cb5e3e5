#pragma once
// Everything a running simulation is: plain data advanced by free functions
// (forces.hpp, integrate.hpp). Built once from a Scene by make_world.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/geometry/box.hpp"
#include "sim/contact/contact_law.hpp"
#include "sim/core/neighbor_list.hpp"
#include "sim/contact/pair_table.hpp"
#include "sim/core/particles.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/walls.hpp"

namespace jam {

// Contacts of each particle with the caps of the rough base (CSR by particle).
struct CapList {
  std::vector<std::uint32_t> start;  // n + 1
  std::vector<std::uint32_t> cap;    // index into RoughBase::centres
  std::vector<ContactHistory> hist;
  std::vector<std::uint8_t> active;
  std::vector<Vec3> force;  // on the particle, last step (for contact output)
};

// Contacts with planes and blocks: one slot per (wall, particle), checked every
// step because blocks move.
struct WallContacts {
  std::vector<ContactHistory> hist;  // wall-major: w * n + i
  std::vector<std::uint8_t> active;
  std::vector<Vec3> force;  // on the particle, last step (for contact output)
};

struct Timers {
  double neighbor = 0.0, force = 0.0, integrate = 0.0;  // wall-clock [s]
  double pairs = 0.0;  // the particle-pair part of `force` [s]
  std::int64_t rebuilds = 0;
};

// The deepest particle-particle overlap of the run, as a fraction of the smaller
// radius. A chain jammed between a kinematic blade and the base is squeezed
// until it gives way (the blade does not yield), so deep overlaps are physics
// to be reported, not an error; only one past the smaller radius, where Hertz
// and JKR mean nothing, stops the run.
struct OverlapRecord {
  double deepest = 0.0;         // overlap / min(r_i, r_j)
  std::int64_t step = -1;       // when it was reached
  std::int64_t id_i = -1, id_j = -1;
  std::int64_t deep_pair_steps = 0;  // pair-steps beyond kDeepOverlapFraction
};
inline constexpr double kDeepOverlapFraction = 0.5;

struct World {
  Box box;
  PairTable pairs;
  std::vector<Wall> walls;
  RoughBase rough;
  Particles p;
  PairList nl;
  PairList nl_spare;  // the list before the last rebuild: its buffers are reused by the next
  CapList caps;
  WallContacts wall_contacts;
  CellGrid grid;

  Vec3 gravity = Vec3(0, 0, -9.81);
  double dt = 0.0;          // [s]
  double time = 0.0;        // [s]
  std::int64_t step = 0;
  double skin = 0.0;        // Verlet skin [m]
  double detach_margin = 0.0;  // largest |delta_c| of any pair type [m]
  double max_radius = 0.0;
  std::vector<Vec3> x_at_build;  // positions at the last neighbour build
  // Bit k set: particle i may touch wall k before the next rebuild, or, for a moving
  // wall, before that wall has moved more than the skin since wall_mark_offset[k]
  // (mark_walls_near). The rough base's caps have lists of their own.
  std::vector<std::uint64_t> wall_near;
  std::vector<Vec3> wall_mark_offset;  // each wall's offset when wall_near was marked
  bool needs_rebuild = true;

  std::int64_t removed = 0;  // particles that left the box, since the start
  std::vector<std::int64_t> removed_ids;
  OverlapRecord overlap;
  Timers timers;
};

// Builds the world (pair table, walls, rough base, particles, first neighbour
// list and forces). Throws ConfigError for scenes that cannot be run, e.g. a
// time step above the safe bound without force_time_step.
World make_world(const Scene& scene);

// Rayleigh time of the smallest particle, minimum over materials in use [s].
double rayleigh_time(const Scene& scene);

}  // namespace jam
