#include "sim/core/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "sim/schema/errors.hpp"
#include "sim/core/forces.hpp"
#include "sim/core/integrate.hpp"
#include "sim/core/neighbor_update.hpp"

namespace jam {

double rayleigh_time(const Scene& scene) {
  double t = std::numeric_limits<double>::infinity();
  for (const auto& ps : scene.particles) {
    const int m = material_index(scene, ps.material);
    if (m < 0) continue;
    const auto& mat = scene.materials[static_cast<std::size_t>(m)];
    const double g = mat.youngs_modulus / (2.0 * (1.0 + mat.poisson_ratio));
    t = std::min(t, std::numbers::pi * ps.radius * std::sqrt(mat.density / g) /
                        (0.1631 * mat.poisson_ratio + 0.8766));
  }
  return t;
}

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

double choose_time_step(const Scene& s) {
  const double t_r = rayleigh_time(s);
  const std::string& file = s.source_file;
  if (s.run.time_step <= 0.0) {
    if (!std::isfinite(t_r))
      throw ConfigError(file, "run.time_step", "required when the scene has no particles (no Rayleigh time)");
    if (s.run.time_step_fraction > kMaxTimeStepFraction && !s.run.force_time_step)
      throw ConfigError(file, "run.time_step_fraction",
                        "expected at most " + fmt(kMaxTimeStepFraction) + " of the Rayleigh time, got " +
                            fmt(s.run.time_step_fraction) + " (set run.force_time_step = true to run anyway)");
    return s.run.time_step_fraction * t_r;
  }
  if (s.run.time_step > kMaxTimeStepFraction * t_r && !s.run.force_time_step)
    throw ConfigError(file, "run.time_step",
                      "expected at most " + fmt(kMaxTimeStepFraction) + " x Rayleigh time = " +
                          fmt(kMaxTimeStepFraction * t_r) + " s, got " + fmt(s.run.time_step) + " s (" +
                          fmt(s.run.time_step / t_r) +
                          " t_R; set run.force_time_step = true to run anyway)");
  return s.run.time_step;
}

Wall make_wall(const Scene& s, const WallSpec& ws) {
  Wall w;
  w.kind = ws.kind;
  w.name = ws.name;
  w.material = material_index(s, ws.material);
  w.point = ws.point;
  w.normal = ws.normal.normalized();
  w.lower0 = ws.lower;
  w.upper0 = ws.upper;
  w.motion = ws.motion;
  w.lower_radius = ws.lower_radius;
  w.upper_radius = ws.upper_radius;
  w.height = ws.height;
  return w;
}

}  // namespace

World make_world(const Scene& s) {
  World w;
  w.box.lower = s.domain.lower;
  w.box.upper = s.domain.upper;
  w.pairs = build_pair_table(s);
  w.gravity = s.run.gravity;
  w.dt = choose_time_step(s);

  double r_min = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < s.particles.size(); ++k) {
    const ParticleSpec& ps = s.particles[k];
    const int m = material_index(s, ps.material);
    const std::int64_t id = ps.id >= 0 ? ps.id : static_cast<std::int64_t>(k);
    Vec3 x = ps.position;
    x.y() = w.box.wrap_y(x.y());
    add_sphere(w.p, id, x, ps.velocity, ps.angular_velocity, ps.radius,
               s.materials[static_cast<std::size_t>(m)].density, m);
    w.max_radius = std::max(w.max_radius, ps.radius);
    r_min = std::min(r_min, ps.radius);
  }

  for (std::size_t k = 0; k < s.walls.size(); ++k) {
    const WallSpec& ws = s.walls[k];
    w.walls.push_back(make_wall(s, ws));
    if (ws.kind == WallKind::rough_plane) {
      if (!w.rough.empty())
        throw ConfigError(s.source_file, "walls[" + std::to_string(k) + "].type", "only one rough_plane is supported");
      w.rough = build_rough_base(ws, static_cast<int>(k), w.box);
    }
  }

  // The list must also hold stretched JKR necks: up to |delta_c| beyond touching.
  const double r_far = std::max({w.max_radius, w.rough.cap_radius, 0.0});
  for (const auto& pp : w.pairs.table)
    w.detach_margin = std::max(w.detach_margin, -jkr_detach_overlap(r_far, pp.e_star, pp.work_of_adhesion));
  const double auto_skin = std::isfinite(r_min) ? 0.5 * r_min : 0.0;
  w.skin = s.run.skin > 0.0 ? s.run.skin : auto_skin;
  w.skin = std::max(w.skin, 4.0 * w.detach_margin);

  const double cutoff = 2.0 * w.max_radius + w.skin;
  if (!s.particles.empty() && w.box.width_y() < 2.0 * cutoff)
    throw ConfigError(s.source_file, "domain.upper",
                      "the periodic width in y must be at least twice the interaction range (" + fmt(2.0 * cutoff) +
                          " m for the largest particle), got " + fmt(w.box.width_y()) + " m");
  // A third of the largest range: see build_pair_list for why cells are smaller than it.
  w.grid = make_cell_grid(w.box, std::max(cutoff / 3.0, 1e-12));
  update_walls(w);
  rebuild_neighbors(w);
  compute_forces(w);
  w.timers.pairs = 0.0;  // the timers count the steps (advance), not this set-up
  return w;
}

}  // namespace jam
