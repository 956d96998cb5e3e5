#include "analysis/layer/laguerre_packing.hpp"

#include <CGAL/Convex_hull_3/dual/halfspace_intersection_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "analysis/layer/size_distribution.hpp"
#include "sim/schema/layer_criterion.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::layer {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb0 = CGAL::Regular_triangulation_vertex_base_3<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::size_t, K, Vb0>;
using Cb = CGAL::Regular_triangulation_cell_base_3<K>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Rt = CGAL::Regular_triangulation_3<K, Tds>;
using Mesh = CGAL::Surface_mesh<K::Point_3>;

// The spheres the diagram is built from: the given ones, then their periodic images in y.
struct Site {
  double x, y, z, r;
  std::size_t source;
};

std::vector<Site> sites_of(std::span<const Sphere> spheres, const Region& region, double margin) {
  std::vector<Site> sites;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const Sphere& s = spheres[i];
    sites.push_back({s.x, wrap_y(s.y, region), s.z, s.r, i});
  }
  if (!region.periodic_y) return sites;
  const std::size_t n = sites.size();
  const auto periods = static_cast<int>(std::ceil(margin / region.width));
  const double lo = region.y_min - margin, hi = region.y_min + region.width + margin;
  for (int k = -periods; k <= periods; ++k) {
    if (k == 0) continue;
    for (std::size_t i = 0; i < n; ++i) {
      const double y = sites[i].y + k * region.width;
      if (y >= lo && y <= hi) sites.push_back({sites[i].x, y, sites[i].z, sites[i].r, sites[i].source});
    }
  }
  return sites;
}

// The cell's planes in coordinates centred on the sphere and scaled by its radius, so the
// dual construction works on numbers near 1. Plane a x + b y + c z + d = 0 bounds the cell
// on its negative side. The radical half-space of neighbour j: |q - q_j|^2 - w_j >= |q|^2 - w_i.
struct Frame {
  double cx, cy, cz, scale;
  K::Plane_3 wall(double nx, double ny, double nz, double at_x, double at_y, double at_z) const {
    // n . (q - q0) <= 0 with q0 the wall's point in cell coordinates
    const double qx = (at_x - cx) / scale, qy = (at_y - cy) / scale, qz = (at_z - cz) / scale;
    return {nx, ny, nz, -(nx * qx + ny * qy + nz * qz)};
  }
};

// The volume inside a closed polyhedron of convex faces: the origin's cones over the faces'
// fans. Where several planes meet at a point (a lattice's cells), the dual construction
// leaves faces with repeated vertices, on which PMP's triangulation fails; their fan
// triangles have no area and add nothing here.
double enclosed_volume(const Mesh& mesh) {
  double six_v = 0.0;
  for (const auto f : mesh.faces()) {
    const auto h0 = mesh.halfedge(f);
    const K::Vector_3 p0 = mesh.point(mesh.target(h0)) - CGAL::ORIGIN;
    for (auto h = mesh.next(h0); mesh.next(h) != h0; h = mesh.next(h)) {
      const K::Vector_3 p1 = mesh.point(mesh.target(h)) - CGAL::ORIGIN;
      const K::Vector_3 p2 = mesh.point(mesh.target(mesh.next(h))) - CGAL::ORIGIN;
      six_v += CGAL::scalar_product(p0, CGAL::cross_product(p1, p2));
    }
  }
  return six_v / 6.0;
}

std::optional<double> cell_volume(const Frame& f, double r_i, const std::vector<const Site*>& neighbours,
                                  const std::vector<K::Plane_3>& walls) {
  std::vector<K::Plane_3> planes = walls;
  const double s2 = f.scale * f.scale;
  for (const Site* n : neighbours) {
    const double dx = (n->x - f.cx) / f.scale, dy = (n->y - f.cy) / f.scale, dz = (n->z - f.cz) / f.scale;
    const double rhs = 0.5 * (dx * dx + dy * dy + dz * dz - (n->r * n->r - r_i * r_i) / s2);
    // The centre must lie strictly inside its own cell to seed the dual construction.
    if (!(rhs > 1e-12)) return std::nullopt;
    planes.emplace_back(dx, dy, dz, -rhs);
  }
  Mesh mesh;
  CGAL::halfspace_intersection_3(planes.begin(), planes.end(), mesh, K::Point_3(0.0, 0.0, 0.0));
  const double v = enclosed_volume(mesh);
  if (!(v > 0.0)) return std::nullopt;
  return v * s2 * f.scale;
}

}  // namespace

