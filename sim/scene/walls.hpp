#pragma once
// Walls at run time: infinite planes, moving blocks (the blade, with real
// edges and corners), static conical shells (a funnel), and the rough base
// made of fixed overlapping spherical caps. A wall is a contact partner of
// infinite mass.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "sim/geometry/box.hpp"
#include "sim/scene/kinematic_path.hpp"
#include "sim/scene/scene.hpp"
#include "sim/geometry/vec.hpp"

namespace jam {

struct Wall {
  WallKind kind = WallKind::plane;
  std::string name;
  int material = 0;
  Vec3 point = Vec3::Zero(), normal = Vec3(0, 0, 1);  // plane; cone: centre of the lower circle
  double lower_radius = 0.0, upper_radius = 0.0, height = 0.0;  // cone [m]
  Vec3 lower0 = Vec3::Zero(), upper0 = Vec3::Zero();  // block at t = 0
  KinematicPath motion;
  Vec3 offset = Vec3::Zero();    // block or cone displacement now [m]
  Vec3 velocity = Vec3::Zero();  // block or cone velocity now [m s-1]
  Vec3 force = Vec3::Zero();     // total force of the particles on this wall, last step [N]

  Vec3 lower() const { return lower0 + offset; }
  Vec3 upper() const { return upper0 + offset; }
};

// Fixed caps of radius R on a square lattice (optionally jittered) with tops at
// top_z; the surface is closed when the pitch is below sqrt(2) R.
struct RoughBase {
  int wall = -1;              // index of the wall these caps belong to
  double cap_radius = 0.0;    // [m]
  double top_z = 0.0;         // [m]
  double pitch_x = 0.0, pitch_y = 0.0;  // [m]
  double x0 = 0.0, y0 = 0.0;  // centre of cap (0, 0) [m]
  int nx = 0, ny = 0;         // caps along x and (periodic) y
  std::vector<Vec3> centres;  // ix * ny + iy
  double ra = 0.0;            // arithmetic mean roughness of the built surface [m]
  double rz = 0.0;            // peak-to-valley height [m]

  bool empty() const { return centres.empty(); }
};

// Signed distance to the plane and the contact normal for a sphere centre.
struct WallHit {
  Vec3 n;       // unit normal, wall -> particle
  double dist;  // centre to the closest wall point [m] (negative: centre inside)
};

// Inline: called for every particle and wall at every step.
inline WallHit plane_hit(const Wall& wall, const Vec3& x) { return {wall.normal, (x - wall.point).dot(wall.normal)}; }

// Closest point of the box: faces, edges and corners alike.
WallHit block_hit_inside(const Wall& wall, const Vec3& x);
inline WallHit block_hit(const Wall& wall, const Vec3& x) {
  const Vec3 q = x.cwiseMax(wall.lower()).cwiseMin(wall.upper());
  const Vec3 d = x - q;
  const double dist2 = d.squaredNorm();
  if (dist2 > 0.0) {
    const double dist = std::sqrt(dist2);
    return {d / dist, dist};
  }
  return block_hit_inside(wall, x);
}

// Closest point of the conical shell's meridian segment, found in the half-plane
// (rho, z) through the particle and the axis; the rims are the segment's ends.
WallHit cone_hit(const Wall& wall, const Vec3& x);

// Any wall but the rough plane, whose caps are contacts of their own.
inline WallHit wall_hit(const Wall& wall, const Vec3& x) {
  switch (wall.kind) {
    case WallKind::plane: return plane_hit(wall, x);
    case WallKind::block: return block_hit(wall, x);
    case WallKind::cone: return cone_hit(wall, x);
    case WallKind::rough_plane: break;
  }
  return {Vec3(0, 0, 1), std::numeric_limits<double>::infinity()};
}

// A wall that never moves: a contact farther than the skin at a rebuild cannot
// form before the next one.
inline bool is_static_surface(const Wall& wall) {
  return wall.kind == WallKind::plane || (wall.kind == WallKind::cone && wall.motion.segments.empty());
}

RoughBase build_rough_base(const WallSpec& spec, int wall_index, const Box& box);
// Height of the cap surface at (x, y) [m]; used for Ra and for placing particles.
double rough_surface_height(const RoughBase& rb, const Box& box, double x, double y);
// Ra and Rz measured on a fine grid over the whole base (at most ~1e6 samples).
void measure_roughness(RoughBase& rb, const Box& box);

}  // namespace jam
