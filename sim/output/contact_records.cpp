#include "sim/output/contact_records.hpp"

namespace jam {

std::int64_t wall_dump_id(const World& world, std::size_t k) {
  if (world.walls[k].name == "base") return -1;
  if (world.walls[k].name == "blade") return -2;
  std::int64_t other = 0;
  for (std::size_t q = 0; q < k; ++q)
    if (world.walls[q].name != "base" && world.walls[q].name != "blade") ++other;
  return -3 - other;
}

namespace {
void push(std::vector<ContactRecord>& out, const std::optional<XzRegion>& region, std::int64_t a, std::int64_t b,
          const Vec3& force, const Vec3& n, const Vec3& point, double overlap) {
  if (region && !region->contains(point)) return;
  ContactRecord r;
  r.id_a = a;
  r.id_b = b;
  r.normal_force = force.dot(n) * n;
  r.tangential_force = force - r.normal_force;
  r.point = point;
  r.overlap = overlap;
  out.push_back(r);
}
}  // namespace

std::vector<ContactRecord> collect_contacts(const World& world, const std::optional<XzRegion>& region) {
  const Particles& p = world.p;
  const std::size_t n = p.size();
  std::vector<ContactRecord> out;
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = world.nl.start[i]; k < world.nl.start[i + 1]; ++k) {
      if (!world.nl.active[k]) continue;
      const std::uint32_t j = world.nl.j[k];
      const Vec3 d = world.box.separation(p.x[i], p.x[j]);
      const double dist = d.norm();
      const Vec3 nn = d / dist;
      const double overlap = p.radius[i] + p.radius[j] - dist;
      Vec3 point = p.x[i] - (p.radius[i] - 0.5 * overlap) * nn;
      point.y() = world.box.wrap_y(point.y());
      push(out, region, p.id[i], p.id[j], world.nl.force_of(k), nn, point, overlap);
    }
  for (std::size_t k = 0; k < world.walls.size(); ++k) {
    const Wall& wall = world.walls[k];
    const std::int64_t wid = wall_dump_id(world, k);
    if (wall.kind == WallKind::rough_plane) {
      for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t e = world.caps.start[i]; e < world.caps.start[i + 1]; ++e) {
          if (!world.caps.active[e]) continue;
          const Vec3 d = world.box.separation(p.x[i], world.rough.centres[world.caps.cap[e]]);
          const double dist = d.norm();
          const Vec3 nn = d / dist;
          const double overlap = p.radius[i] + world.rough.cap_radius - dist;
          Vec3 point = p.x[i] - (p.radius[i] - 0.5 * overlap) * nn;
          point.y() = world.box.wrap_y(point.y());
          push(out, region, p.id[i], wid, world.caps.force[e], nn, point, overlap);
        }
      continue;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t slot = k * n + i;
      if (!world.wall_contacts.active[slot]) continue;
      const WallHit hit = wall_hit(wall, p.x[i]);
      push(out, region, p.id[i], wid, world.wall_contacts.force[slot], hit.n, p.x[i] - hit.dist * hit.n,
           p.radius[i] - hit.dist);
    }
  }
  return out;
}

}  // namespace jam