LaguerrePacking laguerre_packing(std::span<const Sphere> spheres, const Region& region, double base_top_z,
                                 double height) {
  if (!(height > 0.0) || !std::isfinite(height))
    throw std::invalid_argument("laguerre packing: expected a slab height > 0, got " + schema::number_text(height));
  if (!(region.area() > 0.0)) throw std::invalid_argument("laguerre packing: expected a region with area");
  double d_max = 0.0;
  for (const Sphere& s : spheres) {
    if (!(s.r > 0.0) || !std::isfinite(s.r))
      throw std::invalid_argument("laguerre packing: expected radii > 0, got " + schema::number_text(s.r));
    d_max = std::max(d_max, 2.0 * s.r);
  }
  LaguerrePacking out;
  out.base_top_z = base_top_z;
  out.height = height;
  const double top = base_top_z + height;
  const double x_end = region.x_max, y_end = region.y_min + region.width;
  // A cell reaches at most a few diameters from its centre in a packing; past the margin the
  // y walls bound what the images leave open.
  const double margin = 3.0 * d_max;
  const std::vector<Site> sites = sites_of(spheres, region, margin);

  std::vector<std::pair<K::Weighted_point_3, std::size_t>> points;
  points.reserve(sites.size());
  for (std::size_t k = 0; k < sites.size(); ++k)
    points.emplace_back(K::Weighted_point_3(K::Point_3(sites[k].x, sites[k].y, sites[k].z), sites[k].r * sites[k].r), k);
  Rt rt(points.begin(), points.end());
  std::vector<Rt::Vertex_handle> vertex_of(spheres.size());
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
    if (v->info() < spheres.size()) vertex_of[v->info()] = v;

  const double y_lo = region.periodic_y ? region.y_min - margin : region.y_min;
  const double y_hi = region.periodic_y ? y_end + margin : y_end;
  std::vector<Rt::Vertex_handle> adjacent;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const Site& c = sites[i];
    if (!(c.z > base_top_z && c.z < top)) {
      ++out.outside_slab;
      continue;
    }
    const bool y_inside = region.periodic_y || (c.y - c.r >= region.y_min && c.y + c.r <= y_end);
    if (c.x - c.r < region.x_min || c.x + c.r > x_end || !y_inside) {
      ++out.at_region_ends;
      continue;
    }
    if (vertex_of[i] == Rt::Vertex_handle()) {
      ++out.hidden;
      continue;
    }
    adjacent.clear();
    rt.finite_adjacent_vertices(vertex_of[i], std::back_inserter(adjacent));
    std::vector<const Site*> neighbours;
    neighbours.reserve(adjacent.size());
    for (const auto& v : adjacent) neighbours.push_back(&sites[v->info()]);
    const Frame f{c.x, c.y, c.z, c.r};
    const std::vector<K::Plane_3> walls{f.wall(0, 0, -1, c.x, c.y, base_top_z), f.wall(0, 0, 1, c.x, c.y, top),
                                        f.wall(-1, 0, 0, region.x_min, c.y, c.z), f.wall(1, 0, 0, x_end, c.y, c.z),
                                        f.wall(0, -1, 0, c.x, y_lo, c.z), f.wall(0, 1, 0, c.x, y_hi, c.z)};
    const std::optional<double> volume = cell_volume(f, c.r, neighbours, walls);
    if (!volume) {
      ++out.hidden;
      continue;
    }
    LaguerreCell cell;
    cell.sphere = i;
    cell.cell_volume = *volume;
    cell.solid_volume = schema::sphere_volume_between(c.z, c.r, base_top_z, top);
    cell.local_packing = cell.solid_volume / cell.cell_volume;
    out.cells.push_back(cell);
  }
  if (out.cells.empty()) return out;
  std::vector<double> local;
  double sum = 0.0, solid = 0.0, cells = 0.0;
  for (const LaguerreCell& c : out.cells) {
    local.push_back(c.local_packing);
    sum += c.local_packing;
    solid += c.solid_volume;
    cells += c.cell_volume;
  }
  const auto n = static_cast<double>(local.size());
  out.mean = sum / n;
  double var = 0.0;
  for (double v : local) var += (v - *out.mean) * (v - *out.mean);
  out.sd = std::sqrt(var / n);
  out.p10 = number_percentile(local, 0.1);
  out.p50 = number_percentile(local, 0.5);
  out.p90 = number_percentile(local, 0.9);
  out.global = solid / cells;
  return out;
}

}  // namespace jam::layer
