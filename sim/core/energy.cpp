#include "sim/core/energy.hpp"

#include <cmath>

namespace jam {

namespace {
double hertz_energy(double e_star, double r_eff, double overlap) {
  return overlap > 0.0 ? 8.0 / 15.0 * e_star * std::sqrt(r_eff) * std::pow(overlap, 2.5) : 0.0;
}
}  // namespace

Energy energy(const World& world) {
  const Particles& p = world.p;
  Energy e;
  for (std::size_t i = 0; i < p.size(); ++i) {
    e.kinetic += 0.5 * p.mass[i] * p.v[i].squaredNorm();
    e.rotational += 0.5 * p.inertia[i] * p.omega[i].squaredNorm();
    e.potential -= p.mass[i] * world.gravity.dot(p.x[i]);
    for (std::uint32_t k = world.nl.start[i]; k < world.nl.start[i + 1]; ++k) {
      const std::uint32_t j = world.nl.j[k];
      const double overlap = p.radius[i] + p.radius[j] - world.box.separation(p.x[i], p.x[j]).norm();
      const double r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      e.elastic += hertz_energy(world.pairs(p.species[i], p.species[j]).e_star, r_eff, overlap);
    }
    for (const Wall& wall : world.walls) {
      if (wall.kind == WallKind::rough_plane) continue;
      const WallHit hit = wall_hit(wall, p.x[i]);
      e.elastic += hertz_energy(world.pairs(p.species[i], wall.material).e_star, p.radius[i], p.radius[i] - hit.dist);
    }
  }
  return e;
}

}  // namespace jam
