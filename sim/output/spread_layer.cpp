#include "sim/output/spread_layer.hpp"

#include "sim/schema/layer_criterion.hpp"
#include "sim/schema/schema.hpp"

namespace jam {

namespace {

double base_top_z(const World& world) {
  if (!world.rough.empty()) return world.rough.top_z;
  for (const Wall& wall : world.walls)
    if (wall.name == schema::base_wall_name && wall.kind == WallKind::plane) return wall.point.z();
  return 0.0;
}

}  // namespace

SpreadLayer spread_layer_of(const World& world, const SpreadingCase& c) {
  const SpreadingLayout l = spreading_layout(c);
  SpreadLayer s;
  s.x_min = l.layer_x_min;
  s.x_max = l.layer_x_max;
  s.base_top_z = base_top_z(world);
  s.cut_z = s.base_top_z + c.gap_height;
  double volume = 0.0;
  for (std::size_t i = 0; i < world.p.size(); ++i) {
    const Vec3& x = world.p.x[i];
    const double r = world.p.radius[i];
    if (x.x() + r <= s.x_min || x.x() - r >= s.x_max || !schema::in_spread_layer(x.z(), r, s.cut_z)) continue;
    if (x.x() >= s.x_min && x.x() <= s.x_max) ++s.particles;
    volume += schema::sphere_volume_between(x.x(), r, s.x_min, s.x_max);
  }
  const double area = (s.x_max - s.x_min) * c.width;
  s.phi = area > 0.0 ? volume / area : 0.0;
  return s;
}

}  // namespace jam
