#include "sim/scene/walls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace jam {

// The centre is inside the block (a deep penetration): push out through the nearest face.
WallHit block_hit_inside(const Wall& wall, const Vec3& x) {
  const Vec3 lo = wall.lower(), hi = wall.upper();
  double best = std::numeric_limits<double>::infinity();
  WallHit hit{Vec3(0, 0, 1), 0.0};
  for (int k = 0; k < 3; ++k) {
    const double to_lo = x[k] - lo[k], to_hi = hi[k] - x[k];
    if (to_lo < best) {
      best = to_lo;
      hit.n = -Vec3::Unit(k);
    }
    if (to_hi < best) {
      best = to_hi;
      hit.n = Vec3::Unit(k);
    }
  }
  hit.dist = -best;
  return hit;
}

WallHit cone_hit(const Wall& wall, const Vec3& x) {
  const Vec3 c = wall.point + wall.offset;
  const double dx = x.x() - c.x(), dy = x.y() - c.y(), h = x.z() - c.z();
  const double rho = std::hypot(dx, dy);
  // Meridian from A = (lower_radius, 0) to B = (upper_radius, height).
  const double sr = wall.upper_radius - wall.lower_radius, sh = wall.height;
  const double t = std::clamp(((rho - wall.lower_radius) * sr + h * sh) / (sr * sr + sh * sh), 0.0, 1.0);
  const double d_rho = rho - (wall.lower_radius + t * sr), d_h = h - t * sh;
  const double dist = std::hypot(d_rho, d_h);
  // On the axis every azimuth is as close; any radial direction will do.
  const Vec3 e_rho = rho > 0.0 ? Vec3(dx / rho, dy / rho, 0.0) : Vec3(1, 0, 0);
  if (dist > 0.0) return {(d_rho * e_rho + d_h * Vec3::UnitZ()) / dist, dist};
  // A centre on the shell itself: push it to the inner side, along the face normal.
  const double len = std::hypot(sr, sh);
  return {(-sh * e_rho + sr * Vec3::UnitZ()) / len, 0.0};
}

RoughBase build_rough_base(const WallSpec& spec, int wall_index, const Box& box) {
  RoughBase rb;
  rb.wall = wall_index;
  rb.cap_radius = spec.cap_radius;
  rb.top_z = spec.top_z;
  // y is periodic: an integer number of caps must tile the width exactly; round
  // up so the pitch never exceeds the given spacing (a wider pitch could open holes).
  rb.ny = std::max(1, static_cast<int>(std::ceil(box.width_y() / spec.cap_spacing - 1e-9)));
  rb.pitch_y = box.width_y() / rb.ny;
  rb.pitch_x = spec.cap_spacing;
  const double len = box.upper.x() - box.lower.x();
  rb.nx = static_cast<int>(std::ceil(len / rb.pitch_x)) + 1;
  rb.x0 = box.lower.x();
  rb.y0 = box.lower.y() + 0.5 * rb.pitch_y;
  std::mt19937_64 rng(spec.cap_seed);
  std::uniform_real_distribution<double> jitter(-spec.cap_jitter, spec.cap_jitter);
  rb.centres.resize(static_cast<std::size_t>(rb.nx) * rb.ny);
  for (int ix = 0; ix < rb.nx; ++ix)
    for (int iy = 0; iy < rb.ny; ++iy) {
      const double jx = spec.cap_jitter > 0.0 ? jitter(rng) : 0.0;
      const double jy = spec.cap_jitter > 0.0 ? jitter(rng) : 0.0;
      rb.centres[static_cast<std::size_t>(ix) * rb.ny + iy] =
          Vec3(rb.x0 + ix * rb.pitch_x + jx, rb.y0 + iy * rb.pitch_y + jy, rb.top_z - rb.cap_radius);
    }
  measure_roughness(rb, box);
  return rb;
}

double rough_surface_height(const RoughBase& rb, const Box& box, double x, double y) {
  const int ix = static_cast<int>(std::floor((x - rb.x0) / rb.pitch_x + 0.5));
  const int iy = static_cast<int>(std::floor((y - rb.y0) / rb.pitch_y + 0.5));
  double z = -std::numeric_limits<double>::infinity();
  // Jitter is below half a pitch, so the caps that can reach (x, y) are within two cells.
  for (int dx = -2; dx <= 2; ++dx) {
    const int cx = ix + dx;
    if (cx < 0 || cx >= rb.nx) continue;
    for (int dy = -2; dy <= 2; ++dy) {
      const int cy = ((iy + dy) % rb.ny + rb.ny) % rb.ny;
      const Vec3& c = rb.centres[static_cast<std::size_t>(cx) * rb.ny + cy];
      const double rx = x - c.x(), ry = box.wrap_dy(y - c.y());
      const double rho2 = rx * rx + ry * ry;
      if (rho2 < rb.cap_radius * rb.cap_radius) z = std::max(z, c.z() + std::sqrt(rb.cap_radius * rb.cap_radius - rho2));
    }
  }
  return z;
}

void measure_roughness(RoughBase& rb, const Box& box) {
  // 16 samples per pitch resolve a cap's profile to well below 1% in Ra.
  const double h = std::min(rb.pitch_x, rb.pitch_y) / 16.0;
  const double len = box.upper.x() - box.lower.x();
  const long sx_all = std::max(1L, static_cast<long>(len / h));
  const long sy = std::max(1L, static_cast<long>(box.width_y() / h));
  const long sx = std::min(sx_all, std::max(1L, 1000000L / sy));
  std::vector<double> z;
  z.reserve(static_cast<std::size_t>(sx * sy));
  for (long i = 0; i < sx; ++i)
    for (long j = 0; j < sy; ++j) {
      const double zz = rough_surface_height(rb, box, box.lower.x() + (static_cast<double>(i) + 0.5) * h,
                                             box.lower.y() + (static_cast<double>(j) + 0.5) * h);
      if (std::isfinite(zz)) z.push_back(zz);
    }
  double mean = 0.0;
  for (double v : z) mean += v;
  mean /= static_cast<double>(z.size());
  double ra = 0.0, zmin = z.front(), zmax = z.front();
  for (double v : z) {
    ra += std::abs(v - mean);
    zmin = std::min(zmin, v);
    zmax = std::max(zmax, v);
  }
  rb.ra = ra / static_cast<double>(z.size());
  rb.rz = zmax - zmin;
}

}  // namespace jam
