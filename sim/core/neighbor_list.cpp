#include "sim/core/parallel.hpp"
#include "sim/core/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

namespace jam {

std::int64_t PairList::find(std::uint32_t i, std::uint32_t jj) const {
  const auto b = j.begin() + start[i], e = j.begin() + start[i + 1];
  const auto it = std::lower_bound(b, e, jj);
  return (it != e && *it == jj) ? static_cast<std::int64_t>(it - j.begin()) : -1;
}

int CellGrid::cell_of(const Vec3& x) const {
  const auto clampi = [](double v, int n) { return std::clamp(static_cast<int>(std::floor(v)), 0, n - 1); };
  const int ix = clampi((x.x() - lower.x()) / cell_x, nx);
  const int iy = clampi((x.y() - lower.y()) / cell_y, ny);
  const int iz = clampi((x.z() - lower.z()) / cell_z, nz);
  return (ix * ny + iy) * nz + iz;
}

CellGrid make_cell_grid(const Box& box, double min_cell) {
  CellGrid g;
  g.lower = box.lower;
  const Vec3 len = box.upper - box.lower;
  const auto count = [&](double l) { return std::max(1, static_cast<int>(std::floor(l / min_cell))); };
  g.nx = count(len.x());
  g.ny = count(len.y());
  g.nz = count(len.z());
  g.cell_x = len.x() / g.nx;
  g.cell_y = len.y() / g.ny;
  g.cell_z = len.z() / g.nz;
  return g;
}

namespace {
std::vector<int> cells_of(const Particles& p, const CellGrid& grid) {
  const std::size_t n = p.size();
  std::vector<int> cell(n);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) cell[i] = grid.cell_of(p.x[i]);
  return cell;
}
}  // namespace

std::vector<std::size_t> cell_order(const Particles& p, const CellGrid& grid) {
  const std::size_t ncell = static_cast<std::size_t>(grid.nx) * grid.ny * grid.nz;
  std::vector<std::uint32_t> count(ncell + 1, 0);
  const std::vector<int> cell = cells_of(p, grid);
  for (std::size_t i = 0; i < p.size(); ++i) ++count[static_cast<std::size_t>(cell[i]) + 1];
  for (std::size_t c = 0; c < ncell; ++c) count[c + 1] += count[c];
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) order[count[static_cast<std::size_t>(cell[i])]++] = i;
  return order;
}

void build_pair_list(const Particles& p, const Box& box, const CellGrid& g, double skin, PairList& out) {
  const std::size_t n = p.size();
  const std::size_t ncell = static_cast<std::size_t>(g.nx) * g.ny * g.nz;
  // Bin particles (their current order is kept inside each cell).
  std::vector<std::uint32_t> cell_start(ncell + 1, 0), cell_items(n);
  const std::vector<int> cell = cells_of(p, g);
  for (std::size_t i = 0; i < n; ++i) ++cell_start[static_cast<std::size_t>(cell[i]) + 1];
  for (std::size_t c = 0; c < ncell; ++c) cell_start[c + 1] += cell_start[c];
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_items[fill[static_cast<std::size_t>(cell[i])]++] = static_cast<std::uint32_t>(i);
  }

  double r_max = 0.0;
  for (double r : p.radius) r_max = std::max(r_max, r);

  // Cells are smaller than the largest interaction range, so each particle
  // scans only as many cells as its own reach (r_i + r_max + skin) needs: small
  // particles, the majority in a polydisperse bed, look at far fewer candidates
  // than with one cell per largest range.
  // Grid constants as locals: the compiler cannot keep struct fields in
  // registers across the stores into the candidate buffer.
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const double inv_cx = 1.0 / g.cell_x, inv_cy = 1.0 / g.cell_y, inv_cz = 1.0 / g.cell_z;
  const double width = box.width_y(), half_width = 0.5 * width;
  const Vec3* x = p.x.data();
  const double* rad = p.radius.data();
  const std::uint32_t* cs = cell_start.data();
  const std::uint32_t* items = cell_items.data();
  bool sorted = true;
  for (std::size_t k = 0; k < n && sorted; ++k) sorted = cell_items[k] == k;
  const auto for_each_candidate = [&](std::size_t i, auto&& visit) {
    const int c = cell[i];
    const int iz = c % nz, iy = (c / nz) % ny, ix = c / (nz * ny);
    const double reach = rad[i] + r_max + skin;
    const int kx = static_cast<int>(std::ceil(reach * inv_cx));
    const int ky = static_cast<int>(std::ceil(reach * inv_cy));
    const int kz = static_cast<int>(std::ceil(reach * inv_cz));
    // Every periodic cell once, also when the reach spans the whole width.
    const bool all_y = 2 * ky + 1 >= ny;
    const int ylo = all_y ? 0 : iy - ky, yhi = all_y ? ny - 1 : iy + ky;
    const int x0 = std::max(0, ix - kx), x1 = std::min(nx - 1, ix + kx);
    const int z0 = std::max(0, iz - kz), z1 = std::min(nz - 1, iz + kz);
    const Vec3 xi = x[i];
    const double ri_skin = rad[i] + skin;
    for (int cx = x0; cx <= x1; ++cx)
      for (int yy = ylo; yy <= yhi; ++yy) {
        const int cy = yy < 0 ? yy + ny : (yy >= ny ? yy - ny : yy);
        const std::size_t col = (static_cast<std::size_t>(cx) * ny + cy) * nz;
        std::uint32_t k = cs[col + z0];
        const std::uint32_t end = cs[col + z1 + 1];
        // Particles sorted by cell (as rebuild_neighbors leaves them): slot k
        // holds particle k, so the half list can start right after i.
        if (sorted) k = std::max(k, static_cast<std::uint32_t>(i + 1));
        for (; k < end; ++k) {
          const std::uint32_t jj = items[k];
          if (jj <= i) continue;
          double dy = xi.y() - x[jj].y();
          if (dy > half_width) dy -= width;
          else if (dy < -half_width) dy += width;
          const double dx = xi.x() - x[jj].x(), dz = xi.z() - x[jj].z();
          const double cut = ri_skin + rad[jj];
          if (dx * dx + dy * dy + dz * dz < cut * cut) visit(jj);
        }
      }
  };

  // One pass: each thread fills a contiguous block of rows into its own buffer;
  // the blocks are then concatenated in row order, so the list does not depend
  // on the thread count.
  const int nthreads = n >= kParallelMin ? omp_get_max_threads() : 1;
  std::vector<std::vector<std::uint32_t>> buffers(static_cast<std::size_t>(nthreads));
  std::vector<std::uint32_t> row_count(n, 0);
