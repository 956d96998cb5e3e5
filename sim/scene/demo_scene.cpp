#include "sim/scene/demo_scene.hpp"

#include <cmath>
#include <random>

#include "sim/scene/psd.hpp"

namespace jam {

Scene demo_scene(const DemoOptions& o) {
  Scene s;
  s.source_file = "<demo>";
  s.source_text = "# built-in demo scene (jamscope demo)\n";
  const double width = 1.5e-3, length = 6e-3;
  s.domain.lower = Vec3(0.0, 0.0, -0.2e-3);
  s.domain.upper = Vec3(length, width, 4e-3);
  s.run.duration = o.duration;
  s.run.seed = o.seed;
  s.materials.push_back({"sand", 2650.0, 50e6, 0.3});
  s.materials.push_back({"steel", 7980.0, 193e9, 0.3});
  s.default_interaction = InteractionSpec{"", "", 0.65, 0.7, 0.8, 0.3, 8.0e-3};
  InteractionSpec blade = s.default_interaction;
  blade.material_a = "sand";
  blade.material_b = "steel";
  blade.friction = 0.44;
  s.interactions.push_back(blade);

  // Caps of 50 um on a 56 um square lattice: Ra close to the paper's 3.2 um.
  WallSpec base;
  base.kind = WallKind::rough_plane;
  base.name = "base";
  base.material = "sand";
  base.top_z = 0.0;
  base.cap_radius = 50e-6;
  base.cap_spacing = 56e-6;
  s.walls.push_back(base);

  // The blade: 1 mm thick, its bottom at the gap height, its front face behind the heap.
  const double front = 1.2e-3, thickness = 1e-3;
  WallSpec bl;
  bl.kind = WallKind::block;
  bl.name = "blade";
  bl.material = "steel";
  bl.lower = Vec3(front - thickness, -1.0, o.gap);
  bl.upper = Vec3(front, 1.0, 4e-3);
  // Constant acceleration over 5 ms to the spreading speed, then constant speed.
  const double ramp = 0.005;
  bl.motion.segments.push_back({o.settle_time, o.settle_time + ramp, Vec3::Zero(), Vec3(o.blade_speed, 0, 0)});
  bl.motion.segments.push_back({o.settle_time + ramp, std::numeric_limits<double>::infinity(),
                                Vec3(o.blade_speed, 0, 0), Vec3(o.blade_speed, 0, 0)});
  s.walls.push_back(bl);

  // The heap: particles on a loose lattice ahead of the blade, in random order of sizes.
  const auto d = sample_diameters(paper_psd(), o.particles, o.seed);
  const double pitch = 440e-6;  // above the largest diameter: no initial overlaps
  const int nx = 8, ny = static_cast<int>(std::floor(width / pitch));
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> jitter(-15e-6, 15e-6);
  for (int k = 0; k < o.particles; ++k) {
    const int ix = k % nx, iy = (k / nx) % ny, iz = k / (nx * ny);
    ParticleSpec p;
    p.position = Vec3(front + 0.25e-3 + pitch * ix + jitter(rng), pitch * (iy + 0.5) + jitter(rng),
                      0.25e-3 + pitch * iz);
    p.radius = 0.5 * d[static_cast<std::size_t>(k)];
    p.material = "sand";
    s.particles.push_back(p);
  }
  s.domain.upper.z() = std::max(s.domain.upper.z(), s.particles.back().position.z() + 1e-3);
  return s;
}

}  // namespace jam
