#pragma once
// The contacts of the current step as plain records, in the dump's terms
// (docs/dump-schema.md /contacts): particle ids, walls as negative ids, forces
// on the first of the pair split into normal and tangential parts, contact
// point and overlap. Read from the state the force loop left, so writing them
// costs no second force evaluation.
#include <cstdint>
#include <optional>
#include <vector>

#include "sim/core/world.hpp"

namespace jam {

struct ContactRecord {
  std::int64_t id_a = 0, id_b = 0;  // id_b < 0: a wall (-1 base, -2 blade, -3 ... others)
  Vec3 normal_force = Vec3::Zero();      // on a [N]
  Vec3 tangential_force = Vec3::Zero();  // on a [N]
  Vec3 point = Vec3::Zero();             // [m]
  double overlap = 0.0;                  // [m], negative for a stretched JKR neck
};

// Axis-aligned region in x and z (all of the periodic y); a contact is kept
// when its point lies inside.
struct XzRegion {
  double x_min, x_max, z_min, z_max;
  bool contains(const Vec3& p) const { return p.x() >= x_min && p.x() <= x_max && p.z() >= z_min && p.z() <= z_max; }
};

// Dump id of wall k: "base" -1, "blade" -2, the others -3, -4, ... in scene order.
std::int64_t wall_dump_id(const World& world, std::size_t k);

// Every active contact (particle-particle first, by row, then walls), or those
// whose point is inside the region.
std::vector<ContactRecord> collect_contacts(const World& world, const std::optional<XzRegion>& region = std::nullopt);

}  // namespace jam
