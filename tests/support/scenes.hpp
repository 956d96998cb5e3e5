#pragma once
// Small scenes for the physics tests, built in code. The material is the
// paper's sand unless a test changes it.
#include <cmath>
#include <string>

#include "sim/scene/scene.hpp"
#include "sim/core/world.hpp"

namespace jam::test {

inline Scene sand_scene(const Vec3& lower, const Vec3& upper) {
  Scene s;
  s.source_file = "<test>";
  s.domain.lower = lower;
  s.domain.upper = upper;
  s.materials.push_back({"sand", 2650.0, 50e6, 0.3});
  s.default_interaction = InteractionSpec{"", "", 0.65, 0.7, 0.8, 0.3, 8.0e-3};
  s.run.duration = 1.0;
  return s;
}

// Hertz only: no cohesion, no rolling resistance.
inline void make_hertz(Scene& s, double restitution = 0.7, double friction = 0.65) {
  s.default_interaction.surface_energy = 0.0;
  s.default_interaction.rolling_friction = 0.0;
  s.default_interaction.restitution = restitution;
  s.default_interaction.friction = friction;
}

inline void add_particle(Scene& s, const Vec3& x, double r, const Vec3& v = Vec3::Zero(),
                         const Vec3& omega = Vec3::Zero()) {
  ParticleSpec p;
  p.position = x;
  p.velocity = v;
  p.angular_velocity = omega;
  p.radius = r;
  p.material = "sand";
  s.particles.push_back(p);
}

inline void add_plane(Scene& s, const std::string& name, const Vec3& point, const Vec3& normal) {
  WallSpec wall;
  wall.kind = WallKind::plane;
  wall.name = name;
  wall.material = "sand";
  wall.point = point;
  wall.normal = normal;
  s.walls.push_back(wall);
}

// Effective constants of the sand-sand pair.
inline double e_star_sand() { return 1.0 / (2.0 * (1.0 - 0.09) / 50e6); }

inline double sphere_mass(double r, double rho = 2650.0) { return rho * 4.0 / 3.0 * M_PI * r * r * r; }
}  // namespace jam::test

namespace jam::test {
inline std::size_t index_of(const World& world, std::int64_t id) {
  for (std::size_t i = 0; i < world.p.size(); ++i)
    if (world.p.id[i] == id) return i;
  return world.p.size();
}

// The smallest scene file with one cohesive sand: its [contact] section holds
// contact_lines ("key = value\n" each), for tests of the [contact] keys.
inline std::string sand_scene_toml(const std::string& contact_lines) {
  return "[run]\nduration = 1e-3\n[domain]\nlower = [0, 0, 0]\nupper = [1e-3, 1e-3, 1e-3]\n[contact]\n" +
         contact_lines +
         "[[materials]]\nname = \"sand\"\ndensity = 2650\nyoungs_modulus = 50e6\npoisson_ratio = 0.3\n"
         "[interaction]\nsurface_energy = 8e-3\n";
}
}  // namespace jam::test
