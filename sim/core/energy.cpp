#include "sim/core/energy.hpp"

#include <cmath>

namespace jam {

namespace {
double hertz_energy(double e_star, double r_eff, double overlap) {
  return overlap > 0.0 ? 8.0 / 15.0 * e_star * std::sqrt(r_eff) * std::pow(overlap, 2.5) : 0.0;
}
}  // namespace

Energy energy(const World& w) {
  const Particles& p = w.p;
  Energy e;
  for (std::size_t i = 0; i < p.size(); ++i) {
    e.kinetic += 0.5 * p.mass[i] * p.v[i].squaredNorm();
    e.rotational += 0.5 * p.inertia[i] * p.w[i].squaredNorm();
    e.potential -= p.mass[i] * w.gravity.dot(p.x[i]);
    for (std::uint32_t k = w.nl.start[i]; k < w.nl.start[i + 1]; ++k) {
      const std::uint32_t j = w.nl.j[k];
      const double overlap = p.radius[i] + p.radius[j] - w.box.separation(p.x[i], p.x[j]).norm();
      const double r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      e.elastic += hertz_energy(w.pairs(p.species[i], p.species[j]).e_star, r_eff, overlap);
    }
    for (const Wall& wall : w.walls) {
      if (wall.kind == WallKind::rough_plane) continue;
      const WallHit hit = wall_hit(wall, p.x[i]);
      e.elastic += hertz_energy(w.pairs(p.species[i], wall.material).e_star, p.radius[i], p.radius[i] - hit.dist);
    }
  }
  return e;
}

}  // namespace jam