#pragma omp parallel num_threads(nthreads)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t lo = n * t / nt, hi = n * (t + 1) / nt;
    auto& buf = buffers[t];
    for (std::size_t i = lo; i < hi; ++i) {
      const std::size_t before = buf.size();
      for_each_candidate(i, [&](std::uint32_t jj) { buf.push_back(jj); });
      std::sort(buf.begin() + static_cast<std::ptrdiff_t>(before), buf.end());
      row_count[i] = static_cast<std::uint32_t>(buf.size() - before);
    }
  }
  out.start.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) out.start[i + 1] = out.start[i] + row_count[i];
  out.j.clear();
  out.j.reserve(out.start[n]);
  for (const auto& buf : buffers) out.j.insert(out.j.end(), buf.begin(), buf.end());

  const std::size_t m = out.j.size();
  parallel_fill(out.hist, m, ContactHistory{});
  parallel_fill(out.active, m, std::uint8_t{0});
  index_partners(out);
}

void index_partners(PairList& out) {
  // Counting sort over partners; entries stay in increasing order.
  const std::size_t n = out.start.size() - 1;
  out.rev_start.assign(n + 1, 0);
  for (std::uint32_t jj : out.j) ++out.rev_start[jj + 1];
  for (std::size_t i = 0; i < n; ++i) out.rev_start[i + 1] += out.rev_start[i];
  out.rev_entry.resize(out.j.size());
  {
    std::vector<std::uint32_t> fill(out.rev_start.begin(), out.rev_start.end() - 1);
    for (std::size_t e = 0; e < out.j.size(); ++e) out.rev_entry[fill[out.j[e]]++] = static_cast<std::uint32_t>(e);
  }
  index_reverse_slots(out);
}

bool index_reverse_slots(PairList& nl) {
  const std::size_t m = nl.j.size();
  if (nl.rev_entry.size() != m) return false;
  constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();
  nl.rev_slot.assign(m, kUnset);
  for (std::size_t q = 0; q < m; ++q) {
    const std::uint32_t k = nl.rev_entry[q];
    if (k >= m || nl.rev_slot[k] != kUnset) return false;
    nl.rev_slot[k] = static_cast<std::uint32_t>(q);
  }
  parallel_fill(nl.force, m, PairList::no_force());
  parallel_fill(nl.torque_j, m, PairList::no_torque());
  return true;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Particles& p, const Box& box,
                                                                       double skin) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t jj = i + 1; jj < p.size(); ++jj) {
      const double cut = p.radius[i] + p.radius[jj] + skin;
      if (box.separation(p.x[i], p.x[jj]).squaredNorm() < cut * cut) pairs.emplace_back(i, jj);
    }
  return pairs;
}

}  // namespace jam
