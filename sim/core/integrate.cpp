#include "sim/core/parallel.hpp"
#include "sim/core/integrate.hpp"

#include <omp.h>

#include <cmath>
#include <limits>

#include "sim/core/simulation_error.hpp"
#include "sim/core/forces.hpp"
#include "sim/core/neighbor_update.hpp"

namespace jam {

void update_walls(World& world) {
  for (Wall& wall : world.walls) {
    if (wall.kind != WallKind::block && wall.kind != WallKind::cone) continue;
    wall.offset = wall.motion.displacement(world.time);
    wall.velocity = wall.motion.velocity(world.time);
  }
}

namespace {

[[noreturn]] void throw_not_finite(const World& world, std::int64_t step, std::size_t i) {
  throw SimulationError(step, world.p.id[i], "position or velocity is not finite");
}

// The opening half kick and the drift in one pass, which also finds the
// largest squared displacement since the last neighbour build and whether
// anyone left the box. A non-finite particle is reported here, before the
// rebuild could mistake it for one that left.
struct Drift {
  bool stale = false;  // a particle moved far enough to need a new list
  bool left = false;   // a particle left the box (x or z)
};

Drift kick_drift(World& world) {
  Particles& p = world.p;
  const std::size_t n = p.size();
  const double dt = world.dt, half_dt = 0.5 * world.dt;
  const Box box = world.box;
  double max_d2 = 0.0;
  int left = 0;
  std::size_t bad = std::numeric_limits<std::size_t>::max();
#pragma omp parallel for schedule(static) if (n >= kParallelMin) reduction(max : max_d2) reduction(| : left) \
    reduction(min : bad)
  for (std::size_t i = 0; i < n; ++i) {
    p.v[i] += (half_dt * p.inv_mass[i]) * p.force[i];
    p.omega[i] += (half_dt * p.inv_inertia[i]) * p.torque[i];
    if (!p.v[i].allFinite()) bad = std::min(bad, i);
    Vec3 x = p.x[i] + dt * p.v[i];
    x.y() = box.wrap_y(x.y());
    p.x[i] = x;
    max_d2 = std::max(max_d2, box.separation(x, world.x_at_build[i]).squaredNorm());
    left |= box.contains_xz(x) ? 0 : 1;
  }
  if (bad != std::numeric_limits<std::size_t>::max()) throw_not_finite(world, world.step + 1, bad);  // the step being taken
  const double thr = rebuild_threshold(world);
  return {max_d2 > thr * thr, left != 0};
}

}  // namespace

void advance(World& world) {
  double t0 = omp_get_wtime();
  const Drift drift = kick_drift(world);
  world.time = static_cast<double>(world.step + 1) * world.dt;
  update_walls(world);
  double t1 = omp_get_wtime();
  world.timers.integrate += t1 - t0;
  // A particle that left the box is removed from the lists as they are (remove_departed);
  // a new list is built only when one is due anyway. Particles leave often while the heap
  // falls off the far end (a rebuild every 15 steps when each departure forced one).
  const bool rebuild = drift.stale || world.needs_rebuild;
  if (rebuild || drift.left) {
    if (rebuild)
      rebuild_neighbors(world);
    else
      remove_departed(world);
    const double t2 = omp_get_wtime();
    world.timers.neighbor += t2 - t1;
    t1 = t2;
  }
  // The closing half kick is part of the per-particle sums (counted in the force timer).
  const std::size_t bad = compute_forces_and_close_step(world);
  world.timers.force += omp_get_wtime() - t1;
  ++world.step;
  if (bad != std::numeric_limits<std::size_t>::max()) throw_not_finite(world, world.step, bad);
}

void advance(World& world, std::int64_t n) {
  for (std::int64_t k = 0; k < n; ++k) advance(world);
}

}  // namespace jam
